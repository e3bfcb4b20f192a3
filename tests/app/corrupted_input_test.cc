// Corrupted inputs through the real `stereoped` binary (its path is compiled in): every damaged
// input gets a clear message naming it, the documented exit code (README, app/commands.h), no
// *.part or half-written output, and no crash (a signal or a sanitizer report fails the exit-code
// check). run_command_test.cc covers the in-process cases; these complement them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "io/image_file.h"
#include "tests/support/child_process.h"
#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

namespace stereoped::app {
namespace {
namespace fs = std::filesystem;
using stereoped::testing::Contains;
using stereoped::testing::DataPath;
using stereoped::testing::EthFrameName;
using stereoped::testing::FileNames;
using stereoped::testing::kBahnhofCalib;
using stereoped::testing::kBahnhofPairs;
using stereoped::testing::MakeTempDir;
using stereoped::testing::NonEmptyLineCount;
using stereoped::testing::ProcessOutcome;
using stereoped::testing::ReadText;
using stereoped::testing::RunProcess;
using stereoped::testing::WriteText;

// Runs `stereoped run <args>` as its own process.
ProcessOutcome RunBinary(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {STEREOPED_BINARY, "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProcess(argv);
}

// No temporary file is left and every output that exists is whole: the JSON files parse, the
// line files end with a newline.
void ExpectOnlyWholeOutputs(const std::string& dir) {
  for (const std::string& name : FileNames(dir)) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(Contains(name, ".part")) << "temporary file left behind";
    const std::string text = ReadText(dir + "/" + name);
    EXPECT_FALSE(text.empty());
    if (name == "timing.json") {
      EXPECT_TRUE(nlohmann::json::accept(text));
    }
    if (name == "detections.jsonl") {
      std::istringstream in(text);
      for (std::string line; std::getline(in, line);)
        EXPECT_TRUE(nlohmann::json::accept(line)) << line;
    }
    if (name == "timing.csv" || name == "detections.jsonl" || name == "detections.idl") {
      EXPECT_EQ(text.back(), '\n');
    }
  }
}

class CorruptedInput : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOPED_REQUIRE_DATA(kBahnhofCalib);
    STEREOPED_REQUIRE_DATA(kBahnhofPairs);
    out_ = MakeTempDir("corrupt-out");
  }
  // A sequence folder with copies of the Bahnhof pairs `frames`.
  static std::string Sequence(const std::vector<int>& frames) {
    std::string dir = MakeTempDir("corrupt-seq");
    for (int f : frames) {
      for (int cam : {0, 1}) {
        fs::copy_file(DataPath(std::string(kBahnhofPairs) + "/" + EthFrameName(f, cam)),
                      dir + "/" + EthFrameName(f, cam));
      }
    }
    return dir;
  }
  std::vector<std::string> Args(const std::string& sequence, const std::string& calib) const {
    return {"--sequence", sequence, "--calib", calib, "--out", out_};
  }
  static std::string Calib() { return DataPath(kBahnhofCalib); }
  std::string out_;
};

TEST_F(CorruptedInput, DamagedFramesInTheMiddleAreReportedSkippedAndCounted) {
  const std::string seq = Sequence({0, 1, 2, 3, 4, 5});
  // 1: right frame missing; 2: left truncated to a third; 3: right zero bytes;
  // 4: right of another size than the left. 0 and 5 are whole.
  fs::remove(seq + "/" + EthFrameName(1, 1));
  const std::string truncated = seq + "/" + EthFrameName(2, 0);
  fs::resize_file(truncated, fs::file_size(truncated) / 3);
  { std::ofstream(seq + "/" + EthFrameName(3, 1), std::ios::trunc); }
  const cv::Mat right = io::ReadImage(seq + "/" + EthFrameName(4, 1));
  stereoped::testing::WriteImage(seq + "/" + EthFrameName(4, 1), right(cv::Rect(0, 0, 320, 240)));

  const ProcessOutcome r = RunBinary(Args(seq, Calib()));
  ASSERT_EQ(r.code, kExitFramesSkipped) << r.log();
  EXPECT_TRUE(
      Contains(r.err, "frame 1 skipped: " + seq + "/" + EthFrameName(1, 1) + ": no such file"))
      << r.log();
  EXPECT_TRUE(Contains(r.err, "frame 2 skipped: " + truncated + ": cannot be decoded")) << r.log();
  EXPECT_TRUE(Contains(
      r.err, "frame 3 skipped: " + seq + "/" + EthFrameName(3, 1) + ": empty file (0 bytes)"))
      << r.log();
  EXPECT_TRUE(Contains(
      r.err, "frame 4 skipped: " + seq + "/" + EthFrameName(4, 1) + ": right image is 320x240"))
      << r.log();
  EXPECT_TRUE(Contains(r.out, "wall clock: 2 frames in")) << r.log();
  EXPECT_TRUE(Contains(r.out, "skipped 4 frame(s)")) << r.log();
  // Only the two whole frames are in the outputs, each once, in order.
  EXPECT_EQ(NonEmptyLineCount(out_ + "/detections.jsonl"), 2);
  EXPECT_EQ(NonEmptyLineCount(out_ + "/timing.csv"), 3);  // header + 2 frames
  const std::string idl = ReadText(out_ + "/detections.idl");
  EXPECT_TRUE(Contains(idl, EthFrameName(0, 0)) && Contains(idl, EthFrameName(5, 0))) << idl;
  for (int f : {1, 2, 3, 4}) EXPECT_FALSE(Contains(idl, EthFrameName(f, 0))) << idl;
  EXPECT_EQ(nlohmann::json::parse(ReadText(out_ + "/timing.json"))["frames"], 2);
  ExpectOnlyWholeOutputs(out_);
}

TEST_F(CorruptedInput, SixteenBitAndGrayscaleImagesAreRead) {
  // Documented behaviour: any PNG OpenCV decodes is read as 8-bit BGR (16-bit is scaled down,
  // grayscale replicated), so these frames are processed like the originals.
  const std::string seq = Sequence({1, 2});
  for (int cam : {0, 1}) {
    const std::string path = seq + "/" + EthFrameName(1, cam);
    cv::Mat wide;
    io::ReadImage(path).convertTo(wide, CV_16UC3, 257.0);
    stereoped::testing::WriteImage(path, wide);
    ASSERT_EQ(io::ReadImage(path, io::ImageMode::kUnchanged).depth(), CV_16U);
    const std::string gray_path = seq + "/" + EthFrameName(2, cam);
    stereoped::testing::WriteImage(gray_path, io::ReadImage(gray_path, io::ImageMode::kGray));
    ASSERT_EQ(io::ReadImage(gray_path, io::ImageMode::kUnchanged).channels(), 1);
  }
  const ProcessOutcome r = RunBinary(Args(seq, Calib()));
  ASSERT_EQ(r.code, kExitOk) << r.log();
  EXPECT_TRUE(Contains(r.out, "wall clock: 2 frames in")) << r.log();
  EXPECT_EQ(NonEmptyLineCount(out_ + "/detections.jsonl"), 2);
  ExpectOnlyWholeOutputs(out_);
}

TEST_F(CorruptedInput, AllFramesDamagedIsAnErrorWithNothingWritten) {
  const std::string seq = Sequence({1, 2});
  { std::ofstream(seq + "/" + EthFrameName(1, 0), std::ios::trunc); }
  const std::string truncated = seq + "/" + EthFrameName(2, 1);
  fs::resize_file(truncated, 100);  // the PNG signature and part of the header only
  const ProcessOutcome r = RunBinary(Args(seq, Calib()));
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, truncated + ": cannot be decoded")) << r.log();
  EXPECT_TRUE(Contains(r.err, "nothing written")) << r.log();
  EXPECT_TRUE(FileNames(out_).empty());
}

TEST_F(CorruptedInput, NanAndInfInCalibrationAreRejected) {
  const std::string seq = Sequence({1});
  std::string dir = MakeTempDir("corrupt-calib");
  // ETH proto text with the left focal length NaN.
  const std::string proto =
      std::regex_replace(ReadText(Calib()), std::regex(R"(k11:\s*[-+0-9.eE]+)"), "k11: nan",
                         std::regex_constants::format_first_only);
  ASSERT_NE(proto, ReadText(Calib()));
  WriteText(dir + "/nan.proto.txt", proto);
  ProcessOutcome r = RunBinary(Args(seq, dir + "/nan.proto.txt"));
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, dir + "/nan.proto.txt:")) << r.log();
  EXPECT_TRUE(Contains(r.err, "k11 = 'nan' is not a finite number")) << r.log();

  // OpenCV YAML with an infinite translation.
  const std::string yaml =
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
      "K1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., "
      "240., 0., 0., 1. ]\n"
      "D1: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n   data: [ 0., 0., 0., 0. ]\n"
      "K2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., "
      "240., 0., 0., 1. ]\n"
      "D2: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n   data: [ 0., 0., 0., 0. ]\n"
      "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., "
      "0., 0., 1. ]\n"
      "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -.Inf, 0., 0. ]\n";
  WriteText(dir + "/inf.yaml", yaml);
  r = RunBinary(Args(seq, dir + "/inf.yaml"));
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, dir + "/inf.yaml: field T has a NaN or Inf value")) << r.log();

  // ETH cam1.cal / cam2.cal with an infinite distortion coefficient.
  WriteText(dir + "/cam1.cal", "500 0 320\n0 500 240\n0 0 1\ninf 0 0 0\n");
  WriteText(dir + "/cam2.cal",
            "500 0 320\n0 500 240\n0 0 1\n0 0 0 0\n1 0 0\n0 1 0\n0 0 1\n-0.4 0 0\n");
  r = RunBinary(Args(seq, dir + "/cam1.cal"));
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, dir + "/cam1.cal: 'inf' (number 10) is not a finite number"))
      << r.log();
  EXPECT_TRUE(FileNames(out_).empty());
}

TEST_F(CorruptedInput, ConfigWithWrongTypesIsRejectedNamingTheField) {
  const std::string seq = Sequence({1});
  std::string dir = MakeTempDir("corrupt-config");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"detector:\n  min_score: high\n",
       ":2: field detector.min_score = 'high' is not a finite number"},
      {"detector:\n  scales: 1.0\n", ":2: field detector.scales must be a list of numbers"},
      {"detector: [0.1, 0.8]\n", ": section 'detector' must be a mapping"},
      {"detector:\n  min_score: 0.1\n   nms_iou: 0.5\n", ":3: not valid YAML"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].first);
    const std::string config = dir + "/config" + std::to_string(i) + ".yaml";
    WriteText(config, cases[i].first);
    std::vector<std::string> args = Args(seq, Calib());
    args.insert(args.end(), {"--config", config});
    const ProcessOutcome r = RunBinary(args);
    EXPECT_EQ(r.code, kExitError) << r.log();
    EXPECT_TRUE(Contains(r.err, config + cases[i].second)) << r.log();
  }
  EXPECT_TRUE(FileNames(out_).empty());
}

TEST_F(CorruptedInput, OutputFolderThatCannotBeWritten) {
  const std::string seq = Sequence({1});
  // A folder nobody may create files in, root included.
  ProcessOutcome r = RunBinary({"--sequence", seq, "--calib", Calib(), "--out", "/proc/self"});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, "/proc/self: output folder is not writable")) << r.log();
  r = RunBinary({"--sequence", seq, "--calib", Calib(), "--out", "/proc/self/stereoped-out"});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, "/proc/self/stereoped-out: output folder cannot be created"))
      << r.log();
  if (::geteuid() != 0) {  // permissions bind everyone but root
    const std::string locked = MakeTempDir("corrupt-locked");
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    r = RunBinary({"--sequence", seq, "--calib", Calib(), "--out", locked});
    fs::permissions(locked, fs::perms::owner_all);
    EXPECT_EQ(r.code, kExitError) << r.log();
    EXPECT_TRUE(Contains(r.err, locked + ": output folder is not writable")) << r.log();
    EXPECT_TRUE(FileNames(locked).empty());
  }
  // An output that cannot be replaced at the end of the run (a folder in the file's place): a
  // clear error, and no temporary file left.
  fs::create_directories(out_ + "/timing.json/occupied");
  r = RunBinary(Args(seq, Calib()));
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_TRUE(Contains(r.err, out_ + "/timing.json: cannot be written")) << r.log();
  fs::remove_all(out_ + "/timing.json");
  ExpectOnlyWholeOutputs(out_);
}

}  // namespace
}  // namespace stereoped::app
