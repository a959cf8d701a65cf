#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/core/status/BaseStatus.hpp>
#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/core/status/IncompatibleQosStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "idl/guarded_type_support.h"
#include "idl/participant.h"
#include "idl/types.h"

namespace neurodmc::dds {

/// Options of a TypedWriter. The callbacks run on a Fast DDS thread; they must be quick, must
/// not throw and must not destroy the writer.
struct WriterOptions {
  /// Overrides the profile's deadline period (e.g. a few wall-clock sample periods). Offer
  /// no longer a period than the readers request, or they will not match.
  std::optional<std::chrono::nanoseconds> deadline;
  std::function<void(const eprosima::fastdds::dds::PublicationMatchedStatus&)>
      on_publication_matched;
  /// A deadline period passed without a write for some instance (loop_id).
  std::function<void(const eprosima::fastdds::dds::OfferedDeadlineMissedStatus&)>
      on_deadline_missed;
  std::function<void(const eprosima::fastdds::dds::LivelinessLostStatus&)> on_liveliness_lost;
  /// A reader was found whose QoS does not match this writer's (it gets nothing).
  std::function<void(const eprosima::fastdds::dds::OfferedIncompatibleQosStatus&)>
      on_incompatible_qos;
};

namespace detail {

// The listener of every TypedWriter: counts matched readers for WaitForMatch, forwards the
// statuses. Its mutex is held only to update the count, never across a user callback.
class WriterListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterListener(WriterOptions options) : options_(std::move(options)) {}

  int matched() const;
  bool WaitForMatch(std::chrono::nanoseconds timeout, int min_readers) const;

  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter* writer,
                          const eprosima::fastdds::dds::LivelinessLostStatus& s) override;

 private:
  const WriterOptions options_;
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_changed_;
  int matched_ = 0;
};

// The untyped part of TypedWriter: creates and deletes the topic and the DataWriter.
class WriterBase {
 public:
  WriterBase(std::shared_ptr<ParticipantCore> core, const std::string& topic_name,
             const eprosima::fastdds::dds::TypeSupport& type, const std::string& profile,
             WriterOptions options);
  ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

 protected:
  bool WriteUntyped(const void* sample);
  bool DisposeUntyped(const void* sample);
  eprosima::fastrtps::rtps::InstanceHandle_t PublicationHandle() const;

  std::shared_ptr<ParticipantCore> core_;
  std::unique_ptr<WriterListener> listener_;  // outlives writer_ (deleted after it)
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace detail

/// A DataWriter of wire type T (one of the types in idl/types.h) on its own topic, made from
/// a QoS profile of idl/neurodmc_qos.xml. Deletes the writer (and the topic, when unused) on
/// destruction; keeps its Participant's entities alive while it exists.
///
/// Samples written before a reader has matched are lost on VOLATILE topics: call
/// WaitForMatch first where that matters.
template <class T>
class TypedWriter : private detail::WriterBase {
 public:
  using Traits = TopicTraits<T>;

  /// The topic and the writer profile of T (TopicTraits<T>).
  /// @throws std::runtime_error, see the other constructor.
  explicit TypedWriter(const Participant& participant, WriterOptions options = {})
      : TypedWriter(participant, Traits::kTopic, Traits::kWriterProfile, std::move(options)) {}

  /// @throws std::runtime_error if the profile does not exist, the topic exists with another
  ///         type, or Fast DDS refuses the topic or the writer (e.g. inconsistent QoS). Nothing
  ///         is left behind.
  TypedWriter(const Participant& participant, const std::string& topic_name,
              const std::string& profile, WriterOptions options = {})
      : WriterBase(participant.core(), topic_name,
                   eprosima::fastdds::dds::TypeSupport(
                       new GuardedPubSubType<typename Traits::PubSubType>()),
                   profile, std::move(options)) {}

  /// Publishes @p sample (its instance is its loop_id). With a reader in the same process,
  /// that reader's listener runs inside this call: never call it holding a mutex that the
  /// listener takes. Returns false if Fast DDS refused the sample.
  /// Real-time safe in the sense of Fast DDS's synchronous publish mode (no exception).
  [[nodiscard]] bool Write(const T& sample) { return WriteUntyped(&sample); }

  /// Disposes the instance of @p sample's loop_id (only the key is read): the end of this
  /// writer's run for that loop, which every reader sees (ReaderOptions::on_disposed) after
  /// the samples written before. Returns false if Fast DDS refused it.
  [[nodiscard]] bool Dispose(const T& sample) { return DisposeUntyped(&sample); }

  /// Waits until at least @p min_readers readers have matched, at most @p timeout.
  /// Returns whether they have.
  [[nodiscard]] bool WaitForMatch(std::chrono::nanoseconds timeout, int min_readers = 1) const {
    return listener_->WaitForMatch(timeout, min_readers);
  }

  /// Waits until every matched reliable reader has acknowledged every sample written so far,
  /// at most @p timeout (e.g. before a short-lived sender exits). Returns whether they have.
  [[nodiscard]] bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) {
    return writer_->wait_for_acknowledgments(detail::ToDdsDuration(timeout)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  /// The number of readers matched now.
  int matched_readers() const { return listener_->matched(); }
  const std::string& topic_name() const { return topic_->get_name(); }
  const std::string& type_name() const { return topic_->get_type_name(); }
  /// The Fast DDS writer, for what this layer does not cover.
  eprosima::fastdds::dds::DataWriter* native() const { return writer_; }
  /// The handle a reader sees for this writer (SampleInfo::publication_handle), once the
  /// participant is enabled. Not native()->get_instance_handle(): DDS Security gives the
  /// participant a new GUID prefix (from its certificate) when it is enabled, and a writer
  /// made before that keeps the old prefix in its own handle.
  eprosima::fastrtps::rtps::InstanceHandle_t publication_handle() const {
    return PublicationHandle();
  }
};

}  // namespace neurodmc::dds
