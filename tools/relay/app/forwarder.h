#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <utility>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "tools/relay/faulty_path.h"

namespace neurodmc::relay {

/// One topic carried from one domain to the other: a reader on `from` whose listener hands
/// each sample to a FaultyPath, which writes what goes out on `to`. A disposed instance (the
/// end of a plant's run) flushes what the path holds and is disposed on the far side too.
/// The writer exists before the reader, so no sample finds it missing.
template <class T>
class Forwarder {
 public:
  /// Called, under the path's lock, with every sample received before the path sees it (to
  /// keep the newest, say); true: the path blacks out from this sample on.
  using Observer = std::function<bool(const T&)>;

  /// @throws std::runtime_error when Fast DDS refuses an entity.
  Forwarder(const dds::Participant& from, const dds::Participant& to, const FaultSpec& spec,
            std::uint64_t stream, Observer observer = {})
      : path_(spec, stream),
        observer_(std::move(observer)),
        writer_(to),
        reader_(from, Options()) {}

  void SetBlackout(bool on) {
    std::lock_guard<std::mutex> lock(mutex_);
    path_.SetBlackout(on);
  }
  PathCounters counters() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return path_.counters();
  }
  std::uint64_t disposals() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return disposals_;
  }
  dds::TypedWriter<T>& writer() { return writer_; }
  dds::TypedReader<T>& reader() { return reader_; }

 private:
  dds::ReaderOptions<T> Options() {
    dds::ReaderOptions<T> options;
    // The lock is held across the writes to keep a path's order. That is safe: the far side's
    // writer is on another participant and domain, where this process reads no topic it
    // writes, so no listener of ours runs inside those writes.
    options.on_sample = [this](const T& sample, const eprosima::fastdds::dds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (observer_ && observer_(sample)) path_.SetBlackout(true);
      path_.Offer(sample, [this](const T& s) { return writer_.Write(s); });
    };
    options.on_disposed = [this](const std::string& loop_id) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++disposals_;
      if (path_.blackout()) return;
      path_.Flush([this](const T& s) { return writer_.Write(s); });
      T key;
      key.loop_id(loop_id);
      (void)writer_.Dispose(key);
    };
    return options;
  }

  mutable std::mutex mutex_;
  FaultyPath<T> path_;
  Observer observer_;
  std::uint64_t disposals_ = 0;
  dds::TypedWriter<T> writer_;
  dds::TypedReader<T> reader_;  // last: its listener uses everything above
};

}  // namespace neurodmc::relay
