#include "tools/launch/launch_supervisor.h"

#include <filesystem>
#include <utility>

#include "tools/launch/ise_summary.h"
#include "tools/process/child_process.h"
#include "tools/process/process_support.h"

namespace neurodmc::launch {

namespace fs = std::filesystem;
using process::ChildProcess;
using Clock = std::chrono::steady_clock;

namespace {

Clock::time_point After(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

LaunchSupervisor::LaunchSupervisor(LaunchPlan plan, StopWait stop_wait, std::ostream& out,
                                   std::ostream& err)
    : plan_(std::move(plan)), stop_wait_(std::move(stop_wait)), out_(out), err_(err) {}

int LaunchSupervisor::Run() {
  using std::chrono::milliseconds;
  fs::create_directories(plan_.out);
  out_ << Headline(plan_) << std::endl;
  fs::remove(plan_.ready_file);
  // Should the launcher die without stopping them (SIGKILL, a crash), the kernel sends each
  // child SIGTERM, so that none runs on; they share the launcher's process group, so a
  // Ctrl-C at the terminal reaches all of them too.
  const auto child = [](std::string log) {
    process::ChildOptions options;
    options.log_path = std::move(log);
    options.end_with_parent = true;
    return options;
  };
  ChildProcess monitor(plan_.monitor, child(""));  // its live view is the user's
  ChildProcess controller(plan_.controller, child(plan_.controller_log));
  out_ << "monitor pid " << monitor.pid() << ", controller pid " << controller.pid() << std::endl;
  const Clock::time_point discovery_deadline = After(plan_.discovery_seconds);
  while (!fs::exists(plan_.ready_file)) {
    if (controller.Finished() || monitor.Finished() || Clock::now() > discovery_deadline ||
        stop_wait_(milliseconds(20))) {
      err_ << "the monitor and the controller did not find each other (see " << plan_.out
           << "/controller.log)\n";
      return process::kExitTimeout;
    }
  }
  ChildProcess plant(plan_.plant, child(plan_.plant_log));
  out_ << "plant pid " << plant.pid() << std::endl;

  const Clock::time_point deadline = After(plan_.run_seconds);
  int status = process::kExitOk;
  while (!plant.Finished()) {
    if (stop_wait_(milliseconds(100))) {
      out_ << "\ninterrupted: stopping every process\n";
      status = 130;
      break;
    }
    // The monitor may finish first (it stops at its sample count); only a failure counts.
    const bool monitor_failed = monitor.Finished() && monitor.Wait(std::chrono::seconds(0)) != 0;
    if (controller.Finished() || monitor_failed) {
      err_ << "\na process ended early (see " << plan_.out << "/*.log)\n";
      status = process::kExitFailure;
      break;
    }
    if (Clock::now() > deadline) {
      err_ << "\nthe run did not finish within " << plan_.run_seconds << " s\n";
      status = process::kExitTimeout;
      break;
    }
  }
  if (status == process::kExitOk) {
    const int plant_code = plant.Stop();
    if (plant_code != 0) {
      err_ << "the plant failed with exit code " << plant_code << " (see " << plan_.out
           << "/plant.log)\n";
      status = plant_code;
    }
    // The monitor stops by itself at its sample count, then exports.
    const auto monitor_code = monitor.Wait(std::chrono::seconds(30));
    if (!monitor_code || *monitor_code != 0) status = status ? status : process::kExitFailure;
  }
  plant.Stop();
  const int monitor_code = monitor.Stop();
  controller.Stop();
  std::error_code ignored;
  fs::remove(plan_.ready_file, ignored);  // it said "ready" to this launch only
  out_ << ResultsText(plan_);
  // A monitor that finished printed its report, ISE per cycle included: say it once.
  if (monitor_code != process::kExitOk) {
    out_ << IseSummary((fs::path(plan_.out) / "plots" / "summary.json").string(), plan_.loop_id);
  }
  out_.flush();
  return status;
}

}  // namespace neurodmc::launch
