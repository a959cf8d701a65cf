#include "idl/typed_writer.h"

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <stdexcept>

namespace neurodmc::dds::detail {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

int WriterListener::matched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return matched_;
}

bool WriterListener::WaitForMatch(std::chrono::nanoseconds timeout, int min_readers) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return matched_changed_.wait_for(lock, timeout, [&] { return matched_ >= min_readers; });
}

void WriterListener::on_publication_matched(fdds::DataWriter* /*writer*/,
                                            const fdds::PublicationMatchedStatus& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = s.current_count;
  }
  matched_changed_.notify_all();
  if (options_.on_publication_matched) options_.on_publication_matched(s);
}

void WriterListener::on_offered_deadline_missed(fdds::DataWriter* /*writer*/,
                                                const fdds::OfferedDeadlineMissedStatus& s) {
  if (options_.on_deadline_missed) options_.on_deadline_missed(s);
}

void WriterListener::on_offered_incompatible_qos(fdds::DataWriter* /*writer*/,
                                                 const fdds::OfferedIncompatibleQosStatus& s) {
  if (options_.on_incompatible_qos) options_.on_incompatible_qos(s);
}

void WriterListener::on_liveliness_lost(fdds::DataWriter* /*writer*/,
                                        const fdds::LivelinessLostStatus& s) {
  if (options_.on_liveliness_lost) options_.on_liveliness_lost(s);
}

WriterBase::WriterBase(std::shared_ptr<ParticipantCore> core, const std::string& topic_name,
                       const fdds::TypeSupport& type, const std::string& profile,
                       WriterOptions options)
    : core_(std::move(core)) {
  fdds::DataWriterQos qos;
  if (core_->publisher()->get_datawriter_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no data writer QoS profile '" + profile + "' in " +
                             core_->qos_file() + " (for topic '" + topic_name + "')");
  }
  if (options.deadline) qos.deadline().period = ToDdsDuration(*options.deadline);
  listener_ = std::make_unique<WriterListener>(std::move(options));
  topic_ = core_->AcquireTopic(topic_name, type);
  writer_ =
      core_->publisher()->create_datawriter(topic_, qos, listener_.get(), fdds::StatusMask::all());
  if (writer_ == nullptr) {
    core_->ReleaseTopic(topic_);
    throw std::runtime_error("Fast DDS could not create a writer on topic '" + topic_name +
                             "' with profile '" + profile + "'" + core_->SecurityHint(true) +
                             " (see the Fast DDS log above)");
  }
}

eprosima::fastrtps::rtps::InstanceHandle_t WriterBase::PublicationHandle() const {
  eprosima::fastrtps::rtps::GUID_t guid = writer_->guid();
  guid.guidPrefix = core_->participant()->guid().guidPrefix;
  return eprosima::fastrtps::rtps::InstanceHandle_t(guid);
}

WriterBase::~WriterBase() {
  core_->publisher()->delete_datawriter(writer_);
  core_->ReleaseTopic(topic_);
}

bool WriterBase::WriteUntyped(const void* sample) {
  // Fast DDS takes a non-const pointer but only reads the sample.
  return writer_->write(const_cast<void*>(sample));
}

bool WriterBase::DisposeUntyped(const void* sample) {
  return writer_->dispose(const_cast<void*>(sample),
                          eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

}  // namespace neurodmc::dds::detail
