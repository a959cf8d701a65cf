#include "idl/typed_reader.h"

#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <stdexcept>

namespace neurodmc::dds::detail {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

int ReaderListenerBase::matched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return matched_;
}

bool ReaderListenerBase::WaitForMatch(std::chrono::nanoseconds timeout, int min_writers) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return matched_changed_.wait_for(lock, timeout, [&] { return matched_ >= min_writers; });
}

void ReaderListenerBase::on_subscription_matched(fdds::DataReader* /*reader*/,
                                                 const fdds::SubscriptionMatchedStatus& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = s.current_count;
  }
  matched_changed_.notify_all();
  if (events_.on_subscription_matched) events_.on_subscription_matched(s);
}

void ReaderListenerBase::on_requested_deadline_missed(
    fdds::DataReader* /*reader*/, const fdds::RequestedDeadlineMissedStatus& s) {
  if (events_.on_deadline_missed) events_.on_deadline_missed(s);
}

void ReaderListenerBase::on_liveliness_changed(fdds::DataReader* /*reader*/,
                                               const fdds::LivelinessChangedStatus& s) {
  if (events_.on_liveliness_changed) events_.on_liveliness_changed(s);
}

void ReaderListenerBase::on_requested_incompatible_qos(
    fdds::DataReader* /*reader*/, const fdds::RequestedIncompatibleQosStatus& s) {
  if (events_.on_incompatible_qos) events_.on_incompatible_qos(s);
}

void ReaderListenerBase::on_sample_lost(fdds::DataReader* /*reader*/,
                                        const fdds::SampleLostStatus& s) {
  if (events_.on_sample_lost) events_.on_sample_lost(s);
}

void ReaderListenerBase::on_sample_rejected(fdds::DataReader* /*reader*/,
                                            const fdds::SampleRejectedStatus& s) {
  if (events_.on_sample_rejected) events_.on_sample_rejected(s);
}

ReaderBase::ReaderBase(std::shared_ptr<ParticipantCore> core, const std::string& topic_name,
                       const fdds::TypeSupport& type, const std::string& profile,
                       std::optional<std::chrono::nanoseconds> deadline,
                       std::unique_ptr<ReaderListenerBase> listener)
    : core_(std::move(core)), listener_(std::move(listener)) {
  fdds::DataReaderQos qos;
  if (core_->subscriber()->get_datareader_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no data reader QoS profile '" + profile + "' in " +
                             core_->qos_file() + " (for topic '" + topic_name + "')");
  }
  if (deadline) qos.deadline().period = ToDdsDuration(*deadline);
  fdds::StatusMask mask = fdds::StatusMask::all();
  // Without a sample callback the samples wait for Take(); no listener call per sample.
  if (!listener_->takes_samples()) mask >> fdds::StatusMask::data_available();
  topic_ = core_->AcquireTopic(topic_name, type);
  reader_ = core_->subscriber()->create_datareader(topic_, qos, listener_.get(), mask);
  if (reader_ == nullptr) {
    core_->ReleaseTopic(topic_);
    throw std::runtime_error("Fast DDS could not create a reader on topic '" + topic_name +
                             "' with profile '" + profile + "'" + core_->SecurityHint(false) +
                             " (see the Fast DDS log above)");
  }
}

ReaderBase::~ReaderBase() {
  core_->subscriber()->delete_datareader(reader_);
  core_->ReleaseTopic(topic_);
}

void InstanceLoopIds::Remember(const eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                               std::string_view loop_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = loop_ids_.find(handle);
  if (it != loop_ids_.end() && it->second == loop_id) return;
  loop_ids_[handle] = std::string(loop_id);
}

std::string InstanceLoopIds::Find(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = loop_ids_.find(handle);
  return it == loop_ids_.end() ? std::string() : it->second;
}

void ReportDisposal(const InstanceLoopIds& loop_ids, const eprosima::fastdds::dds::SampleInfo& info,
                    const std::function<void(const std::string& loop_id)>& callback) {
  if (info.instance_state != fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) return;
  const std::string loop_id = loop_ids.Find(info.instance_handle);
  if (!loop_id.empty()) callback(loop_id);
}

}  // namespace neurodmc::dds::detail
