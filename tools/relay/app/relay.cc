#include "tools/relay/app/relay.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <thread>

#include "common/duration.h"
#include "tools/process/process_support.h"

namespace neurodmc::relay {

namespace {

// How often the main thread looks at a stop request and the blackout.
constexpr std::chrono::milliseconds kPoll{10};

// The streams of the seed, one per faulty path.
enum Stream : std::uint64_t { kMeasurementStream = 1, kDisturbanceStream, kControlStream };

nlohmann::ordered_json ToJson(const PathCounters& c) {
  return {{"received", c.received},
          {"sent", c.sent},
          {"dropped", c.dropped},
          {"duplicated", c.duplicated},
          {"reordered", c.reordered},
          {"delayed", c.delayed},
          {"overflowed", c.overflowed},
          {"blacked_out", c.blacked_out},
          {"write_failures", c.write_failures}};
}

std::string Line(const char* name, const PathCounters& c) {
  return fmt::format(
      "{}: {} received, {} sent, {} dropped, {} duplicated, {} reordered, {} delayed, {} "
      "blacked out{}{}",
      name, c.received, c.sent, c.dropped, c.duplicated, c.reordered, c.delayed, c.blacked_out,
      c.overflowed > 0 ? fmt::format(", {} overflowed the hold", c.overflowed) : "",
      c.write_failures > 0 ? fmt::format(", {} writes refused", c.write_failures) : "");
}

}  // namespace

Relay::Relay(const RelayOptions& options)
    : options_(options),
      plant_side_(options.plant_domain,
                  process::ToParticipantOptions(options.transport, "neurodmc-relay (plant side)")),
      controller_side_(
          options.controller_domain,
          process::ToParticipantOptions(options.transport, "neurodmc-relay (controller side)")),
      measurements_(plant_side_, controller_side_, options.faults, kMeasurementStream,
                    [this](const neurodmc::Measurement& m) {
                      // Once: the measurement after the last one let through starts it.
                      const std::uint64_t seen = ++measurements_seen_;
                      if (!options_.blackout_after || seen != *options_.blackout_after + 1) {
                        return false;
                      }
                      first_blacked_out_.store(m.sequence_number());
                      blackout_asked_.store(true);
                      return true;
                    }),
      disturbances_(plant_side_, controller_side_, options.faults, kDisturbanceStream),
      controls_(controller_side_, plant_side_, options.faults, kControlStream),
      set_points_(plant_side_, controller_side_, FaultSpec{}, 0),
      commands_(plant_side_, controller_side_, FaultSpec{}, 0),
      statuses_(controller_side_, plant_side_, FaultSpec{}, 0,
                [this](const neurodmc::ControllerStatus& s) {
                  std::lock_guard<std::mutex> lock(statuses_mutex_);
                  LastStatus& last = last_status_[s.loop_id().to_string()];
                  last = {s.sequence_number(), s.samples(), s.rejected(), s.held(), s.overridden()};
                  return false;
                }) {}

int Relay::Run() {
  using process::ShutdownSignal;
  controller_side_.Enable();
  spdlog::info("waiting for a controller on domain {} ({} measurement reader(s))",
               options_.controller_domain, options_.wait_readers);
  const auto give_up = std::chrono::steady_clock::now() + FromSeconds(options_.discovery_timeout);
  while (!(measurements_.writer().matched_readers() >= options_.wait_readers &&
           disturbances_.writer().matched_readers() >= options_.wait_readers &&
           controls_.reader().matched_writers() >= 1)) {
    if (ShutdownSignal::WaitFor(kPoll)) return process::kExitOk;
    if (std::chrono::steady_clock::now() > give_up) {
      spdlog::error("no controller found within {} s on domain {}", options_.discovery_timeout,
                    options_.controller_domain);
      return process::kExitTimeout;
    }
  }
  // Only now may the plant find the relay: what it sends from here reaches a controller.
  plant_side_.Enable();
  spdlog::info("controller found on domain {}: relaying the plant's domain {} to it; faults: {}",
               options_.controller_domain, options_.plant_domain, Describe(options_.faults));
  while (!ShutdownSignal::WaitFor(kPoll)) {
    if (!blackout_ && blackout_asked_.exchange(false)) {
      SetBlackout(true);
    } else if (blackout_ && options_.blackout_seconds > 0.0 &&
               std::chrono::steady_clock::now() - *blackout_started_ >=
                   FromSeconds(options_.blackout_seconds)) {
      SetBlackout(false);
    }
  }
  return process::kExitOk;
}

void Relay::SetBlackout(bool on) {
  blackout_ = on;
  if (on) {
    blackout_started_ = std::chrono::steady_clock::now();
    blackout_sequence_ = first_blacked_out_.load();
    ++blackouts_;
    spdlog::warn("blackout: forwarding nothing from measurement {} on{}", *blackout_sequence_,
                 options_.blackout_seconds > 0.0
                     ? fmt::format(", for {} s", options_.blackout_seconds)
                     : std::string(" (to the end)"));
  } else {
    spdlog::info("blackout over: forwarding again");
  }
  measurements_.SetBlackout(on);
  disturbances_.SetBlackout(on);
  controls_.SetBlackout(on);
  set_points_.SetBlackout(on);
  commands_.SetBlackout(on);
  statuses_.SetBlackout(on);
}

nlohmann::ordered_json Relay::Summary() const {
  nlohmann::ordered_json summary;
  summary["plant_domain"] = options_.plant_domain;
  summary["controller_domain"] = options_.controller_domain;
  summary["faults"] = {{"loss", options_.faults.loss},
                       {"duplicate", options_.faults.duplicate},
                       {"reorder", options_.faults.reorder},
                       {"delay", options_.faults.delay},
                       {"delay_samples", options_.faults.delay_samples},
                       {"seed", options_.faults.seed}};
  summary["paths"] = {{"measurement", ToJson(measurements_.counters())},
                      {"disturbance", ToJson(disturbances_.counters())},
                      {"control_action", ToJson(controls_.counters())},
                      {"set_point", ToJson(set_points_.counters())},
                      {"operator_command", ToJson(commands_.counters())},
                      {"controller_status", ToJson(statuses_.counters())}};
  summary["run_ends"] = measurements_.disposals();
  summary["blackouts"] = blackouts_;
  if (blackout_sequence_) summary["blackout_from_sequence"] = *blackout_sequence_;
  nlohmann::ordered_json loops = nlohmann::ordered_json::object();
  {
    std::lock_guard<std::mutex> lock(statuses_mutex_);
    for (const auto& [loop, s] : last_status_) {
      loops[loop] = {{"sequence_number", s.sequence_number},
                     {"samples", s.samples},
                     {"rejected", s.rejected},
                     {"held", s.held},
                     {"overridden", s.overridden}};
    }
  }
  summary["last_controller_status"] = loops;
  return summary;
}

std::string Relay::Report() const {
  return Line("measurement", measurements_.counters()) + "\n" +
         Line("disturbance", disturbances_.counters()) + "\n" +
         Line("control_action", controls_.counters()) + "\n" +
         Line("set_point", set_points_.counters()) + "\n" +
         Line("controller_status", statuses_.counters());
}

}  // namespace neurodmc::relay
