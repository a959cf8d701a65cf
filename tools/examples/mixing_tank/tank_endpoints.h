#pragma once

// The plant's side of the neurodmc wire contract in plain Fast DDS 2.9: one participant,
// writers of Measurement, Disturbance and SetPoint, a reader of ControlAction, all with the
// installed neurodmc QoS profiles. Topic and type names, profile names and the meaning of
// each field are the contract of neurodmc's idl/README.md.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <functional>
#include <mutex>
#include <string>

#include "control_action.h"
#include "disturbance.h"
#include "measurement.h"
#include "set_point.h"

namespace mixing_tank {

// Counts the remote endpoints matched with one local endpoint, and lets a thread wait for
// them: samples written before a VOLATILE reader has matched are lost.
class MatchCount {
 public:
  void Set(int count);
  bool WaitFor(int at_least, std::chrono::steady_clock::time_point deadline);

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int count_ = 0;
};

class WriterMatches : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    count.Set(status.current_count);
  }
  MatchCount count;
};

// Hands every ControlAction of our loop to `on_control`, in the middleware's thread.
class ControlListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ControlListener(std::string loop_id,
                  std::function<void(const neurodmc::ControlAction&)> on_control)
      : loop_id_(std::move(loop_id)), on_control_(std::move(on_control)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    count.Set(status.current_count);
  }
  MatchCount count;

 private:
  std::string loop_id_;
  std::function<void(const neurodmc::ControlAction&)> on_control_;
  neurodmc::ControlAction sample_;  // reused: only the listener thread takes into it
};

class TankEndpoints {
 public:
  // Loads the QoS profile file and creates every entity; with a `security_enclave` folder,
  // a participant secured by its files. Throws std::runtime_error naming what failed; what
  // was created is deleted again.
  TankEndpoints(int domain, const std::string& qos_file, const std::string& participant_profile,
                const std::string& security_enclave, const std::string& loop_id,
                std::function<void(const neurodmc::ControlAction&)> on_control);
  ~TankEndpoints();
  TankEndpoints(const TankEndpoints&) = delete;
  TankEndpoints& operator=(const TankEndpoints&) = delete;

  // Until `readers` readers of each of our three topics (the controller's, and a monitor's)
  // and a ControlAction writer have all matched ours, or the timeout passes.
  bool WaitForController(int readers, std::chrono::nanoseconds timeout);

  bool Write(neurodmc::Measurement& m) { return measurement_writer_->write(&m); }
  bool Write(neurodmc::Disturbance& d) { return disturbance_writer_->write(&d); }
  bool Write(neurodmc::SetPoint& s) { return setpoint_writer_->write(&s); }

  // The end of the run (the contract's rule): disposes this loop's disturbance and
  // measurement instances, whose loop_id is all that is read of the samples.
  bool AnnounceEnd(neurodmc::Disturbance& d, neurodmc::Measurement& m);

  // Whether every matched reader acknowledged what the writer sent, within the timeout.
  bool SetPointAcknowledged(std::chrono::nanoseconds timeout);
  bool MeasurementsAcknowledged(std::chrono::nanoseconds timeout);

 private:
  void DeleteAll();

  WriterMatches measurement_matches_, disturbance_matches_, setpoint_matches_;
  ControlListener control_listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* measurement_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* disturbance_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* setpoint_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* control_reader_ = nullptr;
};

}  // namespace mixing_tank
