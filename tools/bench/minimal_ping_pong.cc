#include "tools/bench/minimal_ping_pong.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>
#include <string>

#include "idl/types.h"

namespace neurodmc::bench {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
// Topics of their own, so that nothing of the product's ever matches them.
constexpr const char* kPingTopic = "neurodmc_bench_minimal_ping";
constexpr const char* kPongTopic = "neurodmc_bench_minimal_pong";
constexpr const char* kLoopId = "minimal";

template <typename T>
T* Created(T* entity, const char* what) {
  if (entity == nullptr) throw std::runtime_error(std::string("MinimalPingPong: ") + what);
  return entity;
}

}  // namespace

// Takes every sample in the listener; the ping side notes the newest pong, the pong side
// answers each ping with the same message on the pong topic.
class MinimalPingPong::Listener final : public fdds::DataReaderListener {
 public:
  explicit Listener(MinimalPingPong& owner) : owner_(owner) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (owner_.side_ == Side::kPong) {
        static_cast<void>(owner_.writer_->write(&sample_));
      }
      owner_.OnSample(sample_.sequence_number());
    }
  }

 private:
  MinimalPingPong& owner_;
  neurodmc::Measurement sample_;  // reused: one listener thread takes into it
};

MinimalPingPong::MinimalPingPong(int domain, Side side)
    : side_(side), listener_(std::make_unique<Listener>(*this)) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = Created(factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT),
                         "create_participant");
  fdds::TypeSupport type(new neurodmc::MeasurementPubSubType());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("MinimalPingPong: register_type");
  }
  const bool ping = side == Side::kPing;
  fdds::Topic* out =
      Created(participant_->create_topic(ping ? kPingTopic : kPongTopic, type.get_type_name(),
                                         fdds::TOPIC_QOS_DEFAULT),
              "create_topic");
  fdds::Topic* in =
      Created(participant_->create_topic(ping ? kPongTopic : kPingTopic, type.get_type_name(),
                                         fdds::TOPIC_QOS_DEFAULT),
              "create_topic");
  fdds::Publisher* publisher =
      Created(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT), "create_publisher");
  fdds::Subscriber* subscriber =
      Created(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT), "create_subscriber");
  writer_ =
      Created(publisher->create_datawriter(out, fdds::DATAWRITER_QOS_DEFAULT), "create_datawriter");
  fdds::DataReaderQos reader_qos = fdds::DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  reader_ =
      Created(subscriber->create_datareader(in, reader_qos, listener_.get()), "create_datareader");
}

MinimalPingPong::~MinimalPingPong() {
  // Entities first (no listener runs after delete_contained_entities), then the participant.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

bool MinimalPingPong::Matched() const {
  fdds::PublicationMatchedStatus published;
  fdds::SubscriptionMatchedStatus subscribed;
  return writer_->get_publication_matched_status(published) == ReturnCode_t::RETCODE_OK &&
         reader_->get_subscription_matched_status(subscribed) == ReturnCode_t::RETCODE_OK &&
         published.current_count > 0 && subscribed.current_count > 0;
}

void MinimalPingPong::OnSample(std::uint64_t k) {
  const Clock::time_point now = Clock::now();  // in the listener, as the loop's is stamped
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (side_ == Side::kPong) {
      ++answered_;
      return;
    }
    if (!newest_ || k > *newest_) {
      newest_ = k;
      newest_arrival_ = now;
    }
  }
  arrived_.notify_all();
}

std::optional<double> MinimalPingPong::RoundTrip(std::uint64_t k,
                                                 std::chrono::nanoseconds timeout) {
  neurodmc::Measurement ping;
  ping.loop_id(kLoopId);
  ping.sequence_number(k);
  ping.values({0.0});
  const Clock::time_point start = Clock::now();
  if (!writer_->write(&ping)) return std::nullopt;
  std::unique_lock<std::mutex> lock(mutex_);
  if (!arrived_.wait_until(lock, start + timeout, [&] { return newest_ && *newest_ >= k; })) {
    return std::nullopt;
  }
  return std::chrono::duration<double, std::micro>(newest_arrival_ - start).count();
}

std::uint64_t MinimalPingPong::answered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return answered_;
}

}  // namespace neurodmc::bench
