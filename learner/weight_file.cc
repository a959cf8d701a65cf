#include "learner/weight_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// The format, one item per line, '\n' line ends:
//   neurodmc-weights 1
//   layer_sizes 4 10 2
//   bias 0
//   matrix 0 10 4          (index l, rows N^{l+1}, cols N^l + bias)
//   <rows lines of cols weights, %.17g, separated by one space>
//   matrix 1 2 10
//   ...
//   end 3f1c0a9e5b7d2c41    (FNV-1a 64 of every byte before this line, 16 hex digits)
// The closing "end" makes a file cut short at any byte fail to load, and its checksum one
// changed anywhere (a file of an older build has "end" alone, and loads). Version 2 is the same
// with lines of another layer between the last matrix and "end" (a controller checkpoint's
// memory, controller/app/controller_checkpoint.cc), handed back to it unread.

namespace neurodmc::learner {
namespace {

constexpr const char* kMagic = "neurodmc-weights";

std::string ErrnoText() { return std::strerror(errno); }

[[noreturn]] void FailSave(const std::string& path, const std::string& reason) {
  throw std::runtime_error("SaveWeights: cannot write weight file '" + path + "': " + reason);
}

// FNV-1a, 64 bits: a checksum of every byte before the "end" line. Not a defence against
// tampering (issue 14's), but a flipped bit or a spliced file is not loaded as weights.
std::uint64_t Checksum(const std::string& text, std::size_t length) {
  std::uint64_t hash = 14695981039346656037ull;
  for (std::size_t i = 0; i < length; ++i) {
    hash ^= static_cast<unsigned char>(text[i]);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string Hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// Appends printf-formatted text.
template <class... Args>
void Append(std::string* out, const char* format, Args... args) {
  char buffer[64];
  const int n = std::snprintf(buffer, sizeof buffer, format, args...);
  out->append(buffer, static_cast<std::size_t>(n));
}

// The whole file, its checksum on the "end" line.
std::string Contents(const Mlp& network, const std::string& trailer) {
  const int version = trailer.empty() ? kWeightFileVersion : kWeightFileVersionWithTrailer;
  std::string text;
  Append(&text, "%s %d\nlayer_sizes", kMagic, version);
  for (int size : network.layer_sizes()) Append(&text, " %d", size);
  Append(&text, "\nbias %d\n", network.has_bias() ? 1 : 0);
  const std::vector<Eigen::MatrixXd>& weights = network.weights();
  for (std::size_t l = 0; l < weights.size(); ++l) {
    const Eigen::MatrixXd& w = weights[l];
    Append(&text, "matrix %zu %td %td\n", l, static_cast<std::ptrdiff_t>(w.rows()),
           static_cast<std::ptrdiff_t>(w.cols()));
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      for (Eigen::Index c = 0; c < w.cols(); ++c) {
        // 17 significant digits identify every double, so strtod gets the same bits back.
        Append(&text, c == 0 ? "%.17g" : " %.17g", w(r, c));
      }
      text += '\n';
    }
  }
  text += trailer;
  text += "end " + Hex(Checksum(text, text.size())) + "\n";
  return text;
}

// Writes the contents into an already opened temporary file; false on an I/O error.
bool WriteContents(const std::string& contents, std::FILE* file) {
  return std::fwrite(contents.data(), 1, contents.size(), file) == contents.size() &&
         std::fflush(file) == 0 && std::ferror(file) == 0;
}

// Flushes the rename itself to disk; best effort, as some file systems refuse to sync a folder.
void SyncFolder(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

// A line of the file, split into whitespace-separated tokens, with its 1-based number.
struct Line {
  int number = 0;
  std::vector<std::string> tokens;
  std::string text;        // the whole line, without its line end (for a version-2 trailer)
  std::size_t offset = 0;  // of its first byte in the file
};

class Parser {
 public:
  Parser(std::string path, const std::string& text) : path_(std::move(path)) {
    std::size_t start = 0;
    int number = 0;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      const bool has_newline = end != std::string::npos;
      if (!has_newline) end = text.size();
      Line line;
      line.number = ++number;
      line.offset = start;
      line.text.assign(text, start,
                       end > start && text[end - 1] == '\r' ? end - start - 1 : end - start);
      std::size_t i = start;
      while (i < end) {
        while (i < end && IsSpace(text[i])) ++i;
        std::size_t j = i;
        while (j < end && !IsSpace(text[j])) ++j;
        if (j > i) line.tokens.emplace_back(text, i, j - i);
        i = j;
      }
      lines_.push_back(std::move(line));
      start = end + 1;
    }
  }

  [[noreturn]] void Fail(const std::string& reason) const {
    throw std::runtime_error("LoadWeights: weight file '" + path_ + "': " + reason);
  }
  [[noreturn]] void FailAt(const Line& line, const std::string& reason) const {
    Fail("line " + std::to_string(line.number) + ": " + reason);
  }

  // The next line, which must exist; `what` says what was expected there.
  const Line& Next(const std::string& what) {
    if (next_ >= lines_.size()) {
      Fail("malformed (truncated?): the file ends where " + what + " was expected");
    }
    return lines_[next_++];
  }

  // The next line, which must start with `keyword` and hold `count` more tokens (-1: any).
  const Line& Expect(const std::string& keyword, int count) {
    const Line& line = Next("'" + keyword + "'");
    if (line.tokens.empty() || line.tokens.front() != keyword) {
      FailAt(line, "malformed: expected '" + keyword + "', got '" +
                       (line.tokens.empty() ? std::string() : line.tokens.front()) + "'");
    }
    if (count >= 0 && static_cast<int>(line.tokens.size()) != count + 1) {
      FailAt(line, "wrong count: '" + keyword + "' needs " + std::to_string(count) +
                       " values, got " + std::to_string(line.tokens.size() - 1));
    }
    return line;
  }

  long ParseInteger(const Line& line, const std::string& token) const {
    errno = 0;
    char* end = nullptr;
    const long value = std::strtol(token.c_str(), &end, 10);
    if (token.empty() || *end != '\0' || errno == ERANGE) {
      FailAt(line, "malformed: '" + token + "' is not an integer");
    }
    return value;
  }

  double ParseWeight(const Line& line, const std::string& token) const {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0') {
      FailAt(line, "malformed: '" + token + "' is not a number");
    }
    if (!std::isfinite(value)) FailAt(line, "non-finite weight '" + token + "'");
    return value;
  }

  bool AtEnd() const { return next_ >= lines_.size(); }
  // Where @p line starts in the file: the bytes before it are what a checksum covers.
  static std::size_t Offset(const Line& line) { return line.offset; }
  // Whether the next line is `keyword`, alone or with one value (the checksum of "end");
  // false at the end of the file.
  bool NextIs(const std::string& keyword) const {
    return next_ < lines_.size() && !lines_[next_].tokens.empty() &&
           lines_[next_].tokens.size() <= 2 && lines_[next_].tokens.front() == keyword;
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

  std::string path_;
  std::vector<Line> lines_;
  std::size_t next_ = 0;
};

}  // namespace

void SaveWeights(const Mlp& network, const std::string& path, const std::string& trailer,
                 Durability durability) {
  for (const Eigen::MatrixXd& w : network.weights()) {
    // A NaN or Inf would write a file that LoadWeights rejects, so refuse it here.
    if (!w.allFinite()) FailSave(path, "the network has a non-finite weight");
  }
  // A unique temporary beside the target: rename is atomic only within one file system.
  static std::atomic<unsigned> counter{0};
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temporary = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) FailSave(path, "cannot create temporary file '" + temporary + "': " + ErrnoText());
  std::FILE* file = ::fdopen(fd, "w");
  if (file == nullptr) {
    const std::string reason = ErrnoText();
    ::close(fd);
    ::unlink(temporary.c_str());
    FailSave(path, "fdopen failed: " + reason);
  }
  const bool written = WriteContents(Contents(network, trailer), file);
  std::string reason = written ? std::string() : "write failed: " + ErrnoText();
  // fsync before rename, so the new name never points at data still in the page cache.
  if (written && durability == Durability::kSynced && ::fsync(fd) != 0) {
    reason = "fsync failed: " + ErrnoText();
  }
  if (std::fclose(file) != 0 && reason.empty()) reason = "close failed: " + ErrnoText();
  if (reason.empty() && ::rename(temporary.c_str(), path.c_str()) != 0) {
    reason = "rename from '" + temporary + "' failed: " + ErrnoText();
  }
  if (!reason.empty()) {
    ::unlink(temporary.c_str());
    FailSave(path, reason);
  }
  if (durability == Durability::kSynced) SyncFolder(path);
}

Mlp LoadWeights(const std::string& path, WeightFileTrailer* trailer) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw std::runtime_error("LoadWeights: cannot open weight file '" + path + "': " + ErrnoText());
  }
  std::string text;
  char buffer[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, got);
  const bool read_error = std::ferror(file) != 0;
  std::fclose(file);
  if (read_error) throw std::runtime_error("LoadWeights: cannot read weight file '" + path + "'");

  Parser parser(path, text);
  const Line& header = parser.Next("the header '" + std::string(kMagic) + " " +
                                   std::to_string(kWeightFileVersion) + "'");
  if (header.tokens.size() != 2 || header.tokens[0] != kMagic) {
    parser.FailAt(header, "not a neurodmc weight file: the first line must be '" +
                              std::string(kMagic) + " " + std::to_string(kWeightFileVersion) + "'");
  }
  const long version = parser.ParseInteger(header, header.tokens[1]);
  if (version != kWeightFileVersion && version != kWeightFileVersionWithTrailer) {
    parser.FailAt(header, "unsupported version " + std::to_string(version) + " (this build reads " +
                              std::to_string(kWeightFileVersion) + " and " +
                              std::to_string(kWeightFileVersionWithTrailer) + ")");
  }

  const Line& sizes_line = parser.Expect("layer_sizes", -1);
  if (sizes_line.tokens.size() < 3) {
    parser.FailAt(sizes_line, "wrong count: layer_sizes needs at least 2 entries, got " +
                                  std::to_string(sizes_line.tokens.size() - 1));
  }
  std::vector<int> layer_sizes;
  for (std::size_t t = 1; t < sizes_line.tokens.size(); ++t) {
    const long size = parser.ParseInteger(sizes_line, sizes_line.tokens[t]);
    if (size < 1 || size > 1000000) {
      parser.FailAt(sizes_line, "layer size " + sizes_line.tokens[t] + " is out of [1, 1000000]");
    }
    layer_sizes.push_back(static_cast<int>(size));
  }
  const Line& bias_line = parser.Expect("bias", 1);
  const long bias = parser.ParseInteger(bias_line, bias_line.tokens[1]);
  if (bias != 0 && bias != 1) parser.FailAt(bias_line, "bias must be 0 or 1");

  // Every weight takes at least two bytes, so a corrupt size cannot make us allocate wildly.
  double total = 0.0;
  for (std::size_t l = 0; l + 1 < layer_sizes.size(); ++l) {
    total += static_cast<double>(layer_sizes[l + 1]) * static_cast<double>(layer_sizes[l] + bias);
  }
  if (total * 2.0 > static_cast<double>(text.size())) {
    parser.Fail("wrong count: the layer sizes need " + std::to_string(static_cast<long>(total)) +
                " weights, more than the file can hold (truncated?)");
  }

  Mlp network(layer_sizes, bias == 1);
  std::vector<Eigen::MatrixXd>& weights = network.mutable_weights();
  for (std::size_t l = 0; l < weights.size(); ++l) {
    Eigen::MatrixXd& w = weights[l];
    const Line& matrix_line = parser.Expect("matrix", 3);
    const long index = parser.ParseInteger(matrix_line, matrix_line.tokens[1]);
    const long rows = parser.ParseInteger(matrix_line, matrix_line.tokens[2]);
    const long cols = parser.ParseInteger(matrix_line, matrix_line.tokens[3]);
    if (index != static_cast<long>(l) || rows != w.rows() || cols != w.cols()) {
      parser.FailAt(matrix_line, "wrong count: expected 'matrix " + std::to_string(l) + " " +
                                     std::to_string(w.rows()) + " " + std::to_string(w.cols()) +
                                     "' for these layer sizes");
    }
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      const Line& row = parser.Next("row " + std::to_string(r) + " of matrix " + std::to_string(l));
      if (static_cast<Eigen::Index>(row.tokens.size()) != w.cols()) {
        parser.FailAt(row, "wrong count: matrix " + std::to_string(l) + " row " +
                               std::to_string(r) + " needs " + std::to_string(w.cols()) +
                               " weights, got " + std::to_string(row.tokens.size()));
      }
      for (Eigen::Index c = 0; c < w.cols(); ++c) w(r, c) = parser.ParseWeight(row, row.tokens[c]);
    }
  }
  WeightFileTrailer kept;
  kept.version = static_cast<int>(version);
  if (version == kWeightFileVersionWithTrailer) {
    while (!parser.NextIs("end")) {
      const Line& line = parser.Next("'end'");  // throws (truncated?) at the end of the file
      if (kept.lines.empty()) kept.first_line = line.number;
      kept.lines.push_back(line.text);
    }
  }
  const Line& end = parser.Expect("end", -1);
  if (end.tokens.size() > 2) parser.FailAt(end, "malformed: 'end' takes one checksum");
  // A file of an older build has no checksum; one written since has it, of every byte
  // before this line.
  if (end.tokens.size() == 2) {
    const std::string computed = Hex(Checksum(text, parser.Offset(end)));
    if (end.tokens[1] != computed) {
      parser.FailAt(end, "checksum mismatch: the file says " + end.tokens[1] +
                             ", its contents give " + computed +
                             " (changed or damaged after it was written)");
    }
  }
  if (trailer != nullptr) *trailer = std::move(kept);
  while (!parser.AtEnd()) {
    const Line& extra = parser.Next("nothing");
    if (!extra.tokens.empty()) parser.FailAt(extra, "malformed: content after 'end'");
  }
  return network;
}

}  // namespace neurodmc::learner
