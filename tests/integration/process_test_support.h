#pragma once

// Helpers for the tests that start the real processes: a domain and loop id of their own
// (tests/support/test_domain.h), the binaries, bounded waits, and the files the processes
// leave.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/test_domain.h"
#include "tests/support/test_folder.h"
#include "tests/support/wait_until.h"
#include "tools/process/child_process.h"

namespace neurodmc::testing {

inline std::string Binary(const std::string& name) {
  return std::string(NEURODMC_BINARY_DIR) + "/bin/" + name;
}

inline std::string WoodBerryScenario() {
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry.yaml";
}

// The command line of one process of a loop: the binary, the loop's --config, --domain and
// --loop-id, then the process's own arguments.
class LoopCommand {
 public:
  LoopCommand(int domain, std::string loop_id)
      : common_{"--config",  WoodBerryScenario(), "--domain", std::to_string(domain),
                "--loop-id", std::move(loop_id)} {}
  std::vector<std::string> operator()(const std::string& binary,
                                      const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> all{Binary(binary)};
    all.insert(all.end(), common_.begin(), common_.end());
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  }

 private:
  std::vector<std::string> common_;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline bool FileContains(const std::string& path, const std::string& fragment) {
  return ReadFile(path).find(fragment) != std::string::npos;
}

inline nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(ReadFile(path), nullptr, false);
}

// The wire carries absolute engineering values, so the DDS loop computes with (y_op + y) − y_op
// where the in-process run has y: the two agree to round-off, not to the bit. This bounds
// that round-off after a few cycles of learning (measured: below 1e-12).
inline constexpr double kWireRoundOff = 1e-9;

inline double RelativeDifference(double a, double b) {
  const double scale = std::max({std::abs(a), std::abs(b), 1e-300});
  return std::abs(a - b) / scale;
}

// The largest relative difference of two number lists; infinity if their lengths differ.
inline double MaxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, RelativeDifference(a[i], b[i]));
  return worst;
}

inline std::vector<double> JsonNumbers(const nlohmann::json& array) {
  std::vector<double> values;
  if (!array.is_array()) return values;
  for (const auto& v : array) values.push_back(v.get<double>());
  return values;
}

// ise_per_cycle ([[cycle 1 CV 1, CV 2, ...], ...]) of a summary.json, flattened.
inline std::vector<double> IsePerCycle(const nlohmann::json& summary) {
  std::vector<double> values;
  if (!summary.contains("ise_per_cycle")) return values;
  for (const auto& cycle : summary["ise_per_cycle"]) {
    for (const auto& v : cycle) values.push_back(v.get<double>());
  }
  return values;
}

// The ISE of one cycle of a summary's ise_per_cycle, summed over the CVs.
inline double CycleTotal(const nlohmann::json& cycle) {
  double total = 0;
  for (const auto& v : cycle) total += v.get<double>();
  return total;
}

// Those totals for every cycle of a summary.
inline std::vector<double> CycleTotals(const nlohmann::json& summary) {
  std::vector<double> totals;
  for (const auto& cycle : summary["ise_per_cycle"]) totals.push_back(CycleTotal(cycle));
  return totals;
}

// Every number of a text file after its first line (a weight file's header), up to a
// controller checkpoint's node memory (controller/app/controller_checkpoint.cc): the network's.
inline std::vector<double> NumbersAfterHeader(const std::string& path) {
  std::string text = ReadFile(path);
  text = text.substr(0, text.find("\nnode_memory "));
  text = text.substr(0, text.find("\nend"));  // not the checksum, which may look like a number
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  std::vector<double> values;
  std::string token;
  while (lines >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() && *end == '\0') values.push_back(v);
  }
  return values;
}

// What a process that does not end is doing: each thread's name and kernel wait channel,
// and a backtrace of every thread when gdb is installed. For the failure message of a test
// whose child hangs (a hang seen once at the exit of a plant in a network namespace).
inline std::string DescribeStuckProcess(pid_t pid) {
  std::string report = "threads of PID " + std::to_string(pid) + ":\n";
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  std::error_code error;
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    std::string name = ReadFile(task.path().string() + "/comm");
    if (!name.empty() && name.back() == '\n') name.pop_back();
    report += "  " + task.path().filename().string() + " " + name + " waits in " +
              ReadFile(task.path().string() + "/wchan") + "\n";
  }
  if (std::system("command -v gdb > /dev/null 2>&1") == 0) {
    const std::string out = ::testing::TempDir() + "stuck-" + std::to_string(pid) + ".txt";
    const std::string gdb =
        "gdb -p " + std::to_string(pid) + " -batch -ex 'thread apply all bt' > " + out + " 2>&1";
    if (std::system(gdb.c_str()) == 0) report += ReadFile(out);
  }
  return report;
}

// Whether no process runs under @p pid: none exists, or only its zombie is left (a child
// reparented to an init that has not reaped it yet has ended all the same).
inline bool ProcessGone(pid_t pid) {
  const std::string stat = ReadFile("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return true;
  const std::size_t paren = stat.rfind(')');  // the name in parentheses may hold spaces
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
}

// wb-train in-process (neurodmc-experiment), for the same seeds and cycles: the reference a
// loop over DDS must equal to round-off. Returns summary.json's experiments.wb_train.
inline nlohmann::json InProcessTraining(const std::string& folder, int cycles) {
  using namespace std::chrono_literals;
  process::ChildProcess experiment(
      {Binary("neurodmc-experiment"), "wb-train", "--cycles", std::to_string(cycles), "--out",
       folder, "--no-plots", "--quiet"},
      folder + ".log");
  EXPECT_EQ(experiment.Wait(60s).value_or(-1), 0) << ReadFile(folder + ".log");
  return ReadJson(folder + "/summary.json")["experiments"]["wb_train"];
}

}  // namespace neurodmc::testing
