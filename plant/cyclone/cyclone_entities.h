#pragma once

// A small RAII layer over the Cyclone DDS C API, shaped like neurodmc::dds's Fast DDS one
// (Participant, TypedWriter<T>, TypedReader<T>), for processes that talk to the neurodmc
// loop from Cyclone DDS. Readers are polled through a waitset (no listener thread): the
// caller's thread takes the samples.

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "plant/cyclone/cyclone_types.h"

namespace neurodmc::cyclone {

/// A Cyclone DDS domain participant; deleting it deletes every entity made from it.
class Participant {
 public:
  /// With DDS Security when @p enclave (a keystore enclave folder, cyclone_security.h) is
  /// not empty; only secured peers of the same CA then see it.
  /// @throws std::runtime_error when Cyclone cannot create it (e.g. a bad CYCLONEDDS_URI),
  ///         or naming the enclave (and the file) when a secured one cannot be made.
  explicit Participant(int domain, const std::string& enclave = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t handle() const { return participant_; }

 private:
  dds_entity_t participant_;
};

/// A writer or a reader of one topic, with its topic and a waitset of its own; untyped.
class Endpoint {
 public:
  enum class Kind { kWriter, kReader };
  /// @throws std::runtime_error naming the topic when an entity cannot be created.
  Endpoint(const Participant& participant, const dds_topic_descriptor_t* descriptor,
           const char* topic_name, const Qos& qos, Kind kind);
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  dds_entity_t handle() const { return endpoint_; }
  /// The remote (and local) endpoints matched now.
  int matched() const;
  /// Waits until at least `count` endpoints are matched. False on timeout.
  bool WaitForMatch(std::chrono::nanoseconds timeout, int count = 1) const;
  /// Writer: waits until every matched reader acknowledged every sample. False on timeout.
  bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) const;
  /// Reader: waits until a sample (or an instance change) is there to take. False on timeout.
  bool WaitForData(std::chrono::nanoseconds timeout) const;
  /// Writer: false (and the reason in `error`) when Cyclone refuses the sample.
  bool WriteUntyped(const void* sample, std::string* error) const;
  bool DisposeUntyped(const void* sample, std::string* error) const;

 private:
  void DeleteAll();

  Kind kind_;
  dds_entity_t topic_ = 0;
  dds_entity_t endpoint_ = 0;
  dds_entity_t match_waitset_ = 0;  // wakes on a change of the match count
  dds_entity_t data_waitset_ = 0;   // readers: wakes on a sample to take
  dds_entity_t data_condition_ = 0;
};

/// Writes samples of a wire type T (neurodmc_Measurement, ...).
template <class T>
class Writer {
 public:
  explicit Writer(const Participant& participant)
      : endpoint_(participant, CycloneTopic<T>::descriptor(), CycloneTopic<T>::kTopic,
                  CycloneTopic<T>::MakeQos(), Endpoint::Kind::kWriter) {}
  /// False when Cyclone refuses the sample (the reason is logged by the caller via error()).
  [[nodiscard]] bool Write(const T& sample) { return endpoint_.WriteUntyped(&sample, &error_); }
  /// Disposes the instance of @p sample's loop_id (its key): the end of this writer's run.
  [[nodiscard]] bool Dispose(const T& sample) { return endpoint_.DisposeUntyped(&sample, &error_); }
  const std::string& error() const { return error_; }
  int matched_readers() const { return endpoint_.matched(); }
  bool WaitForMatch(std::chrono::nanoseconds timeout, int count = 1) const {
    return endpoint_.WaitForMatch(timeout, count);
  }
  bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) const {
    return endpoint_.WaitForAcknowledgments(timeout);
  }

 private:
  Endpoint endpoint_;
  std::string error_;
};

/// Takes samples of a wire type T on the caller's thread.
template <class T>
class Reader {
 public:
  explicit Reader(const Participant& participant)
      : endpoint_(participant, CycloneTopic<T>::descriptor(), CycloneTopic<T>::kTopic,
                  AsReaderQos(CycloneTopic<T>::MakeQos()), Endpoint::Kind::kReader) {}
  int matched_writers() const { return endpoint_.matched(); }
  bool WaitForMatch(std::chrono::nanoseconds timeout, int count = 1) const {
    return endpoint_.WaitForMatch(timeout, count);
  }
  bool WaitForData(std::chrono::nanoseconds timeout) const {
    return endpoint_.WaitForData(timeout);
  }

  /// Takes every sample there is and calls `on_sample(const T&)` for each valid one (an
  /// instance's disposal carries no data). Returns how many valid samples it took.
  template <class OnSample>
  int Take(OnSample&& on_sample) {
    constexpr int kBatch = 16;
    int taken = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};  // null: Cyclone lends its own buffers
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(endpoint_.handle(), samples, infos, kBatch, kBatch);
      if (n <= 0) return taken;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        on_sample(*static_cast<const T*>(samples[i]));
        ++taken;
      }
      dds_return_loan(endpoint_.handle(), samples, n);
    }
  }

 private:
  Endpoint endpoint_;
};

}  // namespace neurodmc::cyclone
