// mixing-tank-plant: a heated blending tank (mixing_tank.h) on the neurodmc wire contract,
// written the way a user writes a plant of their own: the types fastddsgen generates from
// the installed IDL, plain Fast DDS, and the installed QoS profiles; none of neurodmc's
// libraries. It runs at its own rate and never waits for the controller after the first
// sample.
//
//   ColdFeedPattern T_c(t) ──────────→ Writer<Disturbance>  T_c [°C]
//   MixingTank (RK4) → h, T(t − 1 min) → Writer<Measurement>  h [m], T [°C]
//   the set points, once at start ────→ Writer<SetPoint>  (TRANSIENT_LOCAL)
//   Reader<ControlAction> → ControlHold → F_h, F_c [L/min], held until the next one
//
// All values on the wire are absolute, in these units (the controller's plant file,
// mixing_tank_plant.yaml, names the same units and operating point).
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

#include "cold_feed_pattern.h"
#include "control_hold.h"
#include "loop_record.h"
#include "mixing_tank.h"
#include "tank_endpoints.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitTimeout = 3;

constexpr double kSampleTimeMin = 0.5;  // 30 s, as the controller's plant file says

std::atomic<bool> g_stop{false};
void RequestStop(int) { g_stop.store(true); }

struct Options {
  int domain = 0;
  std::string loop_id = "mixing-tank";
  std::string qos_file = MIXING_TANK_DEFAULT_QOS_FILE;  // the installed neurodmc profiles
  bool udp = false;
  double time_scale = 1.0;
  double period_s = 0.0;  // 0: from --time-scale
  int cycles = 0;
  std::string pattern = "steps";
  double level_setpoint = 1.0;
  double temperature_setpoint = 50.0;
  bool open_loop = false;
  std::string summary;
  int wait_readers = 1;
  double discovery_timeout = 15.0;
  double first_control_timeout = 10.0;
};

// Sleeps until `when`, waking at least every 100 ms to see a stop request.
void SleepUntil(Clock::time_point when) {
  while (!g_stop.load()) {
    const auto now = Clock::now();
    if (now >= when) return;
    std::this_thread::sleep_for(std::min<Clock::duration>(when - now, 100ms));
  }
}

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

int Run(const Options& options) {
  const mixing_tank::TankParameters parameters;
  const mixing_tank::OperatingPoint operating_point;
  mixing_tank::MixingTank tank(parameters, operating_point, kSampleTimeMin);
  const mixing_tank::ColdFeedPattern pattern(mixing_tank::ParsePatternKind(options.pattern),
                                             operating_point.cold_supply_c);
  const int cycle_samples =
      static_cast<int>(mixing_tank::ColdFeedPattern::kCycleMin / kSampleTimeMin);
  const std::uint64_t total =
      static_cast<std::uint64_t>(options.cycles) * cycle_samples;  // 0: no end
  const double time_scale =
      options.period_s > 0.0 ? kSampleTimeMin * 60.0 / options.period_s : options.time_scale;
  const double period_s = kSampleTimeMin * 60.0 / time_scale;
  const std::array<double, 2> setpoint{options.level_setpoint, options.temperature_setpoint};

  mixing_tank::ControlHold hold({operating_point.hot_flow, operating_point.cold_flow});
  mixing_tank::TankEndpoints endpoints(
      options.domain, options.qos_file,
      options.udp ? "neurodmc_participant_udp" : "neurodmc_participant", options.loop_id,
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
  mixing_tank::LoopRecord record(kSampleTimeMin, cycle_samples);
  std::array<double, 2> flows{operating_point.hot_flow, operating_point.cold_flow};
  std::uint64_t unanswered_at_tick = 0, clamped = 0, k = 0;
  Clock::time_point next_tick = Clock::now();

  for (; (total == 0 || k < total) && !g_stop.load(); ++k) {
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
    // The disturbance first: the controller pairs the two by sequence number either way.
    if (!endpoints.Write(disturbance) || !endpoints.Write(measurement)) {
      std::fprintf(stderr, "mixing-tank-plant: a write failed at sample %llu\n",
                   static_cast<unsigned long long>(k));
      return kExitFailure;
    }

    if (options.open_loop) {
      SleepUntil(next_tick += std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(period_s)));
    } else if (k == 0) {
      // Sample 0 is a handshake: discovery is not symmetric, so the controller's readers may
      // not know our writers yet and drop the first sample. Offer it again every second.
      const auto give_up = Clock::now() + Seconds(options.first_control_timeout);
      while (!hold.WaitFor(0, 1s)) {
        if (g_stop.load()) break;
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
                     std::chrono::duration<double>(period_s)));
      if (!hold.Current(k, &flows)) ++unanswered_at_tick;
    }
    if (tank.Advance(flows[0], flows[1], cold_supply)) ++clamped;

    if (record.cycle_just_completed()) {
      const mixing_tank::CycleRecord& c = record.cycles().back();
      std::printf(
          "cycle %zu: ISE level %.4g m2.min, temperature %.4g C2.min; mean |r-y| %.4g m, "
          "%.4g C; %llu late or missing controls so far\n",
          record.cycles().size(), c.ise[0], c.ise[1], c.mean_abs_error[0], c.mean_abs_error[1],
          static_cast<unsigned long long>(unanswered_at_tick));
      std::fflush(stdout);
    }
  }

  mixing_tank::RunFacts facts;
  if (!options.open_loop && k > 0) {
    // A control still on its way is late, not missing; and the controller should get the
    // last measurements before we leave.
    (void)hold.WaitFor(k - 1, g_stop.load() ? 0s : 1s);
    if (!g_stop.load() && !endpoints.MeasurementsAcknowledged(5s)) {
      std::fprintf(stderr, "mixing-tank-plant: warning: not every measurement was acknowledged\n");
    }
    const mixing_tank::ControlCounts counts = hold.counts();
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
  if (!options.summary.empty()) mixing_tank::WriteSummary(options.summary, facts, record);
  std::printf("done: %llu samples, %llu late and %llu missing controls, %llu clamped\n",
              static_cast<unsigned long long>(k),
              static_cast<unsigned long long>(facts.late_controls),
              static_cast<unsigned long long>(facts.missing_controls),
              static_cast<unsigned long long>(clamped));
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mixing-tank-plant: a heated blending tank (level and temperature; hot and cold "
      "flows; measured cold-supply temperature) on the neurodmc DDS contract. Run "
      "neurodmc-controller with tools/examples/mixing_tank/mixing_tank.yaml beside it."};
  Options options;
  app.add_option("--domain", options.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--loop-id", options.loop_id, "the loop's key on every topic")
      ->capture_default_str();
  app.add_option("--qos", options.qos_file, "the neurodmc QoS profile file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_flag("--udp", options.udp, "UDPv4 only (no shared-memory segments)");
  auto* scale = app.add_option("--time-scale", options.time_scale,
                               "plant minutes run this many times faster than the wall clock")
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
  app.add_option("--period", options.period_s,
                 "wall-clock seconds per 30-s sample (instead of --time-scale)")
      ->check(CLI::PositiveNumber)
      ->excludes(scale);
  app.add_option("--cycles", options.cycles,
                 "60-min cycles of the disturbance pattern (0: until stopped)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--pattern", options.pattern, "cold-supply temperature: steps, sine or hold")
      ->check(CLI::IsMember({"steps", "sine", "hold"}))
      ->capture_default_str();
  app.add_option("--level-setpoint", options.level_setpoint, "m")
      ->check(CLI::Range(0.1, 1.9))
      ->capture_default_str();
  app.add_option("--temperature-setpoint", options.temperature_setpoint, "°C")
      ->check(CLI::Range(25.0, 75.0))
      ->capture_default_str();
  app.add_flag(
      "--open-loop", options.open_loop,
      "no controller: the flows stay at the operating point (the disturbance's own effect)");
  app.add_option("--summary", options.summary,
                 "write a JSON summary (ISE per cycle, control counts) at exit");
  app.add_option("--wait-readers", options.wait_readers,
                 "measurement readers to wait for before the first sample (controller + monitors)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout", options.discovery_timeout,
                 "seconds to wait for the controller")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--first-control-timeout", options.first_control_timeout,
                 "seconds to wait for the answer to the first sample")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help().c_str());
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mixing-tank-plant: %s (see --help)\n", e.what());
    return kExitBadInput;
  }
  struct sigaction action {};
  action.sa_handler = RequestStop;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  try {
    return Run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mixing-tank-plant: %s\n", e.what());
    return kExitFailure;
  }
}
