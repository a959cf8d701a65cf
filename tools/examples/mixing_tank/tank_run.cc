#include "tank_run.h"

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

#include "cold_feed_pattern.h"
#include "control_hold.h"
#include "loop_record.h"
#include "mixing_tank.h"
#include "tank_endpoints.h"

namespace mixing_tank {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr double kSampleTimeMin = 0.5;  // 30 s, as the controller's plant file says

// Sleeps until `when`, waking at least every 100 ms to see a stop request.
void SleepUntil(Clock::time_point when, const std::atomic<bool>& stop) {
  while (!stop.load()) {
    const auto now = Clock::now();
    if (now >= when) return;
    std::this_thread::sleep_for(std::min<Clock::duration>(when - now, 100ms));
  }
}

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace

int RunTank(const TankOptions& options, const std::atomic<bool>& stop) {
  const TankParameters parameters;
  const OperatingPoint operating_point;
  MixingTank tank(parameters, operating_point, kSampleTimeMin);
  const ColdFeedPattern pattern(ParsePatternKind(options.pattern), operating_point.cold_supply_c);
  const int cycle_samples = static_cast<int>(ColdFeedPattern::kCycleMin / kSampleTimeMin);
  const std::uint64_t total =
      static_cast<std::uint64_t>(options.cycles) * cycle_samples;  // 0: no end
  const double time_scale =
      options.period_s > 0.0 ? kSampleTimeMin * 60.0 / options.period_s : options.time_scale;
  const double period_s = kSampleTimeMin * 60.0 / time_scale;
  const std::array<double, 2> setpoint{options.level_setpoint, options.temperature_setpoint};

  ControlHold hold({operating_point.hot_flow, operating_point.cold_flow});
  TankEndpoints endpoints(options.domain, options.qos_file,
                          options.udp ? "neurodmc_participant_udp" : "neurodmc_participant",
                          options.security, options.loop_id,
                          [&](const neurodmc::ControlAction& action) {
                            hold.Put(action.sequence_number(), action.u());
                          });

  if (!options.open_loop) {
    std::printf("mixing tank '%s': waiting for a controller and %d reader(s) on domain %d\n",
                options.loop_id.c_str(), options.wait_readers, options.domain);
    std::fflush(stdout);
    if (!endpoints.WaitForController(options.wait_readers, Seconds(options.discovery_timeout))) {
      std::fprintf(stderr,
                   "mixing-tank-plant: no controller for loop '%s' on domain %d within %g s\n",
                   options.loop_id.c_str(), options.domain, options.discovery_timeout);
      return kExitTimeout;
    }
  }
  neurodmc::SetPoint setpoint_sample;
  setpoint_sample.loop_id(options.loop_id);
  setpoint_sample.sample_time(0.0);
  setpoint_sample.values({setpoint[0], setpoint[1]});
  if (!endpoints.Write(setpoint_sample)) throw std::runtime_error("the set point write failed");
  // The controller must hold the set point before it steps on the first measurement.
  if (!options.open_loop &&
      !endpoints.SetPointAcknowledged(Seconds(options.first_control_timeout))) {
    std::fprintf(stderr, "mixing-tank-plant: warning: the set point was not acknowledged\n");
  }
  std::printf("running %s, one sample of %g min every %.3f s of wall clock (x%g)%s\n",
              options.cycles > 0 ? (std::to_string(options.cycles) + " cycles of " +
                                    std::to_string(cycle_samples) + " samples")
                                       .c_str()
                                 : "until stopped",
              kSampleTimeMin, period_s, time_scale, options.open_loop ? ", open loop" : "");
  std::fflush(stdout);

  neurodmc::Measurement measurement;
  neurodmc::Disturbance disturbance;
  measurement.loop_id(options.loop_id);
  disturbance.loop_id(options.loop_id);
  LoopRecord record(kSampleTimeMin, cycle_samples);
  std::array<double, 2> flows{operating_point.hot_flow, operating_point.cold_flow};
  std::uint64_t unanswered_at_tick = 0, clamped = 0, k = 0;
  Clock::time_point next_tick = Clock::now();

  for (; (total == 0 || k < total) && !stop.load(); ++k) {
    const double t = static_cast<double>(k) * kSampleTimeMin;
    const double cold_supply = pattern.At(t);
    const std::array<double, 2> measured = tank.Measured();
    record.Add(setpoint, measured);
    disturbance.sequence_number(k);
    disturbance.sample_time(t);
    disturbance.values({cold_supply});
    measurement.sequence_number(k);
    measurement.sample_time(t);
    measurement.values({measured[0], measured[1]});
    // The readback: the flows the valves let through since the last sample (clamped ones).
    measurement.applied_u({tank.applied_flows()[0], tank.applied_flows()[1]});
    // The disturbance first: the controller pairs the two by sequence number either way.
    if (!endpoints.Write(disturbance) || !endpoints.Write(measurement)) {
      std::fprintf(stderr, "mixing-tank-plant: a write failed at sample %llu\n",
                   static_cast<unsigned long long>(k));
      return kExitFailure;
    }

    if (options.open_loop) {
      SleepUntil(next_tick += std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(period_s)),
                 stop);
    } else if (k == 0) {
      // Sample 0 is a handshake: discovery is not symmetric, so the controller's readers may
      // not know our writers yet and drop the first sample. Offer it again every second.
      const auto give_up = Clock::now() + Seconds(options.first_control_timeout);
      while (!hold.WaitFor(0, 1s)) {
        if (stop.load()) break;
        if (Clock::now() > give_up) {
          std::fprintf(stderr,
                       "mixing-tank-plant: no control answered the first sample within %g s\n",
                       options.first_control_timeout);
          return kExitTimeout;
        }
        if (!endpoints.Write(disturbance) || !endpoints.Write(measurement)) return kExitFailure;
      }
      hold.Current(0, &flows);
      next_tick = Clock::now();  // the clock starts once the loop is closed
    } else {
      // The plant's own rate: at the tick, it goes on with whatever control it holds.
      SleepUntil(next_tick += std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(period_s)),
                 stop);
      if (!hold.Current(k, &flows)) ++unanswered_at_tick;
    }
    if (tank.Advance(flows[0], flows[1], cold_supply)) ++clamped;

    if (record.cycle_just_completed()) {
      const CycleRecord& c = record.cycles().back();
      std::printf(
          "cycle %zu: ISE level %.4g m2.min, temperature %.4g C2.min; mean |r-y| %.4g m, "
          "%.4g C; %llu late or missing controls so far\n",
          record.cycles().size(), c.ise[0], c.ise[1], c.mean_abs_error[0], c.mean_abs_error[1],
          static_cast<unsigned long long>(unanswered_at_tick));
      std::fflush(stdout);
    }
  }

  // Our readers learn that the run is over (after its last sample) instead of waiting on.
  if (k > 0 && !endpoints.AnnounceEnd(disturbance, measurement)) {
    std::fprintf(stderr, "mixing-tank-plant: warning: the end of the run was not announced\n");
  }
  RunFacts facts;
  if (!options.open_loop && k > 0) {
    // A control still on its way is late, not missing; and the controller should get the
    // last measurements before we leave.
    (void)hold.WaitFor(k - 1, stop.load() ? 0s : 1s);
    if (!stop.load() && !endpoints.MeasurementsAcknowledged(5s)) {
      std::fprintf(stderr, "mixing-tank-plant: warning: not every measurement was acknowledged\n");
    }
    const ControlCounts counts = hold.counts();
    facts.missing_controls = k > counts.answered ? k - counts.answered : 0;
    facts.late_controls = unanswered_at_tick > facts.missing_controls
                              ? unanswered_at_tick - facts.missing_controls
                              : 0;
    facts.malformed_controls = counts.malformed;
  }
  facts.loop_id = options.loop_id;
  facts.pattern = options.pattern;
  facts.open_loop = options.open_loop;
  facts.sample_time_min = kSampleTimeMin;
  facts.time_scale = time_scale;
  facts.cycle_samples = cycle_samples;
  facts.samples = k;
  facts.setpoint = setpoint;
  facts.clamped_controls = clamped;
  facts.final_measured = tank.Measured();
  facts.final_flows = flows;
  if (!options.summary.empty()) WriteSummary(options.summary, facts, record);
  std::printf("done: %llu samples, %llu late and %llu missing controls, %llu clamped\n",
              static_cast<unsigned long long>(k),
              static_cast<unsigned long long>(facts.late_controls),
              static_cast<unsigned long long>(facts.missing_controls),
              static_cast<unsigned long long>(clamped));
  return kExitOk;
}

}  // namespace mixing_tank
