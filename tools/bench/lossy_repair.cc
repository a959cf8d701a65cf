#include "tools/bench/lossy_repair.h"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <atomic>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/types.h"
#include "idl/wire_loop_id.h"

namespace neurodmc::bench {

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;

// RTPS: a DATA submessage's body starts with extra flags (2 octets), octetsToInlineQos (2)
// and the reader's entity id (4); the writer's entity id follows, its kind last. User
// writers have kinds 0x02 (keyed) and 0x03; the built-in ones have the 0xC0 bits set.
constexpr std::size_t kWriterKindOffset = 8 + 3;
bool FromUserWriter(const frtps::rtps::CDRMessage_t& message) {
  const std::size_t at = message.pos + kWriterKindOffset;
  return at < message.length && (message.buffer[at] & 0xC0) == 0;
}

// True for a share of the rolls, in the same order for the same seed. The transport calls
// its filter from whichever thread sends: the writer's, and the receive thread that answers
// repair requests.
class DropDice {
 public:
  DropDice(double share, std::uint32_t seed) : share_(share), rng_(seed) {}
  bool Roll() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::uniform_real_distribution<>(0.0, 1.0)(rng_) < share_;
  }

 private:
  double share_;
  std::mutex mutex_;
  std::mt19937 rng_;
};

// Intra-process delivery off for as long as it lives; the previous settings after.
class NoIntraProcessDelivery {
 public:
  NoIntraProcessDelivery() : before_(frtps::xmlparser::XMLProfileManager::library_settings()) {
    frtps::LibrarySettingsAttributes off = before_;
    off.intraprocess_delivery = frtps::INTRAPROCESS_OFF;
    frtps::xmlparser::XMLProfileManager::library_settings(off);
  }
  ~NoIntraProcessDelivery() { frtps::xmlparser::XMLProfileManager::library_settings(before_); }
  NoIntraProcessDelivery(const NoIntraProcessDelivery&) = delete;
  NoIntraProcessDelivery& operator=(const NoIntraProcessDelivery&) = delete;

 private:
  frtps::LibrarySettingsAttributes before_;
};

// A participant whose only transport is UDPv4 dropping what @p dice says among the packets
// that carry user data, with one Measurement writer of the shipped profile. Fast DDS's own
// API: our Participant takes its transports from the profile file only.
class LossyWriter {
 public:
  LossyWriter(int domain, std::shared_ptr<DropDice> dice, std::atomic<int>* dropped) {
    fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(dds::kParticipantUdpProfile, qos) !=
        frtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("bench-repair: no participant profile");
    }
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->drop_data_messages_filter_ = [dice, dropped](frtps::rtps::CDRMessage_t& message) {
      if (!FromUserWriter(message) || !dice->Roll()) return false;
      ++*dropped;
      return true;
    };
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports = {lossy};
    participant_ = factory->create_participant(domain, qos);
    if (participant_ == nullptr) throw std::runtime_error("bench-repair: no lossy participant");
    type_ = fdds::TypeSupport(new neurodmc::MeasurementPubSubType());
    type_.register_type(participant_);
    fdds::Topic* topic = participant_->create_topic(dds::kMeasurementTopic, type_.get_type_name(),
                                                    fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (topic != nullptr && publisher != nullptr) {
      writer_ = publisher->create_datawriter_with_profile(topic, dds::kControlPathWriterProfile);
    }
    if (writer_ == nullptr) {
      Delete();
      throw std::runtime_error("bench-repair: no lossy writer");
    }
  }
  ~LossyWriter() { Delete(); }
  LossyWriter(const LossyWriter&) = delete;
  LossyWriter& operator=(const LossyWriter&) = delete;

  bool Write(neurodmc::Measurement& sample) { return writer_->write(&sample); }
  int matched_readers() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  void Delete() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::TypeSupport type_;
  fdds::DataWriter* writer_ = nullptr;
};

// Polls @p done every millisecond until it holds or @p deadline passes.
template <class Done>
bool WaitFor(Done done, std::chrono::steady_clock::time_point deadline) {
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace

RepairTrial RunRepairTrial(const RepairTrialOptions& options) {
  dds::LoadQosProfiles(dds::FindQosProfileFile());
  NoIntraProcessDelivery no_intra_process;
  std::mutex mutex;
  std::set<std::pair<std::string, std::uint64_t>> received;
  dds::ReaderOptions<neurodmc::Measurement> on_sample;
  on_sample.on_sample = [&](const neurodmc::Measurement& m, const auto&) {
    std::lock_guard<std::mutex> lock(mutex);
    received.emplace(std::string(dds::LoopIdView(m.loop_id())), m.sequence_number());
  };
  dds::Participant reader_side(options.domain,
                               {"", dds::kParticipantUdpProfile, "neurodmc-bench-repair", ""});
  dds::TypedReader<neurodmc::Measurement> reader(reader_side, std::move(on_sample));
  RepairTrial trial;
  std::atomic<int> dropped{0};
  LossyWriter writer(options.domain, std::make_shared<DropDice>(options.loss, options.seed),
                     &dropped);
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  if (!reader.WaitForMatch(std::chrono::seconds(20)) ||
      !WaitFor([&] { return writer.matched_readers() == 1; }, match_deadline)) {
    throw std::runtime_error("bench-repair: the lossy writer and the reader never matched");
  }

  for (int k = 0; k < options.rounds; ++k) {
    for (int loop = 0; loop < options.loops; ++loop) {
      neurodmc::Measurement m;
      m.loop_id("repair-" + std::to_string(loop));
      m.sequence_number(static_cast<std::uint64_t>(k));
      m.values({1.0, 2.0});
      if (!writer.Write(m)) throw std::runtime_error("bench-repair: a write failed");
    }
  }
  const auto written = std::chrono::steady_clock::now();
  const std::size_t all = static_cast<std::size_t>(options.loops) * options.rounds;
  trial.complete = WaitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return received.size() == all;
      },
      written + options.timeout);
  trial.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - written).count();
  trial.dropped = dropped.load();
  std::lock_guard<std::mutex> lock(mutex);
  trial.received = static_cast<int>(received.size());
  return trial;
}

}  // namespace neurodmc::bench
