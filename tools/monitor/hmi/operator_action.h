#pragma once

// What an operator may ask of a loop from the web page, checked before it goes on the wire:
// a set point per CV, or one of the OperatorCommand kinds. The request bodies are JSON:
//   {"values": [r_1, …, r_ny]}          a set point (every one finite)
//   {"command": "LEARNING_OFF"}         LEARNING_ON, LEARNING_OFF, AUTO, MANUAL,
//                                       RESET_WEIGHTS, SAVE_WEIGHTS
// SAVE_WEIGHTS takes no argument from the page: the controller writes its own checkpoint
// file (a path from a web form would let a browser choose where the controller writes).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

#include "idl/types.h"

namespace neurodmc::monitor::hmi {

/// @throws std::invalid_argument naming what is wrong (not JSON, no "values", a wrong count,
///         a value that is not a finite number).
Eigen::VectorXd ParseSetPointRequest(const std::string& body, int num_outputs);

/// @throws std::invalid_argument naming what is wrong (not JSON, an unknown command, an
///         argument).
neurodmc::CommandKind ParseCommandRequest(const std::string& body);

/// The IDL name of @p kind ("LEARNING_OFF").
std::string_view CommandName(neurodmc::CommandKind kind);

/// What the DDS writer reports for one action.
struct Delivery {
  std::uint64_t id = 0;       ///< the command's id (0 for a set point)
  int readers = 0;            ///< matched readers of the topic when it was written
  bool written = false;       ///< the writer took it
  bool acknowledged = false;  ///< every matched reader acknowledged it (reliable QoS)
};

/// Where the page's actions go: the set-point and command topics (the app's DDS writers, or
/// a test's fake).
class OperatorPort {
 public:
  virtual ~OperatorPort() = default;
  virtual Delivery SendSetPoint(const std::string& loop_id, double sample_time,
                                const Eigen::VectorXd& values) = 0;
  virtual Delivery SendCommand(const std::string& loop_id, neurodmc::CommandKind kind) = 0;
};

}  // namespace neurodmc::monitor::hmi
