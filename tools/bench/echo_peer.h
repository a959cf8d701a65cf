#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"

namespace neurodmc::bench {

/// The bare Fast DDS peer that neurodmc-bench-loop compares the controller against: the
/// controller process with the control computation taken out. It pairs each loop's
/// Measurement and Disturbance by sequence number, as the controller does, and answers from
/// inside the reader's listener with a ControlAction whose u, u_dmc and u_network have as
/// many values as the measurement has CVs (the controller's sizes for Wood-Berry); with
/// `status`, a ControllerStatus too. It serves one loop or many, as a controller does.
class EchoPeer {
 public:
  /// @p loop_ids: the loops (keyed instances) it answers; @p qos: the QoS file (empty: the
  /// shipped one).
  /// @throws std::invalid_argument without a loop or with one twice.
  /// @throws std::runtime_error when Fast DDS refuses an entity.
  EchoPeer(int domain, std::vector<std::string> loop_ids, const std::string& qos, bool status);
  ~EchoPeer();
  EchoPeer(const EchoPeer&) = delete;
  EchoPeer& operator=(const EchoPeer&) = delete;

  /// Answers until a stop is requested (process::ShutdownSignal), then stops its readers.
  void Run();
  std::uint64_t replies() const { return handled_.load(); }

 private:
  // The pairing state of one loop; guarded by mutex_.
  struct Loop {
    std::string id;
    std::optional<std::uint64_t> disturbance_sequence;
    std::optional<std::uint64_t> pending;
    double pending_sample_time = 0.0;
    std::size_t num_outputs = 0;
    std::uint64_t replies = 0;
  };

  // The loop of this id, or null: a binary search, no allocation.
  Loop* Find(std::string_view loop_id);
  void OnMeasurement(Loop& loop, const neurodmc::Measurement& m);
  void OnDisturbance(Loop& loop, const neurodmc::Disturbance& d);
  // Under mutex_: the answer to one sample.
  void Fill(Loop& loop, std::uint64_t sequence_number, double sample_time,
            neurodmc::ControlAction* control, neurodmc::ControllerStatus* status);
  void Write(const neurodmc::ControlAction& control, const neurodmc::ControllerStatus& status);

  const bool status_;
  std::vector<Loop> loops_;  // sorted by id; fixed at construction
  std::mutex mutex_;
  std::atomic<std::uint64_t> handled_{0};
  dds::Participant participant_;
  dds::TypedWriter<neurodmc::ControlAction> control_writer_;
  dds::TypedWriter<neurodmc::ControllerStatus> status_writer_;
  std::optional<dds::TypedReader<neurodmc::Measurement>> measurement_reader_;
  std::optional<dds::TypedReader<neurodmc::Disturbance>> disturbance_reader_;
};

}  // namespace neurodmc::bench
