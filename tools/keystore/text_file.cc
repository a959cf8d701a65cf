#include "tools/keystore/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace neurodmc::keystore {

std::string ReadTextFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteTextFile(const std::filesystem::path& file, const std::string& text,
                   std::filesystem::perms mode) {
  const auto bits = static_cast<mode_t>(mode);
  // Created with the final mode (never briefly readable by others), and fchmod'ed in case
  // the file existed with another mode or the umask took bits away.
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, bits);
  const auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(file.string() + ": cannot " + what + ": " + reason);
  };
  if (fd < 0) fail("create");
  if (::fchmod(fd, bits) != 0) fail("set the mode of");
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write");
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
  }
}

}  // namespace neurodmc::keystore
