#include "learner/weight_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/random.h"

namespace neurodmc::learner {
namespace {

namespace fs = std::filesystem;

// Each test gets a fresh folder, so "no temporary file left behind" can be checked by listing.
class WeightFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::path(::testing::TempDir()) / "neurodmc-weights-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    folder_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }

  std::string PathOf(const std::string& name) const { return (folder_ / name).string(); }

  std::vector<std::string> FolderEntries() const {
    std::vector<std::string> names;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }

  static std::string ReadText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  static void WriteText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }

  // Loading must throw std::runtime_error whose message names the file and the reason.
  static void ExpectLoadError(const std::string& path, const std::string& reason) {
    try {
      LoadWeights(path);
      FAIL() << "expected std::runtime_error for " << path;
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
  }

  static Mlp MakeNet(std::vector<int> sizes, bool bias, std::uint64_t seed) {
    Mlp net(std::move(sizes), bias);
    net.InitializeRandom(seed, 1.0);
    return net;
  }

  fs::path folder_;
};

void ExpectBitIdentical(const Mlp& a, const Mlp& b) {
  ASSERT_EQ(a.layer_sizes(), b.layer_sizes());
  ASSERT_EQ(a.has_bias(), b.has_bias());
  for (std::size_t l = 0; l < a.weights().size(); ++l) {
    const Eigen::MatrixXd& wa = a.weights()[l];
    const Eigen::MatrixXd& wb = b.weights()[l];
    ASSERT_EQ(wa.rows(), wb.rows());
    ASSERT_EQ(wa.cols(), wb.cols());
    EXPECT_EQ(std::memcmp(wa.data(), wb.data(), sizeof(double) * wa.size()), 0) << "layer " << l;
  }
}

TEST_F(WeightFileTest, RoundTripIsBitIdentical) {
  for (const bool bias : {false, true}) {
    for (const std::vector<int>& sizes : {std::vector<int>{4, 10, 2}, {3, 5, 4, 2}}) {
      Mlp net = MakeNet(sizes, bias, 99);
      // Values that a short decimal form would not carry: a third, a subnormal, −0, extremes.
      std::vector<Eigen::MatrixXd>& w = net.mutable_weights();
      w[0](0, 0) = 1.0 / 3.0;
      w[0](0, 1) = std::numeric_limits<double>::denorm_min();
      w[0](0, 2) = -0.0;
      w[1](0, 0) = std::numeric_limits<double>::max();
      w[1](0, 1) = -std::numeric_limits<double>::min();
      w[1](1, 0) = 0.1 + 0.2;
      const std::string path = PathOf("net.weights");
      SaveWeights(net, path);
      const Mlp loaded = LoadWeights(path);
      ExpectBitIdentical(net, loaded);
      EXPECT_TRUE(std::signbit(loaded.weights()[0](0, 2)));

      // The same network gives the same bits out, for several inputs.
      Mlp sane = MakeNet(sizes, bias, 5);
      SaveWeights(sane, path);
      const Mlp sane_loaded = LoadWeights(path);
      ForwardPass pass_a = sane.MakeForwardPass();
      ForwardPass pass_b = sane_loaded.MakeForwardPass();
      Rng rng(3);
      for (int trial = 0; trial < 5; ++trial) {
        Eigen::VectorXd input(sane.num_inputs());
        for (Eigen::Index i = 0; i < input.size(); ++i) input[i] = UniformReal(rng, -2.0, 2.0);
        sane.Forward(input, &pass_a);
        sane_loaded.Forward(input, &pass_b);
        const Eigen::VectorXd& oa = pass_a.layer_outputs.back();
        const Eigen::VectorXd& ob = pass_b.layer_outputs.back();
        EXPECT_TRUE(oa == ob);
        EXPECT_EQ(std::memcmp(oa.data(), ob.data(), sizeof(double) * oa.size()), 0);
      }
    }
  }
}

TEST_F(WeightFileTest, FileStartsWithMagicAndVersion) {
  const std::string path = PathOf("net.weights");
  SaveWeights(MakeNet({2, 3, 1}, true, 1), path);
  const std::string text = ReadText(path);
  EXPECT_EQ(text.rfind("neurodmc-weights 1\nlayer_sizes 2 3 1\nbias 1\nmatrix 0 3 3\n", 0), 0u)
      << text;
  // "end" and the checksum: 16 hex digits.
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  EXPECT_EQ(last.size(), 4u + 16u + 1u) << last;
  EXPECT_EQ(last.rfind("end ", 0), 0u) << last;
  EXPECT_EQ(last.find_first_not_of("0123456789abcdef", 4), 20u) << last;
}

TEST_F(WeightFileTest, SaveReplacesAtomicallyAndLeavesNoTemporary) {
  const std::string path = PathOf("net.weights");
  const Mlp first = MakeNet({4, 10, 2}, false, 1);
  const Mlp second = MakeNet({3, 5, 4, 2}, true, 2);
  SaveWeights(first, path);
  EXPECT_EQ(FolderEntries(), std::vector<std::string>{"net.weights"});
  SaveWeights(second, path);
  // Replaced, not appended to or merged, and only the target is in the folder.
  EXPECT_EQ(FolderEntries(), std::vector<std::string>{"net.weights"});
  ExpectBitIdentical(LoadWeights(path), second);
}

TEST_F(WeightFileTest, SaveIntoMissingFolderThrowsAndWritesNothing) {
  const std::string path = PathOf("no-such-folder/net.weights");
  try {
    SaveWeights(MakeNet({2, 2}, false, 1), path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(FolderEntries().empty());
}

TEST_F(WeightFileTest, SaveRefusesNonFiniteWeightAndKeepsOldFile) {
  const std::string path = PathOf("net.weights");
  const Mlp good = MakeNet({2, 3, 1}, false, 1);
  SaveWeights(good, path);
  Mlp bad = good;
  bad.mutable_weights()[1](0, 2) = std::nan("");
  EXPECT_THROW(SaveWeights(bad, path), std::runtime_error);
  EXPECT_EQ(FolderEntries(), std::vector<std::string>{"net.weights"});
  ExpectBitIdentical(LoadWeights(path), good);
}

TEST_F(WeightFileTest, LoadMissingFileThrows) {
  ExpectLoadError(PathOf("absent.weights"), "No such file");
}

TEST_F(WeightFileTest, LoadTruncatedFileThrows) {
  const std::string path = PathOf("net.weights");
  SaveWeights(MakeNet({4, 10, 2}, true, 3), path);
  const std::string full = ReadText(path);
  const std::string cut = PathOf("cut.weights");
  // Cut at many places: mid-header, mid-matrix, inside the last number, before "end".
  const std::size_t last_newline_before_end = full.rfind('\n', full.size() - 5);
  for (const std::size_t length :
       {std::size_t{0}, std::size_t{10}, full.size() / 3, full.size() / 2, full.size() - 6,
        last_newline_before_end + 1, full.size() - 2}) {
    WriteText(cut, full.substr(0, length));
    SCOPED_TRACE("length " + std::to_string(length) + " of " + std::to_string(full.size()));
    ExpectLoadError(cut, "");
  }
  // Without its closing line the reason says the file ended early.
  WriteText(cut, full.substr(0, last_newline_before_end + 1));
  ExpectLoadError(cut, "ends where 'end' was expected");
}

TEST_F(WeightFileTest, LoadWrongMagicOrVersionThrows) {
  const std::string path = PathOf("net.weights");
  SaveWeights(MakeNet({2, 3, 1}, false, 4), path);
  const std::string full = ReadText(path);
  const std::string body = full.substr(full.find('\n'));

  const std::string version = PathOf("version.weights");
  WriteText(version, "neurodmc-weights 3" + body);
  ExpectLoadError(version, "unsupported version 3");

  const std::string magic = PathOf("magic.weights");
  WriteText(magic, "someone-elses-weights 1" + body);
  ExpectLoadError(magic, "not a neurodmc weight file");
}

// Version 2 carries another layer's lines after the network (a controller checkpoint): they
// come back as written, with their line numbers; a reader that does not ask skips them.
TEST_F(WeightFileTest, ATrailerComesBackUnreadAndAFileCutInItFails) {
  const std::string path = PathOf("net.weights");
  const Mlp net = MakeNet({2, 3, 1}, true, 7);
  SaveWeights(net, path, "memory 1\nloop a b\r\n\nvalues 2 0.5 -1\n");
  WeightFileTrailer trailer;
  ExpectBitIdentical(LoadWeights(path, &trailer), net);
  EXPECT_EQ(trailer.version, 2);
  EXPECT_EQ(trailer.lines,
            (std::vector<std::string>{"memory 1", "loop a b", "", "values 2 0.5 -1"}));
  const std::string full = ReadText(path);
  EXPECT_EQ(full.substr(0, full.find('\n')), "neurodmc-weights 2");
  // After the header, layer_sizes, bias, matrix 0 and its 3 rows, matrix 1 and its row.
  EXPECT_EQ(trailer.first_line, 10);
  ExpectBitIdentical(LoadWeights(path), net);

  SaveWeights(net, path);
  EXPECT_EQ(ReadText(path).substr(0, 18), "neurodmc-weights 1") << "no trailer: version 1";
  LoadWeights(path, &trailer);
  EXPECT_EQ(trailer.version, 1);
  EXPECT_TRUE(trailer.lines.empty());

  SaveWeights(net, path, "memory 1\nvalues 1 2\n");
  const std::string with_trailer = ReadText(path);
  const std::string cut = PathOf("cut.weights");
  WriteText(cut, with_trailer.substr(0, with_trailer.rfind("end ")));
  ExpectLoadError(cut, "ends where 'end' was expected");
}

TEST_F(WeightFileTest, LoadNonFiniteWeightThrows) {
  const std::string path = PathOf("net.weights");
  SaveWeights(MakeNet({2, 3, 1}, false, 5), path);
  const std::string full = ReadText(path);
  // Replace the first weight of matrix 1 (the line after "matrix 1 1 3").
  const std::size_t row = full.find('\n', full.find("matrix 1 1 3")) + 1;
  const std::size_t space = full.find(' ', row);
  for (const char* bad : {"nan", "-inf", "1e999"}) {
    const std::string broken = PathOf(std::string("bad-") + bad + ".weights");
    WriteText(broken, full.substr(0, row) + bad + full.substr(space));
    SCOPED_TRACE(bad);
    ExpectLoadError(broken, "non-finite weight");
  }
}

// A file changed after it was written, where every line still parses (a digit flipped in
// a weight): the checksum on the "end" line refuses it. A file of an older build ("end"
// alone) still loads.
TEST_F(WeightFileTest, AChangedFileIsRefusedByItsChecksumAndAnOldOneWithoutLoads) {
  const std::string path = PathOf("net.weights");
  const Mlp net = MakeNet({2, 3, 1}, false, 7);
  SaveWeights(net, path);
  const std::string full = ReadText(path);
  const std::size_t end = full.rfind("end ");
  ASSERT_NE(end, std::string::npos);
  ASSERT_EQ(full.size() - end, std::string("end ").size() + 16 + 1) << "16 hex digits";

  std::string flipped = full;
  const std::size_t digit = flipped.find_first_of("123456789", full.find("matrix 0 3 2\n") + 13);
  flipped[digit] = flipped[digit] == '9' ? '8' : static_cast<char>(flipped[digit] + 1);
  const std::string broken = PathOf("flipped.weights");
  WriteText(broken, flipped);
  ExpectLoadError(broken, "checksum mismatch");

  WriteText(broken, full.substr(0, end) + "end 0000000000000000\n");
  ExpectLoadError(broken, "checksum mismatch");
  WriteText(broken, full.substr(0, end) + "end 1 2\n");
  ExpectLoadError(broken, "one checksum");

  const std::string old = PathOf("old.weights");
  WriteText(old, full.substr(0, end) + "end\n");
  ExpectBitIdentical(LoadWeights(old), net);
}

TEST_F(WeightFileTest, LoadWrongCountsAndMalformedThrow) {
  const std::string path = PathOf("net.weights");
  SaveWeights(MakeNet({2, 3, 1}, false, 6), path);
  const std::string full = ReadText(path);
  const std::string broken = PathOf("broken.weights");

  // An extra weight on the first row of matrix 0.
  const std::size_t row_end = full.find('\n', full.find("matrix 0 3 2\n") + 13);
  WriteText(broken, full.substr(0, row_end) + " 0.5" + full.substr(row_end));
  ExpectLoadError(broken, "wrong count");

  // A matrix header that does not fit the layer sizes.
  std::string text = full;
  text.replace(text.find("matrix 1 1 3"), 12, "matrix 1 1 4");
  WriteText(broken, text);
  ExpectLoadError(broken, "wrong count");

  // A word where a number belongs.
  text = full;
  text.replace(text.find("matrix 0 3 2\n") + 13, 1, "x");
  WriteText(broken, text);
  ExpectLoadError(broken, "malformed");

  // A single layer.
  text = full;
  text.replace(text.find("layer_sizes 2 3 1"), 17, "layer_sizes 2");
  WriteText(broken, text);
  ExpectLoadError(broken, "at least 2 entries");

  // A bias flag that is neither 0 nor 1.
  text = full;
  text.replace(text.find("bias 0"), 6, "bias 2");
  WriteText(broken, text);
  ExpectLoadError(broken, "bias must be 0 or 1");

  // Anything after "end".
  WriteText(broken, full + "matrix 2 1 1\n");
  ExpectLoadError(broken, "after 'end'");

  // Sizes far beyond what the file holds must not make the loader allocate them.
  text = full;
  text.replace(text.find("layer_sizes 2 3 1"), 17, "layer_sizes 900000 900000 1");
  WriteText(broken, text);
  ExpectLoadError(broken, "more than the file can hold");
}

}  // namespace
}  // namespace neurodmc::learner
