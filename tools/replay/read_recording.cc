#include "tools/replay/read_recording.h"

#include <filesystem>
#include <fstream>

#include "tools/replay/csv_recording.h"
#include "tools/replay/log_recording.h"

namespace neurodmc::replay {

bool IsSqliteFile(const std::string& path) {
  static const std::string kMagic("SQLite format 3\0", 16);
  std::ifstream in(path, std::ios::binary);
  std::string head(kMagic.size(), '\0');
  return in.read(head.data(), static_cast<std::streamsize>(head.size())) && head == kMagic;
}

Recording ReadRecording(const std::string& path, const std::string& loop_id) {
  if (!std::filesystem::exists(path)) throw RecordingError(path + ": no such file");
  if (std::filesystem::is_directory(path)) throw RecordingError(path + ": is a directory");
  if (IsSqliteFile(path)) return ReadLogRecording(path, loop_id);
  if (!loop_id.empty()) {
    throw RecordingError(path +
                         ": a CSV recording holds one loop; --source-loop is for sample logs");
  }
  return ReadCsvRecording(path);
}

}  // namespace neurodmc::replay
