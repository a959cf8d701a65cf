// The monitor's recorder (SampleLog) alone, without DDS: how many samples a second it
// commits to SQLite (WAL, one transaction per batch the writer thread finds queued) while
// 1000 loops' four topics are appended as fast as the caller can.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "tools/monitor/sample_log.h"

namespace {

using neurodmc::monitor::LogMeta;
using neurodmc::monitor::SampleLog;

LogMeta AllLoopsMeta() {
  LogMeta meta;
  meta.all_loops = true;
  meta.shape = {2, 2, 1, 3.0, 107};
  meta.names = {{"x_d", "x_b"}, {"R", "S"}, {"F"}};
  meta.time_unit = "min";
  meta.config = "wood_berry.yaml";
  meta.started_at = "2026-01-01T00:00:00Z";
  return meta;
}

// One iteration: a sample of each of 1000 loops, Measurement + Disturbance + ControlAction +
// ControllerStatus (4000 rows), appended, then committed (Flush). Items per second counts
// loop-samples (the four rows of one loop's sample are one).
void BM_RecordThousandLoopsOneSampleEach(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("neurodmc-recorder-bench-" + std::to_string(getpid()) + ".db"))
                               .string();
  {
    SampleLog log(path, AllLoopsMeta(), {"recorder_bench", true});
    neurodmc::Measurement m;
    neurodmc::Disturbance d;
    neurodmc::ControlAction c;
    neurodmc::ControllerStatus s;
    m.values({96.1, 0.52});
    d.values({2.45});
    c.u({1.95, 1.71});
    c.u_dmc({0.01, -0.02});
    c.u_network({0.0, 0.01});
    s.delta_u_model({0.001, 0.002});
    s.delta_u_disturbance({0.0, 0.001});
    s.disturbance_estimate({0.01, 0.02});
    s.setpoint({96.0, 0.5});
    std::uint64_t k = 0;
    bool failed = false;
    for (auto _ : state) {
      for (int i = 0; i < 1000; ++i) {
        const std::string id = "loop-" + std::to_string(i);
        for (auto* item_id : {&m.loop_id(), &d.loop_id(), &c.loop_id(), &s.loop_id()}) {
          *item_id = id;
        }
        m.sequence_number(k);
        d.sequence_number(k);
        c.sequence_number(k);
        s.sequence_number(k);
        log.Append(m);
        log.Append(d);
        log.Append(c);
        log.Append(s);
      }
      failed = failed || !log.Flush(std::chrono::seconds(60));
      ++k;
    }
    if (failed) state.SkipWithError("a flush failed or timed out");
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1000);
  }
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", ".lock"}) {
    std::filesystem::remove(path + suffix, ignored);
  }
}
// Real time: the work is on the recorder's writer thread, not the one timed by default.
BENCHMARK(BM_RecordThousandLoopsOneSampleEach)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
