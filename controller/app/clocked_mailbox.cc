#include "controller/app/clocked_mailbox.h"

#include <utility>

namespace neurodmc::controller {

ClockedMailbox::ClockedMailbox(ClockedInputs inputs) : inputs_(std::move(inputs)) {}

Rejection ClockedMailbox::PutMeasurement(std::uint64_t sequence_number, double sample_time,
                                         const Eigen::Ref<const Eigen::VectorXd>& values,
                                         double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  return inputs_.OnMeasurement(sequence_number, sample_time, values, now_s);
}

Rejection ClockedMailbox::PutDisturbance(std::uint64_t sequence_number,
                                         const Eigen::Ref<const Eigen::VectorXd>& values,
                                         double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  return inputs_.OnDisturbance(sequence_number, values, now_s);
}

Rejection ClockedMailbox::Read(double now_s, TickInputs* tick) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& m = inputs_.measurement();
  const auto& d = inputs_.disturbance();
  tick->sequence_number = m ? m->sequence_number : 0;
  tick->sample_time = m ? m->sample_time : 0.0;
  if (m) tick->measurement = m->values;  // same sizes: a copy, no allocation
  if (d) tick->disturbance = d->values;
  return inputs_.Check(now_s);
}

TickInputs ClockedMailbox::MakeTickInputs() const {
  return {0, 0.0, Eigen::VectorXd::Zero(inputs_.num_outputs()),
          Eigen::VectorXd::Zero(inputs_.num_disturbances())};
}

}  // namespace neurodmc::controller
