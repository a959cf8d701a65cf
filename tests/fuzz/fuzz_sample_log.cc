// The monitor's sample log (SQLite, tools/monitor/sample_log.h) as ReadSampleLog reads it
// back (neurodmc-monitor export, replay, the reports): a file that is not a log, of another
// schema, or damaged must be refused with a runtime_error; one that reads gives its records
// in arrival order.
#include <cstdint>
#include <stdexcept>

#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_file.h"
#include "tools/monitor/log_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  // A fresh name each time: SQLite must not find a -wal or -shm of the previous input.
  fuzz::Folder().Fresh("input.db-wal");
  fuzz::Folder().Fresh("input.db-shm");
  const std::string path = fuzz::Folder().Write(data, size, ".db");
  try {
    const monitor::SampleLogContents log = monitor::ReadSampleLog(path);
    static_cast<void>(log.LoopIds());
    for (std::size_t i = 1; i < log.records.size(); ++i) {
      NEURODMC_FUZZ_EXPECT(log.records[i - 1].rx <= log.records[i].rx,
                           "the records come in arrival order");
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
