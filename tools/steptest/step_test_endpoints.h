#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tools/steptest/step_test_session.h"

namespace neurodmc::steptest {

/// The DDS side of a step test: readers of the loop's measurements and disturbances that
/// hand each sample to the StepTestSession, and the writer of its controls. Each
/// measurement is answered inside the reader's listener, as the controller does, so a
/// lockstep plant runs as fast as DDS carries the samples and a real-time one gets its
/// control in time.
class StepTestEndpoints {
 public:
  /// @p session must outlive the endpoints. @p operating_inputs: what the deviations on the
  /// wire (u_dmc) are taken from.
  StepTestEndpoints(const dds::Participant& participant, StepTestSession& session,
                    std::string loop_id, Eigen::VectorXd operating_inputs);

  /// The readers first, so that no callback runs from here on and the plant, whose writers
  /// wait for our acknowledgments, is let go; then the last control must reach the plant
  /// (a warning after 2 s).
  void Close();

 private:
  void Answer(const neurodmc::Measurement& m, double source_time);

  StepTestSession& session_;
  const std::string loop_id_;
  const Eigen::VectorXd operating_inputs_;
  dds::TypedWriter<neurodmc::ControlAction> control_writer_;
  std::optional<dds::TypedReader<neurodmc::Measurement>> measurement_reader_;
  std::optional<dds::TypedReader<neurodmc::Disturbance>> disturbance_reader_;
};

}  // namespace neurodmc::steptest
