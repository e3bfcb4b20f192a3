// `stereoped run` as users hit it, through the real binary (its path is compiled in): Ctrl-C in
// a long run, two runs into one folder, a shorter run into an old folder, a run that produces
// nothing, a calibration for another image size, swapped cameras, replay from run.json, and the
// smaller mistakes of issue 14, each with the message and exit code the README documents.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "io/idl.h"
#include "io/image_file.h"
#include "tests/support/child_process.h"
#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

namespace stereoped::app {
namespace {
namespace fs = std::filesystem;
using stereoped::testing::ChildProcess;
using stereoped::testing::DataPath;
using stereoped::testing::EthFrameName;
using stereoped::testing::kBahnhofCalib;
using stereoped::testing::kBahnhofPairs;
using stereoped::testing::MakeTempDir;
using stereoped::testing::ProcessOutcome;
using stereoped::testing::ReadLines;
using stereoped::testing::ReadText;
using stereoped::testing::RunProcess;
using stereoped::testing::WriteText;

// `stereoped <args>`: the real binary's command line.
std::vector<std::string> Stereoped(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {STEREOPED_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

ProcessOutcome RunStereoped(const std::vector<std::string>& args) {
  return RunProcess(Stereoped(args));
}

bool WaitFor(const std::function<bool()>& condition, double seconds = 60) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

class RunSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOPED_REQUIRE_DATA(kBahnhofCalib);
    out_ = MakeTempDir("run-safety") + "/out";
  }
  std::vector<std::string> Args(const std::vector<std::string>& extra) const {
    std::vector<std::string> a = {
        "run",   "--sequence", DataPath(kBahnhofPairs), "--calib", DataPath(kBahnhofCalib),
        "--out", out_};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::string out_;
};

TEST_F(RunSafety, InterruptKeepsEveryFinishedFrameComplete) {
  ChildProcess child(Stereoped(Args({"--first", "1", "--last", "2", "--repeat", "100000"})));
  ASSERT_TRUE(WaitFor([&] { return ReadLines(out_ + "/timing.csv").size() >= 4; })) << child.log();
  child.Signal(SIGINT);
  EXPECT_EQ(child.Wait(), kExitInterrupted) << child.log();
  EXPECT_NE(child.err().find("interrupted after"), std::string::npos) << child.log();
  for (const std::string& line : ReadLines(out_ + "/detections.jsonl")) {
    EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  }
  EXPECT_EQ(ReadLines(out_ + "/detections.jsonl").size(), 2u);
  EXPECT_EQ(io::ParseIdl(ReadText(out_ + "/detections.idl"), "detections.idl").size(), 2u);
  const std::vector<std::string> timing = ReadLines(out_ + "/timing.csv");
  ASSERT_GE(timing.size(), 4u);
  for (size_t i = 1; i < timing.size(); ++i) {
    EXPECT_EQ(std::count(timing[i].begin(), timing[i].end(), ','),
              std::count(timing[0].begin(), timing[0].end(), ','))
        << "a whole row: " << timing[i];
  }
  const nlohmann::json run = nlohmann::json::parse(ReadText(out_ + "/run.json"));
  EXPECT_EQ(run["status"], "interrupted");
  EXPECT_EQ(run["interrupted"], true);
  EXPECT_EQ(run["frames_done"].get<size_t>(), timing.size() - 1);
  // The rectified camera and the matcher's scale and range as the run used them.
  EXPECT_EQ(run["rectified"]["width"], 640);
  EXPECT_EQ(run["rectified"]["raw_height"], 480);
  EXPECT_NEAR(run["rectified"]["f_px"].get<double>(), 503.7, 0.1);
  EXPECT_DOUBLE_EQ(run["matcher"]["processing_scale"].get<double>(), 0.5);
  EXPECT_EQ(run["matcher"]["num_disparities_px"], 128);
  EXPECT_EQ(run["matcher"]["scale_was_auto"], true);
  // The ground candidates' range auto gives for that matcher (f 503.7 x 0.5 x B 0.401 m).
  EXPECT_NEAR(run["ground"]["max_range_m"].get<double>(), 12.05, 0.01);
  EXPECT_EQ(run["ground"]["range_was_auto"], true);
  EXPECT_TRUE(fs::exists(out_ + "/timing.json"));
}

// A file-size limit (ulimit -f; here util-linux's prlimit, 30 KB a file) stops the run part-way
// through detections.jsonl (about 10 KB a frame) as a full disk would: exit 1 naming the file,
// every line whole (the cut line is taken back), run.json "failed" with the error, and
// --resume without the limit ends as a run never stopped.
TEST_F(RunSafety, AFileSizeLimitFailsTheRunWithWholeLinesAndResumeFinishesIt) {
  std::vector<std::string> limited = {"/usr/bin/prlimit", "--fsize=30720", STEREOPED_BINARY};
  for (const std::string& a : Args({"--threads", "1"})) limited.push_back(a);
  ASSERT_TRUE(fs::exists(limited[0])) << "util-linux's prlimit (Essential in Debian)";
  const ProcessOutcome cut = RunProcess(limited);
  ASSERT_EQ(cut.code, kExitError) << cut.log();
  EXPECT_NE(cut.err.find(out_ + "/detections.jsonl: write failed (File too large"),
            std::string::npos)
      << cut.log();
  const std::string jsonl = ReadText(out_ + "/detections.jsonl");
  ASSERT_FALSE(jsonl.empty());
  EXPECT_EQ(jsonl.back(), '\n') << "the last line is whole";
  const std::vector<std::string> lines = ReadLines(out_ + "/detections.jsonl");
  EXPECT_GE(lines.size(), 1u);
  EXPECT_LT(lines.size(), 6u);
  for (const std::string& line : lines) EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  const nlohmann::json run = nlohmann::json::parse(ReadText(out_ + "/run.json"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_NE(run["error"].get<std::string>().find("detections.jsonl: write failed"),
            std::string::npos)
      << run.dump(2);

  const ProcessOutcome resumed = RunStereoped({"run", "--resume", out_});
  ASSERT_EQ(resumed.code, kExitOk) << resumed.log();
  const std::string whole_out = out_ + "-whole";
  const ProcessOutcome whole =
      RunStereoped({"run", "--sequence", DataPath(kBahnhofPairs), "--calib",
                    DataPath(kBahnhofCalib), "--out", whole_out, "--threads", "1"});
  ASSERT_EQ(whole.code, kExitOk) << whole.log();
  EXPECT_EQ(ReadText(out_ + "/detections.idl"), ReadText(whole_out + "/detections.idl"));
  EXPECT_EQ(ReadLines(out_ + "/detections.jsonl").size(), 6u);
  EXPECT_EQ(nlohmann::json::parse(ReadText(out_ + "/run.json"))["status"], "finished");
}

// A folder name in Latin-1 ("caf\xe9", not UTF-8) failed every run at the start with nlohmann's
// type_error 316: run.json is written with U+FFFD for the byte.
TEST_F(RunSafety, AnOutputPathThatIsNotUtf8IsRecordedWithAReplacementCharacter) {
  const std::string latin1 = out_ + "-caf\xe9";
  const ProcessOutcome r = RunStereoped({"run", "--sequence", DataPath(kBahnhofPairs), "--calib",
                                         DataPath(kBahnhofCalib), "--out", latin1, "--last", "0"});
  ASSERT_EQ(r.code, kExitOk) << r.log();
  const nlohmann::json run = nlohmann::json::parse(ReadText(latin1 + "/run.json"));
  EXPECT_EQ(run["status"], "finished");
  EXPECT_NE(run["command"].get<std::string>().find("-caf\xef\xbf\xbd"), std::string::npos)
      << run["command"];
}

TEST_F(RunSafety, SecondRunIntoAFolderInUseFailsAtOnceAndTheFirstIsUntouched) {
  ChildProcess first(Stereoped(Args({"--first", "1", "--last", "2", "--repeat", "100000"})));
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out_ + "/detections.jsonl"); })) << first.log();
  const ProcessOutcome second = RunStereoped(Args({"--first", "3", "--last", "3"}));
  EXPECT_EQ(second.code, kExitError) << second.log();
  EXPECT_NE(second.err.find(out_ + ": another stereoped run (pid "), std::string::npos)
      << second.log();
  first.Signal(SIGTERM);
  EXPECT_EQ(first.Wait(), kExitInterrupted) << first.log();
  for (const std::string& line : ReadLines(out_ + "/detections.jsonl")) {
    EXPECT_EQ(nlohmann::json::parse(line)["index"].get<int>() <= 2, true)
        << "frame 3 is not the first run's";
  }
}

TEST_F(RunSafety, AShorterSecondRunLeavesOnlyItsOwnFiles) {
  ASSERT_EQ(RunStereoped(Args({"--first", "1", "--last", "3", "--save-detections"})).code, kExitOk);
  WriteText(out_ + "/notes.txt", "mine");
  const ProcessOutcome r = RunStereoped(Args({"--first", "2", "--last", "2", "--save-detections"}));
  ASSERT_EQ(r.code, kExitOk) << r.log();
  EXPECT_FALSE(fs::exists(out_ + "/detections_00000001.png"));
  EXPECT_TRUE(fs::exists(out_ + "/detections_00000002.png"));
  EXPECT_FALSE(fs::exists(out_ + "/detections_00000003.png"));
  EXPECT_EQ(ReadText(out_ + "/notes.txt"), "mine") << "files stereoped does not write stay";
  EXPECT_EQ(ReadLines(out_ + "/detections.jsonl").size(), 1u);
  EXPECT_FALSE(fs::exists(out_ + "/.stereoped-run.lock"));
}

TEST_F(RunSafety, ARunThatProducesNothingLeavesNoFolder) {
  const std::string seq = MakeTempDir("empty-frames");
  for (int cam : {0, 1}) WriteText(seq + "/" + EthFrameName(1, cam), "not a png");
  const ProcessOutcome r =
      RunStereoped({"run", "--sequence", seq, "--calib", DataPath(kBahnhofCalib), "--out", out_});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_NE(r.err.find("cannot be decoded"), std::string::npos) << r.log();
  EXPECT_FALSE(fs::exists(out_)) << "the folder it created is gone";
}

TEST_F(RunSafety, ACalibrationForAnotherImageSizeIsAnError) {
  const std::string seq = MakeTempDir("hd");
  for (int cam : {0, 1}) {
    cv::Mat big;
    cv::resize(io::ReadImage(DataPath(std::string(kBahnhofPairs) + "/" + EthFrameName(1, cam))),
               big, cv::Size(1920, 1080));
    stereoped::testing::WriteImage(seq + "/" + EthFrameName(1, cam), big);
  }
  const ProcessOutcome r =
      RunStereoped({"run", "--sequence", seq, "--calib", DataPath(kBahnhofCalib), "--out", out_});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_NE(r.err.find("the calibration is for another image size (about 6"), std::string::npos)
      << r.log();
  EXPECT_FALSE(fs::exists(out_));
}

// Swapped cameras stop the run before anything is written, saying so; a pair that fits says
// nothing of the kind.
TEST_F(RunSafety, SwappedCamerasStopTheRun) {
  const std::string seq = MakeTempDir("swapped");
  fs::copy_file(DataPath(std::string(kBahnhofPairs) + "/" + EthFrameName(1, 0)),
                seq + "/" + EthFrameName(1, 1));
  fs::copy_file(DataPath(std::string(kBahnhofPairs) + "/" + EthFrameName(1, 1)),
                seq + "/" + EthFrameName(1, 0));
  const ProcessOutcome r =
      RunStereoped({"run", "--sequence", seq, "--calib", DataPath(kBahnhofCalib), "--out", out_,
                    "--log-level", "warn"});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_NE(r.err.find("only with the left and right images exchanged"), std::string::npos)
      << r.log();
  EXPECT_NE(r.err.find("the images are swapped"), std::string::npos) << r.log();
  EXPECT_NE(r.err.find("--ignore-rig-check"), std::string::npos) << r.log();
  EXPECT_FALSE(fs::exists(out_)) << "nothing written";
  const ProcessOutcome ok =
      RunStereoped(Args({"--first", "1", "--last", "1", "--log-level", "warn"}));
  EXPECT_EQ(ok.code, kExitOk) << ok.log();
  EXPECT_EQ(ok.err.find("swapped"), std::string::npos) << "no false alarm: " << ok.log();
  EXPECT_EQ(ok.err.find("libpng"), std::string::npos) << "no raw libpng warnings: " << ok.log();
  const nlohmann::json run = nlohmann::json::parse(ReadText(out_ + "/run.json"));
  EXPECT_EQ(run.at("rig_check").at("fit"), "fits");
  EXPECT_EQ(run.at("rig_check").at("overridden"), false);
  EXPECT_LT(std::abs(run.at("rig_check").at("given").at("median_row_offset_px").get<double>()),
            1.0);
}

// Another rig's calibration for the same image size (the chessboard rig of OpenCV's samples on
// the Bahnhof frames) stops the run before it writes detections: exit 1, "does not fit" with
// the rows' offset, not "swap", and the flag that overrides it. With --ignore-rig-check it runs
// and run.json records the check and the override.
TEST_F(RunSafety, ACalibrationThatDoesNotFitStopsTheRun) {
  STEREOPED_REQUIRE_DATA("opencv_samples/stereo_calib_chessboard/left01.jpg");
  const std::string dir = MakeTempDir("chess_rig");
  const std::string chess = DataPath("opencv_samples/stereo_calib_chessboard");
  const ProcessOutcome calibrated =
      RunStereoped({"calibrate", "--left", chess + "/left*.jpg", "--right", chess + "/right*.jpg",
                    "--square", "0.025", "--out", dir + "/rig.yaml", "--log-level", "warn"});
  ASSERT_EQ(calibrated.code, kExitOk) << calibrated.log();
  const std::vector<std::string> run = {"run",
                                        "--sequence",
                                        DataPath(kBahnhofPairs),
                                        "--calib",
                                        dir + "/rig.yaml",
                                        "--first",
                                        "1",
                                        "--last",
                                        "1",
                                        "--out",
                                        out_,
                                        "--log-level",
                                        "warn"};
  const ProcessOutcome r = RunStereoped(run);
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_NE(r.err.find("the calibration does not fit these images"), std::string::npos) << r.log();
  EXPECT_NE(r.err.find("px apart in row"), std::string::npos) << r.log();
  EXPECT_NE(r.err.find("--ignore-rig-check"), std::string::npos) << r.log();
  EXPECT_EQ(r.err.find("swap"), std::string::npos) << r.log();
  EXPECT_FALSE(fs::exists(out_)) << "no detections written";
  std::vector<std::string> anyway = run;
  anyway.push_back("--ignore-rig-check");
  const ProcessOutcome o = RunStereoped(anyway);
  EXPECT_EQ(o.code, kExitOk) << o.log();
  EXPECT_NE(o.err.find("--ignore-rig-check: running on"), std::string::npos) << o.log();
  const nlohmann::json j = nlohmann::json::parse(ReadText(out_ + "/run.json"));
  EXPECT_EQ(j.at("rig_check").at("fit"), "does_not_fit");
  EXPECT_EQ(j.at("rig_check").at("overridden"), true);
  EXPECT_LT(j.at("rig_check").at("given").at("median_row_offset_px").get<double>(), -5.0);
  EXPECT_EQ(j.at("args").at("ignore_rig_check"), true);
}

TEST_F(RunSafety, ReplayRepeatsTheRunFromRunJson) {
  ASSERT_EQ(RunStereoped(Args({"--first", "1", "--last", "2"})).code, kExitOk);
  const std::string again = MakeTempDir("replay") + "/again";
  const ProcessOutcome r = RunStereoped({"run", "--replay", out_ + "/run.json", "--out", again});
  ASSERT_EQ(r.code, kExitOk) << r.log();
  EXPECT_EQ(ReadText(again + "/detections.idl"), ReadText(out_ + "/detections.idl"));
  EXPECT_EQ(ReadText(again + "/config.yaml"), ReadText(out_ + "/config.yaml"));
  const nlohmann::json run = nlohmann::json::parse(ReadText(out_ + "/run.json"));
  for (const char* key : {"command", "version", "args", "inputs", "started", "ended", "config"}) {
    EXPECT_TRUE(run.contains(key)) << key;
  }
  EXPECT_GT(run["inputs"]["templates"]["bytes"].get<long>(), 0);
  EXPECT_EQ(run["frames_done"], 2);
  // Numbers are written shortest-exact.
  EXPECT_NE(ReadText(out_ + "/config.yaml").find("th_hard: 0.3  #"), std::string::npos);
  EXPECT_EQ(ReadText(out_ + "/config.yaml").find("0.2999999"), std::string::npos);
}

TEST_F(RunSafety, SmallerMistakesGetMessagesAUserCanActOn) {
  // --last below 0 is a usage error, not "all frames".
  EXPECT_EQ(RunStereoped(Args({"--last", "-3"})).code, kExitUsage);
  // A fixed ground plane without the rig's height says which height it takes; with one, quiet.
  ProcessOutcome fixed = RunStereoped(Args({"--first", "1", "--last", "1", "--ground", "fixed"}));
  EXPECT_EQ(fixed.code, kExitOk) << fixed.log();
  EXPECT_NE(fixed.err.find("fixed ground plane without a camera height: using the default 1.00 m"),
            std::string::npos)
      << fixed.log();
  const std::string config = MakeTempDir("fixed") + "/ground.yaml";
  WriteText(config, "ground:\n  camera_height_m: 0.96\n");
  fixed =
      RunStereoped(Args({"--first", "1", "--last", "1", "--ground", "fixed", "--config", config}));
  EXPECT_EQ(fixed.code, kExitOk) << fixed.log();
  EXPECT_EQ(fixed.err.find("without a camera height"), std::string::npos) << fixed.log();
  // A JPEG sequence runs.
  const std::string jpg = MakeTempDir("jpg");
  for (int cam : {0, 1}) {
    stereoped::testing::WriteImage(
        jpg + "/" + EthFrameName(1, cam, "jpg"),
        io::ReadImage(DataPath(std::string(kBahnhofPairs) + "/" + EthFrameName(1, cam))));
  }
  ProcessOutcome r =
      RunStereoped({"run", "--sequence", jpg, "--calib", DataPath(kBahnhofCalib), "--out", out_});
  EXPECT_EQ(r.code, kExitOk) << r.log();
  // Rig YAML without the OpenCV header, and an empty one: the file and the problem, no OpenCV
  // wording.
  const std::string dir = MakeTempDir("rigs");
  WriteText(dir + "/empty.yaml", "");
  r = RunStereoped({"run", "--sequence", jpg, "--calib", dir + "/empty.yaml", "--out", out_ + "2"});
  EXPECT_EQ(r.code, kExitError);
  EXPECT_NE(r.err.find(dir + "/empty.yaml"), std::string::npos) << r.log();
  EXPECT_EQ(r.err.find("OpenCV("), std::string::npos) << r.log();
  WriteText(dir + "/plain.yaml", "image_width: 640\nimage_height: 480\n");
  r = RunStereoped({"run", "--sequence", jpg, "--calib", dir + "/plain.yaml", "--out", out_ + "2"});
  EXPECT_EQ(r.code, kExitError);
  EXPECT_NE(r.err.find(dir + "/plain.yaml: missing field K1"), std::string::npos) << r.log();
  EXPECT_NE(r.err.find("ETH .proto.txt"), std::string::npos) << r.log();  // the other formats
  // A truncated weights file says so.
  const std::string weights =
      ReadText(stereoped::testing::ProjectDataPath("verifier/jointdeep.weights"));
  WriteText(dir + "/cut.weights", weights.substr(0, 600));
  r = RunStereoped({"run", "--sequence", jpg, "--calib", DataPath(kBahnhofCalib), "--out",
                    out_ + "2", "--verifier-weights", dir + "/cut.weights"});
  EXPECT_EQ(r.code, kExitError);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.log();
  // train-templates creates the bank's folder; calibrate wants the square size.
  r = RunStereoped({"train-templates", "--sequence", DataPath(kBahnhofPairs), "--calib",
                    DataPath(kBahnhofCalib), "--annotations",
                    DataPath("eth_bahnhof/annotations/bahnhof-annot.idl"), "--first", "1", "--last",
                    "2", "--out", dir + "/banks/new/x.yaml"});
  EXPECT_EQ(r.code, kExitOk) << r.log();
  EXPECT_TRUE(fs::exists(dir + "/banks/new/x.yaml"));
  r = RunStereoped({"calibrate", "--left", "l*.png", "--right", "r*.png", "--board", "9x6", "--out",
                    dir + "/rig.yaml"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE((r.out + r.err).find("--square"), std::string::npos) << r.log();
}

}  // namespace
}  // namespace stereoped::app
