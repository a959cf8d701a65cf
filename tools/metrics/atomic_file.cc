#include "tools/metrics/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace neurodmc::metrics {

void WriteTextFile(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(path + ": cannot write");
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace neurodmc::metrics
