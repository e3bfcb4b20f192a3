// The jointDeep weights file: round trip, and every kind of bad file named clearly.

#include "verifier/jointdeep_weights_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/support/test_data.h"
#include "tests/verifier/tiny_network.h"
#include "verifier/jointdeep_network.h"
#include "verifier/jointdeep_weights.h"
#include "verifier/verifier.h"

namespace stereoped::verifier {
namespace {
using stereoped::testing::MakeTempDir;
using stereoped::testing::WriteText;

JointDeepWeights TinyWeights() {
  JointDeepWeights w;
  w.arch = verifier::testing::TinyArchitecture();
  w.input.rows = w.arch.input_rows;
  w.input.cols = w.arch.input_cols;
  w.params = InitialParams(w.arch, 7);
  w.training["epochs"] = "9";
  w.training["command"] = "stereoped train-verifier --out x";
  return w;
}

std::string WeightsErrorOf(const std::string& text) {
  try {
    ParseJointDeepWeights(text, "bad.weights");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(JointDeepWeights, RoundTripIsExact) {
  const JointDeepWeights w = TinyWeights();
  const std::string text = JointDeepWeightsText(w);
  const JointDeepWeights r = ParseJointDeepWeights(text, "tiny.weights");
  EXPECT_TRUE(r.arch == w.arch);
  EXPECT_EQ(r.params.conv_w, w.params.conv_w);  // %.9g round-trips floats exactly
  EXPECT_EQ(r.params.part_w, w.params.part_w);
  EXPECT_EQ(r.params.vis3_w, w.params.vis3_w);
  EXPECT_EQ(r.params.cls_b, w.params.cls_b);
  EXPECT_EQ(r.input.rows, 14);
  EXPECT_DOUBLE_EQ(r.input.context, 1.4);
  EXPECT_EQ(r.training.at("command"), "stereoped train-verifier --out x");
  EXPECT_EQ(JointDeepWeightsText(r), text);
  // The default network's file stays well under the 2 MB limit for committed data.
  JointDeepWeights full;
  full.params = InitialParams(full.arch, 1);
  EXPECT_LT(JointDeepWeightsText(full).size(), 1000000u);
}

TEST(JointDeepWeights, BadFilesAreNamed) {
  const std::string good = JointDeepWeightsText(TinyWeights());
  EXPECT_NE(WeightsErrorOf("hello\n").find("bad.weights: not a jointDeep weights file"),
            std::string::npos);
  EXPECT_NE(WeightsErrorOf("").find("not a jointDeep weights file"), std::string::npos);
  EXPECT_NE(WeightsErrorOf(
                Replace(good, "stereoped-jointdeep-weights 1", "stereoped-jointdeep-weights 7"))
                .find("version 7"),
            std::string::npos);
  // Wrong shape: the file says 2x9 for a 2x3x3x3 conv.
  EXPECT_NE(WeightsErrorOf(Replace(good, "tensor conv_w 2x3x3x3", "tensor conv_w 2x9"))
                .find("tensor conv_w has shape 2x9, the architecture needs 2x3x3x3"),
            std::string::npos);
  // The architecture changed under the tensors: part 0 is 1x1 in the tensors, 2x1 here.
  EXPECT_NE(
      WeightsErrorOf(Replace(good, "architecture part 1 1 1 0 1", "architecture part 1 2 1 0 1"))
          .find("tensor part_w.0 has shape 1x1x2, the architecture needs 2x1x2"),
      std::string::npos);
  // Truncated: the last tensor and 'end' missing.
  const std::string truncated = good.substr(0, good.find("tensor cls_b"));
  EXPECT_NE(WeightsErrorOf(truncated).find("missing tensor 'cls_b'"), std::string::npos);
  EXPECT_NE(WeightsErrorOf(good.substr(0, good.size() - 4)).find("without the 'end' line"),
            std::string::npos);
  const std::string cut = good.substr(0, good.find("tensor conv_b") - 30);
  EXPECT_NE(WeightsErrorOf(cut).find("tensor conv_w"), std::string::npos);
  // Corrupt values.
  const size_t values = good.find('\n', good.find("tensor conv_w")) + 1;
  std::string corrupt = good;
  corrupt.replace(values, 3, "abc");
  EXPECT_NE(WeightsErrorOf(corrupt).find("tensor conv_w: value 0 is not a number"),
            std::string::npos);
  corrupt = good;
  corrupt.replace(values, 0, "nan ");
  EXPECT_NE(WeightsErrorOf(corrupt).find("not finite"), std::string::npos);
  // Unknown and duplicate tensors, bad input lines, a window that does not fit the network.
  EXPECT_NE(
      WeightsErrorOf(Replace(good, "tensor cls_w", "tensor cls_x")).find("unknown tensor 'cls_x'"),
      std::string::npos);
  EXPECT_NE(WeightsErrorOf(Replace(good, "input rows 14", "input rows 16")).find("does not match"),
            std::string::npos);
  EXPECT_NE(WeightsErrorOf(Replace(good, "input rows 14\n", "")).find("missing 'input rows'"),
            std::string::npos);
  EXPECT_NE(WeightsErrorOf(Replace(good, "architecture pool 2", "architecture pool 5"))
                .find("JointDeepArchitecture::input_rows"),
            std::string::npos);
  EXPECT_NE(WeightsErrorOf(good + "tensor x 1\n").find("text after 'end'"), std::string::npos);
  // The line number is given.
  EXPECT_NE(
      WeightsErrorOf(Replace(good, "input cols 10", "input cols ten")).find("bad.weights: line "),
      std::string::npos);
}

TEST(JointDeepWeights, FilesAndMakeVerifier) {
  const std::string dir = MakeTempDir("weights");
  const std::string missing = dir + "/missing.weights";
  try {
    ReadJointDeepWeights(missing);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  VerifierOptions options;
  EXPECT_THROW(MakeVerifier(options, nullptr), std::invalid_argument) << "jointdeep needs weights";
  const std::string corrupt = dir + "/corrupt.weights";
  WriteText(corrupt, "stereoped-jointdeep-weights 1\ninput rows 84\n\x01\x02garbage\n");
  try {
    ReadJointDeepWeights(corrupt);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(corrupt), std::string::npos) << e.what();
  }
  // A good file loads into a verifier; hog and none need no weights.
  JointDeepWeights w;
  w.params = InitialParams(w.arch, 3);
  const std::string good = dir + "/good.weights";
  WriteText(good, JointDeepWeightsText(w));
  const JointDeepWeights read = ReadJointDeepWeights(good);
  EXPECT_EQ(MakeVerifier(options, &read)->name(), "jointdeep");
  options.kind = VerifierKind::kHog;
  EXPECT_EQ(MakeVerifier(options, nullptr)->name(), "hog");
  options.kind = VerifierKind::kNone;
  EXPECT_EQ(MakeVerifier(options, nullptr), nullptr);
}

}  // namespace
}  // namespace stereoped::verifier
