#include "controller/app/controller_checkpoint.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// The node memory: the lines a checkpoint carries after its weights, in a version-2 weight
// file (learner/weight_file.cc has the header, the weights and the closing "end"). One item
// per line, in this order; a vector is its length, then its values (%.17g, as the weights):
//   node_memory 1
//   loop wood-berry                 (the loop id; bytes outside '!'..'~', and '%', as %XX)
//   sizes 2 2 1                     (CVs, MVs, measured disturbances)
//   dmc.free_response 62 <values>   dmc.u_dmc 2 ...   dmc.last_disturbance 1 ...
//   learner 1                       (0: no network, and no learner.* lines follow)
//   learner.bpp.history 1 4 <values, row by row>   learner.bpp.newest 3
//   learner.bpp.input 4 ...         learner.has_previous 1
//   learner.previous_pass 3         (its layers, one "learner.layer N ..." line each)
//   u 2 ...   in_force 2 ...   u_network 2 ...
//   point.outputs 2 ...   point.inputs 2 ...   point.disturbances 1 ...
//   point.capture 0 0 0             (outputs, inputs, disturbances still to be captured)
//   setpoint none | setpoint 2 ...  last_used none | last_used 1050
//   first_step 0   last_move_trusted 1   automatic 1   learning 1
//   counters.samples 1051 ...       (one line per NodeCounters field)
// Every line is required: a file cut short fails in the learner's loader (no "end"), a
// garbled one here, with its line number.

namespace neurodmc::controller {
namespace {

constexpr const char* kMemoryMagic = "node_memory";

struct CounterLine {
  const char* key;
  std::uint64_t NodeCounters::*field;
};
constexpr CounterLine kCounterLines[] = {
    {"counters.samples", &NodeCounters::samples},
    {"counters.rejected", &NodeCounters::rejected},
    {"counters.late", &NodeCounters::late},
    {"counters.held", &NodeCounters::held},
    {"counters.overridden", &NodeCounters::overridden},
    {"counters.rollbacks", &NodeCounters::rollbacks},
    {"counters.constrained", &NodeCounters::constrained},
    {"counters.qp_failures", &NodeCounters::qp_failures},
    {"counters.guarded", &NodeCounters::guarded},
};
// A counter added to NodeCounters needs its line above, or a restart would lose it.
static_assert(sizeof(kCounterLines) / sizeof(kCounterLines[0]) * sizeof(std::uint64_t) ==
                  sizeof(NodeCounters),
              "every NodeCounters field needs a line in kCounterLines");

std::string EncodeLoopId(const std::string& id) {
  std::string out;
  for (const char c : id) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte > 0x20 && byte < 0x7f && c != '%') {
      out += c;
    } else {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", byte);
      out += escaped;
    }
  }
  return out;
}

// Formats the memory's lines; a non-finite value is refused (LoadCheckpoint would refuse it).
class MemoryWriter {
 public:
  explicit MemoryWriter(const std::string& path) : path_(path) { text_.reserve(1 << 14); }

  void Text(const char* key, const std::string& value) {
    text_ += key;
    if (!value.empty()) text_ += ' ' + value;
    text_ += '\n';
  }
  void Count(const char* key, std::uint64_t value) {
    char number[32];
    std::snprintf(number, sizeof number, "%" PRIu64, value);
    Text(key, number);
  }
  void Flag(const char* key, bool value) { Text(key, value ? "1" : "0"); }
  void Vector(const char* key, const Eigen::VectorXd& values) {
    text_ += key;
    AppendCount(static_cast<std::uint64_t>(values.size()));
    for (Eigen::Index i = 0; i < values.size(); ++i) AppendNumber(key, values[i]);
    text_ += '\n';
  }
  void Matrix(const char* key, const Eigen::MatrixXd& values) {
    text_ += key;
    AppendCount(static_cast<std::uint64_t>(values.rows()));
    AppendCount(static_cast<std::uint64_t>(values.cols()));
    for (Eigen::Index r = 0; r < values.rows(); ++r) {
      for (Eigen::Index c = 0; c < values.cols(); ++c) AppendNumber(key, values(r, c));
    }
    text_ += '\n';
  }
  const std::string& text() const { return text_; }

 private:
  void AppendCount(std::uint64_t value) {
    char number[32];
    std::snprintf(number, sizeof number, " %" PRIu64, value);
    text_ += number;
  }
  void AppendNumber(const char* key, double value) {
    if (!std::isfinite(value)) {
      throw std::runtime_error("SaveCheckpoint: cannot write checkpoint file '" + path_ +
                               "': the node memory has a non-finite value in '" + key + "'");
    }
    char number[32];
    // 17 significant digits identify every double, so strtod gets the same bits back.
    std::snprintf(number, sizeof number, " %.17g", value);
    text_ += number;
  }

  const std::string& path_;
  std::string text_;
};

// Reads the memory's lines back, each error naming the file and the line.
class MemoryReader {
 public:
  MemoryReader(const std::string& path, const learner::WeightFileTrailer& trailer)
      : path_(path), trailer_(trailer) {}

  [[noreturn]] void Fail(const std::string& reason) const {
    throw std::runtime_error("LoadCheckpoint: checkpoint file '" + path_ + "': " + reason);
  }
  // About the line read last.
  [[noreturn]] void FailHere(const std::string& reason) const {
    Fail("line " + std::to_string(trailer_.first_line + static_cast<int>(next_) - 1) + ": " +
         reason);
  }

  // The next line's values (its tokens after @p key); @p count of them, or any (-1).
  const std::vector<std::string>& Expect(const std::string& key, int count) {
    if (next_ >= trailer_.lines.size()) {
      Fail("malformed (truncated?): the node memory ends where '" + key + "' was expected");
    }
    Split(trailer_.lines[next_++]);
    if (tokens_.empty() || tokens_.front() != key) {
      FailHere("malformed: expected '" + key + "', got '" +
               (tokens_.empty() ? std::string() : tokens_.front()) + "'");
    }
    values_.assign(tokens_.begin() + 1, tokens_.end());
    if (count >= 0 && static_cast<int>(values_.size()) != count) {
      FailHere("wrong count: '" + key + "' needs " + std::to_string(count) + " values, got " +
               std::to_string(values_.size()));
    }
    return values_;
  }

  std::uint64_t Count(const std::string& key) { return ParseCount(key, Expect(key, 1)[0]); }
  bool Flag(const std::string& key) { return ParseFlag(key, Expect(key, 1)[0]); }
  std::vector<std::uint64_t> Counts(const std::string& key, int count) {
    std::vector<std::uint64_t> counts;
    for (const std::string& value : Expect(key, count)) counts.push_back(ParseCount(key, value));
    return counts;
  }
  // 0 or 1 each.
  std::vector<std::uint64_t> Flags(const std::string& key, int count) {
    std::vector<std::uint64_t> flags;
    for (const std::string& value : Expect(key, count)) flags.push_back(ParseFlag(key, value));
    return flags;
  }
  // "key none" or "key N".
  std::optional<std::uint64_t> OptionalCount(const std::string& key) {
    const std::string& value = Expect(key, 1)[0];
    if (value == "none") return std::nullopt;
    return ParseCount(key, value);
  }
  // @p size: the length it must have (-1: any).
  Eigen::VectorXd Vector(const std::string& key, long size = -1) {
    return VectorFrom(key, Expect(key, -1), size);
  }
  std::optional<Eigen::VectorXd> OptionalVector(const std::string& key, long size) {
    const std::vector<std::string>& values = Expect(key, -1);
    if (values.size() == 1 && values[0] == "none") return std::nullopt;
    return VectorFrom(key, values, size);
  }
  Eigen::MatrixXd Matrix(const std::string& key) {
    const std::vector<std::string>& values = Expect(key, -1);
    if (values.size() < 2) FailHere("wrong count: '" + key + "' needs its rows and columns");
    const std::uint64_t rows = ParseCount(key, values[0]);
    const std::uint64_t cols = ParseCount(key, values[1]);
    if (rows > kMaxValues || cols > kMaxValues || rows * cols != values.size() - 2) {
      FailHere("wrong count: '" + key + "' is " + values[0] + " x " + values[1] +
               ", the line has " + std::to_string(values.size() - 2) + " values");
    }
    Eigen::MatrixXd matrix(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
      for (Eigen::Index c = 0; c < matrix.cols(); ++c) {
        matrix(r, c) = ParseNumber(key, values[2 + r * matrix.cols() + c]);
      }
    }
    return matrix;
  }
  std::string LoopId() {
    const std::vector<std::string>& values = Expect("loop", -1);
    if (values.size() > 1) FailHere("malformed: a loop id has no spaces (they are written %20)");
    std::string id;
    const std::string& text = values.empty() ? std::string() : values[0];
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] != '%') {
        id += text[i];
        continue;
      }
      char* end = nullptr;
      const std::string hex = text.substr(i + 1, 2);
      const long byte = std::strtol(hex.c_str(), &end, 16);
      if (hex.size() != 2 || *end != '\0') FailHere("malformed: a bad %XX escape in the loop id");
      id += static_cast<char>(byte);
      i += 2;
    }
    return id;
  }
  // Nothing but blank lines may follow the memory.
  void ExpectEnd() {
    while (next_ < trailer_.lines.size()) {
      Split(trailer_.lines[next_++]);
      if (!tokens_.empty()) FailHere("malformed: '" + tokens_.front() + "' after the node memory");
    }
  }

 private:
  // No vector of a controller comes near this; a garbled length must not allocate wildly.
  static constexpr std::uint64_t kMaxValues = 10000000;

  void Split(const std::string& line) {
    tokens_.clear();
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) tokens_.emplace_back(line, i, j - i);
      i = j;
    }
  }
  Eigen::VectorXd VectorFrom(const std::string& key, const std::vector<std::string>& values,
                             long size) {
    if (values.empty()) FailHere("wrong count: '" + key + "' needs its length");
    const std::uint64_t n = ParseCount(key, values[0]);
    if (n > kMaxValues || n != values.size() - 1) {
      FailHere("wrong count: '" + key + "' says " + values[0] + " values, the line has " +
               std::to_string(values.size() - 1));
    }
    if (size >= 0 && n != static_cast<std::uint64_t>(size)) {
      FailHere("wrong count: '" + key + "' has " + values[0] + " values, 'sizes' says " +
               std::to_string(size));
    }
    Eigen::VectorXd vector(static_cast<Eigen::Index>(n));
    for (Eigen::Index i = 0; i < vector.size(); ++i) vector[i] = ParseNumber(key, values[1 + i]);
    return vector;
  }
  std::uint64_t ParseCount(const std::string& key, const std::string& token) const {
    errno = 0;
    char* end = nullptr;
    const unsigned long long value = std::strtoull(token.c_str(), &end, 10);
    if (token.empty() || token[0] < '0' || token[0] > '9' || *end != '\0' || errno == ERANGE) {
      FailHere("malformed: '" + token + "' in '" + key + "' is not a count");
    }
    return value;
  }
  bool ParseFlag(const std::string& key, const std::string& token) const {
    if (token != "0" && token != "1") FailHere("malformed: '" + key + "' must be 0 or 1");
    return token == "1";
  }
  double ParseNumber(const std::string& key, const std::string& token) const {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0') {
      FailHere("malformed: '" + token + "' in '" + key + "' is not a number");
    }
    if (!std::isfinite(value)) FailHere("non-finite value '" + token + "' in '" + key + "'");
    return value;
  }

  const std::string& path_;
  const learner::WeightFileTrailer& trailer_;
  std::size_t next_ = 0;
  std::vector<std::string> tokens_;
  std::vector<std::string> values_;
};

std::string Sizes(long rows, long cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

}  // namespace

void SaveCheckpoint(const std::string& path, const learner::Mlp& network, const NodeMemory& memory,
                    const std::string& loop_id, learner::Durability durability) {
  MemoryWriter out(path);
  out.Count(kMemoryMagic, kNodeMemoryVersion);
  out.Text("loop", EncodeLoopId(loop_id));
  const OperatingPoint& point = memory.point;
  out.Text("sizes", std::to_string(point.outputs.size()) + " " +
                        std::to_string(point.inputs.size()) + " " +
                        std::to_string(point.disturbances.size()));
  out.Vector("dmc.free_response", memory.dmc.free_response);
  out.Vector("dmc.u_dmc", memory.dmc.u_dmc);
  out.Vector("dmc.last_disturbance", memory.dmc.last_disturbance);
  out.Flag("learner", memory.learner.has_value());
  if (memory.learner) {
    const learner::LearnerMemory& learner = *memory.learner;
    out.Matrix("learner.bpp.history", learner.bpp.history);
    out.Count("learner.bpp.newest", static_cast<std::uint64_t>(learner.bpp.newest));
    out.Vector("learner.bpp.input", learner.bpp.input);
    out.Flag("learner.has_previous", learner.has_previous);
    out.Count("learner.previous_pass", learner.previous_pass.size());
    for (const Eigen::VectorXd& layer : learner.previous_pass) out.Vector("learner.layer", layer);
  }
  out.Vector("u", memory.u);
  out.Vector("in_force", memory.in_force);
  out.Vector("u_network", memory.u_network);
  out.Vector("point.outputs", point.outputs);
  out.Vector("point.inputs", point.inputs);
  out.Vector("point.disturbances", point.disturbances);
  out.Text("point.capture", std::string(point.capture_outputs ? "1" : "0") +
                                (point.capture_inputs ? " 1" : " 0") +
                                (point.capture_disturbances ? " 1" : " 0"));
  if (memory.setpoint) {
    out.Vector("setpoint", *memory.setpoint);
  } else {
    out.Text("setpoint", "none");
  }
  if (memory.last_used) {
    out.Count("last_used", *memory.last_used);
  } else {
    out.Text("last_used", "none");
  }
  out.Flag("first_step", memory.first_step);
  out.Flag("last_move_trusted", memory.last_move_trusted);
  out.Flag("automatic", memory.automatic);
  out.Flag("learning", memory.learning);
  for (const CounterLine& line : kCounterLines) out.Count(line.key, memory.counters.*line.field);
  learner::SaveWeights(network, path, out.text(), durability);
}

Checkpoint LoadCheckpoint(const std::string& path) {
  learner::WeightFileTrailer trailer;
  Checkpoint checkpoint{learner::LoadWeights(path, &trailer), {}, std::nullopt};
  if (trailer.version == learner::kWeightFileVersion) return checkpoint;  // the weights alone
  MemoryReader in(path, trailer);
  const std::uint64_t version = in.Count(kMemoryMagic);
  if (version != kNodeMemoryVersion) {
    in.FailHere("unsupported node memory version " + std::to_string(version) +
                " (this build reads " + std::to_string(kNodeMemoryVersion) + ")");
  }
  checkpoint.loop_id = in.LoopId();
  const std::vector<std::uint64_t> sizes = in.Counts("sizes", 3);
  const long ny = static_cast<long>(sizes[0]), nu = static_cast<long>(sizes[1]),
             nd = static_cast<long>(sizes[2]);
  NodeMemory memory;
  memory.dmc.free_response = in.Vector("dmc.free_response");
  memory.dmc.u_dmc = in.Vector("dmc.u_dmc", nu);
  memory.dmc.last_disturbance = in.Vector("dmc.last_disturbance");
  if (in.Flag("learner")) {
    learner::LearnerMemory& learner = memory.learner.emplace();
    learner.bpp.history = in.Matrix("learner.bpp.history");
    const std::uint64_t newest = in.Count("learner.bpp.newest");
    if (newest >=
        static_cast<std::uint64_t>(std::max<Eigen::Index>(learner.bpp.history.cols(), 1))) {
      in.FailHere("malformed: 'learner.bpp.newest' is outside the history's " +
                  std::to_string(learner.bpp.history.cols()) + " columns");
    }
    learner.bpp.newest = static_cast<int>(newest);
    learner.bpp.input = in.Vector("learner.bpp.input");
    learner.has_previous = in.Flag("learner.has_previous");
    const std::uint64_t layers = in.Count("learner.previous_pass");
    if (layers > 1000) in.FailHere("malformed: " + std::to_string(layers) + " layers");
    for (std::uint64_t l = 0; l < layers; ++l) {
      learner.previous_pass.push_back(in.Vector("learner.layer"));
    }
  }
  memory.u = in.Vector("u", nu);
  memory.in_force = in.Vector("in_force", nu);
  memory.u_network = in.Vector("u_network", nu);
  OperatingPoint& point = memory.point;
  point.outputs = in.Vector("point.outputs", ny);
  point.inputs = in.Vector("point.inputs", nu);
  point.disturbances = in.Vector("point.disturbances", nd);
  const std::vector<std::uint64_t> capture = in.Flags("point.capture", 3);
  point.capture_outputs = capture[0] == 1;
  point.capture_inputs = capture[1] == 1;
  point.capture_disturbances = capture[2] == 1;
  memory.setpoint = in.OptionalVector("setpoint", ny);
  memory.last_used = in.OptionalCount("last_used");
  memory.first_step = in.Flag("first_step");
  memory.last_move_trusted = in.Flag("last_move_trusted");
  memory.automatic = in.Flag("automatic");
  memory.learning = in.Flag("learning");
  for (const CounterLine& line : kCounterLines) memory.counters.*line.field = in.Count(line.key);
  in.ExpectEnd();
  checkpoint.memory = std::move(memory);
  return checkpoint;
}

std::string MemoryMisfit(const NodeMemory& memory, const ControllerNode& node) {
  const NodeMemory own = node.memory();
  const OperatingPoint& p = memory.point;
  const OperatingPoint& q = own.point;
  if (p.outputs.size() != q.outputs.size() || p.inputs.size() != q.inputs.size() ||
      p.disturbances.size() != q.disturbances.size()) {
    return "the checkpoint is of a loop with " + std::to_string(p.outputs.size()) + " CVs, " +
           std::to_string(p.inputs.size()) + " MVs and " + std::to_string(p.disturbances.size()) +
           " measured disturbances; this one has " + std::to_string(q.outputs.size()) + ", " +
           std::to_string(q.inputs.size()) + " and " + std::to_string(q.disturbances.size());
  }
  const auto vector_misfit = [](const char* what, const Eigen::VectorXd& a,
                                const Eigen::VectorXd& b, const char* why) {
    return a.size() == b.size()
               ? std::string()
               : std::string("the checkpoint's ") + what + " has " + std::to_string(a.size()) +
                     " values, this loop's " + std::to_string(b.size()) + " (" + why + ")";
  };
  for (const std::string& misfit :
       {vector_misfit("DMC free response", memory.dmc.free_response, own.dmc.free_response,
                      "another model or prediction horizon"),
        vector_misfit("DMC U_c", memory.dmc.u_dmc, own.dmc.u_dmc, "another model"),
        vector_misfit("DMC last disturbance", memory.dmc.last_disturbance, own.dmc.last_disturbance,
                      "another model"),
        vector_misfit("MVs sent", memory.u, own.u, "another plant"),
        vector_misfit("MVs in force", memory.in_force, own.in_force, "another plant"),
        vector_misfit("U_n", memory.u_network, own.u_network, "another plant")}) {
    if (!misfit.empty()) return misfit;
  }
  if (memory.setpoint && memory.setpoint->size() != q.outputs.size()) {
    return "the checkpoint's set point has " + std::to_string(memory.setpoint->size()) +
           " values, this loop has " + std::to_string(q.outputs.size()) + " CVs";
  }
  if (memory.learner.has_value() != own.learner.has_value()) {
    return memory.learner ? "the checkpoint has a network's memory, this loop has no network"
                          : "the checkpoint has no network's memory, this loop has a network";
  }
  if (!memory.learner) return {};
  const learner::LearnerMemory& a = *memory.learner;
  const learner::LearnerMemory& b = *own.learner;
  if (a.bpp.history.rows() != b.bpp.history.rows() ||
      a.bpp.history.cols() != b.bpp.history.cols() || a.bpp.input.size() != b.bpp.input.size() ||
      a.bpp.newest < 0 || a.bpp.newest >= a.bpp.history.cols()) {
    return "the checkpoint's BPP history is " + Sizes(a.bpp.history.rows(), a.bpp.history.cols()) +
           " with input " + std::to_string(a.bpp.input.size()) + ", this loop's " +
           Sizes(b.bpp.history.rows(), b.bpp.history.cols()) + " with input " +
           std::to_string(b.bpp.input.size()) + " (other delays or disturbances)";
  }
  bool pass_fits = a.previous_pass.size() == b.previous_pass.size();
  for (std::size_t l = 0; pass_fits && l < a.previous_pass.size(); ++l) {
    pass_fits = a.previous_pass[l].size() == b.previous_pass[l].size();
  }
  if (!pass_fits) {
    std::string layers_a, layers_b;
    for (const auto& layer : a.previous_pass) layers_a += " " + std::to_string(layer.size());
    for (const auto& layer : b.previous_pass) layers_b += " " + std::to_string(layer.size());
    return "the checkpoint's last forward pass has layers" + layers_a + ", this loop's network" +
           layers_b;
  }
  return {};
}

}  // namespace neurodmc::controller
