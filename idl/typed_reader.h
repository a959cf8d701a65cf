#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <fastdds/dds/core/status/BaseStatus.hpp>
#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/core/status/IncompatibleQosStatus.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/SampleRejectedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "idl/guarded_type_support.h"
#include "idl/participant.h"
#include "idl/types.h"

namespace neurodmc::dds {

/// The status callbacks of a reader. They run on a Fast DDS thread; they must be quick, must
/// not throw and must not destroy the reader.
struct ReaderEvents {
  std::function<void(const eprosima::fastdds::dds::SubscriptionMatchedStatus&)>
      on_subscription_matched;
  /// A deadline period passed without a sample for some instance (loop_id): the writer of
  /// that loop went silent.
  std::function<void(const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&)>
      on_deadline_missed;
  /// A matched writer became alive or not alive (not_alive_count_change > 0: its lease
  /// expired, e.g. its process died).
  std::function<void(const eprosima::fastdds::dds::LivelinessChangedStatus&)> on_liveliness_changed;
  /// A writer was found whose QoS does not match this reader's (nothing is received from it).
  std::function<void(const eprosima::fastdds::dds::RequestedIncompatibleQosStatus&)>
      on_incompatible_qos;
  std::function<void(const eprosima::fastdds::dds::SampleLostStatus&)> on_sample_lost;
  std::function<void(const eprosima::fastdds::dds::SampleRejectedStatus&)> on_sample_rejected;
};

/// Options of a TypedReader<T>.
template <class T>
struct ReaderOptions : ReaderEvents {
  /// If set, every sample is taken as soon as it arrives and handed to this callback, on
  /// the Fast DDS thread that received it; with a writer in the same process, inside that
  /// writer's Write(). This is the fastest path (replying from here costs no thread switch).
  /// The sample reference is valid only during the call. It must not throw. Leave it empty
  /// to use Take().
  std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)> on_sample;
  /// With on_sample: a writer disposed a loop's instance (its loop_id): the end of that
  /// writer's run (idl/README.md, "The end of a run"), on the Fast DDS thread. Only instances
  /// of which a valid sample came first are reported (that is how the loop id of an instance
  /// handle is known).
  std::function<void(const std::string& loop_id)> on_disposed;
  /// Overrides the profile's deadline period. Request no shorter a period than the writers
  /// offer, or they will not match.
  std::optional<std::chrono::nanoseconds> deadline;
};

namespace detail {

// The untyped part of every reader's listener: counts matched writers for WaitForMatch and
// forwards the statuses. Its mutex is held only to update the count, never across a user
// callback.
class ReaderListenerBase : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ReaderListenerBase(ReaderEvents events) : events_(std::move(events)) {}

  int matched() const;
  bool WaitForMatch(std::chrono::nanoseconds timeout, int min_writers) const;
  // Whether on_data_available should be enabled.
  virtual bool takes_samples() const = 0;

  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override;
  void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                          const eprosima::fastdds::dds::SampleRejectedStatus& s) override;

 private:
  const ReaderEvents events_;
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_changed_;
  int matched_ = 0;
};

// Takes every available sample of @p reader into @p sample and hands each valid one to @p fn
// and the info of each invalid one (an instance's disposal or unregistration) to
// @p on_invalid.
template <class T, class Fn, class OnInvalid>
std::size_t TakeAll(eprosima::fastdds::dds::DataReader* reader, T& sample, Fn&& fn,
                    std::size_t max_samples, OnInvalid&& on_invalid) {
  eprosima::fastdds::dds::SampleInfo info;
  std::size_t taken = 0;
  while (taken < max_samples && reader->take_next_sample(&sample, &info) ==
                                    eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {
      on_invalid(static_cast<const eprosima::fastdds::dds::SampleInfo&>(info));
      continue;
    }
    ++taken;
    fn(static_cast<const T&>(sample), static_cast<const eprosima::fastdds::dds::SampleInfo&>(info));
  }
  return taken;
}

template <class T, class Fn>
std::size_t TakeAll(eprosima::fastdds::dds::DataReader* reader, T& sample, Fn&& fn,
                    std::size_t max_samples) {
  return TakeAll(reader, sample, std::forward<Fn>(fn), max_samples,
                 [](const eprosima::fastdds::dds::SampleInfo&) {});
}

// The loop id of each instance handle a reader has seen a valid sample of: an invalid
// sample carries only the handle. Its mutex is held only for the lookup.
class InstanceLoopIds {
 public:
  // Called for every valid sample; allocates only for a new instance.
  void Remember(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, std::string_view loop_id);
  // The loop id of @p handle, or "" for one never seen.
  std::string Find(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) const;

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::string> loop_ids_;
};

// Hands the loop id of a disposed instance (an invalid sample) to @p callback; an instance
// unregistered or unknown is not reported.
void ReportDisposal(const InstanceLoopIds& loop_ids, const eprosima::fastdds::dds::SampleInfo& info,
                    const std::function<void(const std::string& loop_id)>& callback);

template <class T>
class ReaderListener final : public ReaderListenerBase {
 public:
  explicit ReaderListener(ReaderOptions<T> options)
      : ReaderListenerBase(static_cast<ReaderEvents&&>(options)),
        on_sample_(std::move(options.on_sample)),
        on_disposed_(std::move(options.on_disposed)) {
    if (on_disposed_ && on_sample_) {
      on_sample_ = [this, deliver = std::move(on_sample_)](
                       const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
        loop_ids_.Remember(info.instance_handle, sample.loop_id().c_str());
        deliver(sample, info);
      };
    }
  }

  bool takes_samples() const override { return static_cast<bool>(on_sample_); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    // The preallocated buffer keeps the hot path free of allocation (vectors keep their
    // capacity). A nested call (the callback wrote to a topic that this reader also reads,
    // in-process) or a concurrent one from another receive thread uses a local buffer
    // instead; no mutex is held while the callback runs.
    const auto on_invalid = [this](const eprosima::fastdds::dds::SampleInfo& info) {
      if (on_disposed_) ReportDisposal(loop_ids_, info, on_disposed_);
    };
    bool expected = false;
    if (buffer_busy_.compare_exchange_strong(expected, true, std::memory_order_acquire)) {
      TakeAll(reader, buffer_, on_sample_, std::numeric_limits<std::size_t>::max(), on_invalid);
      buffer_busy_.store(false, std::memory_order_release);
    } else {
      T local;
      TakeAll(reader, local, on_sample_, std::numeric_limits<std::size_t>::max(), on_invalid);
    }
  }

 private:
  std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)> on_sample_;
  const std::function<void(const std::string&)> on_disposed_;
  InstanceLoopIds loop_ids_;
  std::atomic<bool> buffer_busy_{false};
  T buffer_;
};

// The untyped part of TypedReader: creates and deletes the topic and the DataReader.
class ReaderBase {
 public:
  ReaderBase(std::shared_ptr<ParticipantCore> core, const std::string& topic_name,
             const eprosima::fastdds::dds::TypeSupport& type, const std::string& profile,
             std::optional<std::chrono::nanoseconds> deadline,
             std::unique_ptr<ReaderListenerBase> listener);
  ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

 protected:
  std::shared_ptr<ParticipantCore> core_;
  std::unique_ptr<ReaderListenerBase> listener_;  // outlives reader_ (deleted after it)
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace detail

/// A DataReader of wire type T (one of the types in idl/types.h) on its own topic, made from
/// a QoS profile of idl/neurodmc_qos.xml. Deletes the reader (and the topic, when unused) on
/// destruction; keeps its Participant's entities alive while it exists.
///
/// Two ways to get samples: ReaderOptions::on_sample (a listener, the fastest path), or a
/// loop of WaitForData + Take on the caller's thread. Use one of them per reader.
template <class T>
class TypedReader : private detail::ReaderBase {
 public:
  using Traits = TopicTraits<T>;

  /// The topic and the reader profile of T (TopicTraits<T>).
  /// @throws std::runtime_error, see the other constructor.
  explicit TypedReader(const Participant& participant, ReaderOptions<T> options = {})
      : TypedReader(participant, Traits::kTopic, Traits::kReaderProfile, std::move(options)) {}

  /// @throws std::runtime_error if the profile does not exist, the topic exists with another
  ///         type, or Fast DDS refuses the topic or the reader (e.g. inconsistent QoS). Nothing
  ///         is left behind.
  TypedReader(const Participant& participant, const std::string& topic_name,
              const std::string& profile, ReaderOptions<T> options = {})
      // Reading options.deadline and moving from options in one argument list is safe:
      // the listener moves only the callbacks out, never the deadline.
      : ReaderBase(participant.core(), topic_name,
                   eprosima::fastdds::dds::TypeSupport(
                       new GuardedPubSubType<typename Traits::PubSubType>()),
                   profile, options.deadline,
                   std::make_unique<detail::ReaderListener<T>>(std::move(options))) {}

  /// Takes the samples available now (at most @p max_samples) and calls
  /// fn(const T&, const SampleInfo&) for each, in order; the reference is valid only during
  /// the call. Returns how many were handed over. Not for concurrent use from several
  /// threads (the buffer is shared); allocation-free once the buffer's vectors are large
  /// enough.
  template <class Fn>
  std::size_t Take(Fn&& fn, std::size_t max_samples = std::numeric_limits<std::size_t>::max()) {
    return detail::TakeAll(reader_, take_buffer_, std::forward<Fn>(fn), max_samples);
  }

  /// Takes one sample into @p sample (and its @p info, if given). Returns false if none was
  /// available.
  bool TakeNext(T& sample, eprosima::fastdds::dds::SampleInfo* info = nullptr) {
    bool got = false;
    detail::TakeAll(
        reader_, sample,
        [&](const T&, const eprosima::fastdds::dds::SampleInfo& i) {
          got = true;
          if (info != nullptr) *info = i;
        },
        1);
    return got;
  }

  /// Waits until an unread sample is available, at most @p timeout. Returns whether one is.
  [[nodiscard]] bool WaitForData(std::chrono::nanoseconds timeout) {
    return reader_->wait_for_unread_message(detail::ToDdsDuration(timeout));
  }

  /// Waits until at least @p min_writers writers have matched, at most @p timeout.
  /// Returns whether they have.
  [[nodiscard]] bool WaitForMatch(std::chrono::nanoseconds timeout, int min_writers = 1) const {
    return listener_->WaitForMatch(timeout, min_writers);
  }

  /// The number of writers matched now.
  int matched_writers() const { return listener_->matched(); }
  const std::string& topic_name() const { return topic_->get_name(); }
  const std::string& type_name() const { return topic_->get_type_name(); }
  /// The Fast DDS reader, for what this layer does not cover.
  eprosima::fastdds::dds::DataReader* native() const { return reader_; }

 private:
  T take_buffer_;
};

}  // namespace neurodmc::dds
