#pragma once

// The readers of files take a path: a fuzz input is written to a file of a folder of the
// fuzzer's own (removed at exit), two levels below a link to the source tree's plant/, so
// that a scenario's relative paths (../../plant/models/...) resolve as they do from
// tools/scenarios.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace neurodmc::fuzz {

class FuzzFolder {
 public:
  FuzzFolder()
      : root_(std::filesystem::temp_directory_path() /
              ("neurodmc-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(root_ / "inputs" / "here");
    std::filesystem::create_directory_symlink(std::filesystem::path(NEURODMC_SOURCE_DIR) / "plant",
                                              root_ / "plant");
  }
  ~FuzzFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(root_, ignored);
  }
  FuzzFolder(const FuzzFolder&) = delete;
  FuzzFolder& operator=(const FuzzFolder&) = delete;

  /// Writes the input to inputs/here/input<suffix>; returns its path.
  std::string Write(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
    const std::filesystem::path path = root_ / "inputs" / "here" / ("input" + suffix);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path.string();
  }
  /// A path in the folder that does not exist yet (and is removed before each use).
  std::string Fresh(const std::string& name) {
    const std::filesystem::path path = root_ / "inputs" / "here" / name;
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    return path.string();
  }

 private:
  std::filesystem::path root_;
};

/// The one folder of this fuzzer process (a static: removed when it exits normally).
inline FuzzFolder& Folder() {
  static FuzzFolder folder;
  return folder;
}

}  // namespace neurodmc::fuzz
