// `stereoped run` as users hit it, through the real binary (its path is compiled in): Ctrl-C in
// a long run, two runs into one folder, a shorter run into an old folder, a run that produces
// nothing, a calibration for another image size, swapped cameras, replay from run.json, and the
// smaller mistakes of issue 14, each with the message and exit code the README documents.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "io/idl.h"
#include "tests/support/test_data.h"

extern char** environ;

namespace stereoped::app {
namespace {
namespace fs = std::filesystem;
using stereoped::testing::DataPath;
using stereoped::testing::MakeTempDir;
using stereoped::testing::WriteText;

const char* kCalib = "eth_bahnhof/calibration/stereo_calibration_bahnhof.proto.txt";
const char* kPairs = "eth_bahnhof/stereo_pairs";

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// `stereoped <args>` as a child process, its output in files.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) : logs_(MakeTempDir("child")) {
    std::vector<std::string> all = {STEREOPED_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, (logs_ + "/out").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, (logs_ + "/err").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    EXPECT_EQ(posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      Wait();
    }
  }
  void Signal(int sig) { kill(pid_, sig); }
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out() const { return ReadAll(logs_ + "/out"); }
  std::string err() const { return ReadAll(logs_ + "/err"); }
  std::string log() const { return "stdout:\n" + out() + "\nstderr:\n" + err(); }

 private:
  std::string logs_;
  pid_t pid_ = -1;
  bool waited_ = false;
};

struct Outcome {
  int code;
  std::string out, err;
  std::string log() const { return "stdout:\n" + out + "\nstderr:\n" + err; }
};

Outcome RunStereoped(const std::vector<std::string>& args) {
  Child child(args);
  const int code = child.Wait();
  return {code, child.out(), child.err()};
}

bool WaitFor(const std::function<bool()>& condition, double seconds = 60) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string FrameFile(int index, int camera, const char* ext = "png") {
  char name[64];
  std::snprintf(name, sizeof(name), "image_%08d_%d.%s", index, camera, ext);
  return name;
}

class RunSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOPED_REQUIRE_DATA(kCalib);
    out_ = MakeTempDir("run-safety") + "/out";
  }
  std::vector<std::string> Args(const std::vector<std::string>& extra) const {
    std::vector<std::string> a = {
        "run", "--sequence", DataPath(kPairs), "--calib", DataPath(kCalib), "--out", out_};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::string out_;
};

TEST_F(RunSafety, InterruptKeepsEveryFinishedFrameComplete) {
  Child child(Args({"--first", "1", "--last", "2", "--repeat", "100000"}));
  ASSERT_TRUE(WaitFor([&] { return Lines(out_ + "/timing.csv").size() >= 4; })) << child.log();
  child.Signal(SIGINT);
  EXPECT_EQ(child.Wait(), kExitInterrupted) << child.log();
  EXPECT_NE(child.err().find("interrupted after"), std::string::npos) << child.log();
  for (const std::string& line : Lines(out_ + "/detections.jsonl")) {
    EXPECT_NO_THROW(nlohmann::json::parse(line)) << line;
  }
  EXPECT_EQ(Lines(out_ + "/detections.jsonl").size(), 2u);
  EXPECT_EQ(io::ParseIdl(ReadAll(out_ + "/detections.idl"), "detections.idl").size(), 2u);
  const std::vector<std::string> timing = Lines(out_ + "/timing.csv");
  ASSERT_GE(timing.size(), 4u);
  for (size_t i = 1; i < timing.size(); ++i) {
    EXPECT_EQ(std::count(timing[i].begin(), timing[i].end(), ','),
              std::count(timing[0].begin(), timing[0].end(), ','))
        << "a whole row: " << timing[i];
  }
  const nlohmann::json run = nlohmann::json::parse(ReadAll(out_ + "/run.json"));
  EXPECT_EQ(run["status"], "interrupted");
  EXPECT_EQ(run["interrupted"], true);
  EXPECT_EQ(run["frames_done"].get<size_t>(), timing.size() - 1);
  EXPECT_TRUE(fs::exists(out_ + "/timing.json"));
}

TEST_F(RunSafety, SecondRunIntoAFolderInUseFailsAtOnceAndTheFirstIsUntouched) {
  Child first(Args({"--first", "1", "--last", "2", "--repeat", "100000"}));
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out_ + "/detections.jsonl"); })) << first.log();
  const Outcome second = RunStereoped(Args({"--first", "3", "--last", "3"}));
  EXPECT_EQ(second.code, kExitError) << second.log();
  EXPECT_NE(second.err.find(out_ + ": another stereoped run (pid "), std::string::npos)
      << second.log();
  first.Signal(SIGTERM);
  EXPECT_EQ(first.Wait(), kExitInterrupted) << first.log();
  for (const std::string& line : Lines(out_ + "/detections.jsonl")) {
    EXPECT_EQ(nlohmann::json::parse(line)["index"].get<int>() <= 2, true)
        << "frame 3 is not the first run's";
  }
}

TEST_F(RunSafety, AShorterSecondRunLeavesOnlyItsOwnFiles) {
  ASSERT_EQ(RunStereoped(Args({"--first", "1", "--last", "3", "--save-detections"})).code, kExitOk);
  WriteText(out_ + "/notes.txt", "mine");
  const Outcome r = RunStereoped(Args({"--first", "2", "--last", "2", "--save-detections"}));
  ASSERT_EQ(r.code, kExitOk) << r.log();
  EXPECT_FALSE(fs::exists(out_ + "/detections_00000001.png"));
  EXPECT_TRUE(fs::exists(out_ + "/detections_00000002.png"));
  EXPECT_FALSE(fs::exists(out_ + "/detections_00000003.png"));
  EXPECT_EQ(ReadAll(out_ + "/notes.txt"), "mine") << "files stereoped does not write stay";
  EXPECT_EQ(Lines(out_ + "/detections.jsonl").size(), 1u);
  EXPECT_FALSE(fs::exists(out_ + "/.stereoped-run.lock"));
}

TEST_F(RunSafety, ARunThatProducesNothingLeavesNoFolder) {
  const std::string seq = MakeTempDir("empty-frames");
  for (int cam : {0, 1}) WriteText(seq + "/" + FrameFile(1, cam), "not a png");
  const Outcome r =
      RunStereoped({"run", "--sequence", seq, "--calib", DataPath(kCalib), "--out", out_});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_NE(r.err.find("cannot be decoded"), std::string::npos) << r.log();
  EXPECT_FALSE(fs::exists(out_)) << "the folder it created is gone";
}

TEST_F(RunSafety, ACalibrationForAnotherImageSizeIsAnError) {
  const std::string seq = MakeTempDir("hd");
  for (int cam : {0, 1}) {
    cv::Mat big;
    cv::resize(cv::imread(DataPath(std::string(kPairs) + "/" + FrameFile(1, cam))), big,
               cv::Size(1920, 1080));
    cv::imwrite(seq + "/" + FrameFile(1, cam), big);
  }
  const Outcome r =
      RunStereoped({"run", "--sequence", seq, "--calib", DataPath(kCalib), "--out", out_});
  EXPECT_EQ(r.code, kExitError) << r.log();
  EXPECT_NE(r.err.find("the calibration is for another image size (about 6"), std::string::npos)
      << r.log();
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(RunSafety, SwappedCamerasAreNamedAtWarnLevel) {
  const std::string seq = MakeTempDir("swapped");
  fs::copy_file(DataPath(std::string(kPairs) + "/" + FrameFile(1, 0)), seq + "/" + FrameFile(1, 1));
  fs::copy_file(DataPath(std::string(kPairs) + "/" + FrameFile(1, 1)), seq + "/" + FrameFile(1, 0));
  const Outcome r = RunStereoped({"run", "--sequence", seq, "--calib", DataPath(kCalib), "--out",
                                  out_, "--log-level", "warn"});
  EXPECT_EQ(r.code, kExitOk) << r.log();
  EXPECT_NE(r.err.find("left and right images are probably swapped"), std::string::npos) << r.log();
  const Outcome ok = RunStereoped(Args({"--first", "1", "--last", "1", "--log-level", "warn"}));
  EXPECT_EQ(ok.err.find("swapped"), std::string::npos) << "no false alarm: " << ok.log();
  EXPECT_EQ(ok.err.find("libpng"), std::string::npos) << "no raw libpng warnings: " << ok.log();
}

TEST_F(RunSafety, ReplayRepeatsTheRunFromRunJson) {
  ASSERT_EQ(RunStereoped(Args({"--first", "1", "--last", "2"})).code, kExitOk);
  const std::string again = MakeTempDir("replay") + "/again";
  const Outcome r = RunStereoped({"run", "--replay", out_ + "/run.json", "--out", again});
  ASSERT_EQ(r.code, kExitOk) << r.log();
  EXPECT_EQ(ReadAll(again + "/detections.idl"), ReadAll(out_ + "/detections.idl"));
  EXPECT_EQ(ReadAll(again + "/config.yaml"), ReadAll(out_ + "/config.yaml"));
  const nlohmann::json run = nlohmann::json::parse(ReadAll(out_ + "/run.json"));
  for (const char* key : {"command", "version", "args", "inputs", "started", "ended", "config"}) {
    EXPECT_TRUE(run.contains(key)) << key;
  }
  EXPECT_GT(run["inputs"]["templates"]["bytes"].get<long>(), 0);
  EXPECT_EQ(run["frames_done"], 2);
  // Numbers are written shortest-exact.
  EXPECT_NE(ReadAll(out_ + "/config.yaml").find("th_hard: 0.3  #"), std::string::npos);
  EXPECT_EQ(ReadAll(out_ + "/config.yaml").find("0.2999999"), std::string::npos);
}

TEST_F(RunSafety, SmallerMistakesGetMessagesAUserCanActOn) {
  // --last below 0 is a usage error, not "all frames".
  EXPECT_EQ(RunStereoped(Args({"--last", "-3"})).code, kExitUsage);
  // A JPEG sequence runs.
  const std::string jpg = MakeTempDir("jpg");
  for (int cam : {0, 1}) {
    cv::imwrite(jpg + "/" + FrameFile(1, cam, "jpg"),
                cv::imread(DataPath(std::string(kPairs) + "/" + FrameFile(1, cam))));
  }
  Outcome r = RunStereoped({"run", "--sequence", jpg, "--calib", DataPath(kCalib), "--out", out_});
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
  // A truncated weights file says so.
  const std::string weights =
      ReadAll(stereoped::testing::ProjectDataPath("verifier/jointdeep.weights"));
  WriteText(dir + "/cut.weights", weights.substr(0, 600));
  r = RunStereoped({"run", "--sequence", jpg, "--calib", DataPath(kCalib), "--out", out_ + "2",
                    "--verifier-weights", dir + "/cut.weights"});
  EXPECT_EQ(r.code, kExitError);
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.log();
  // train-templates creates the bank's folder; calibrate wants the square size.
  r = RunStereoped({"train-templates", "--sequence", DataPath(kPairs), "--calib", DataPath(kCalib),
                    "--annotations", DataPath("eth_bahnhof/annotations/bahnhof-annot.idl"),
                    "--first", "1", "--last", "2", "--out", dir + "/banks/new/x.yaml"});
  EXPECT_EQ(r.code, kExitOk) << r.log();
  EXPECT_TRUE(fs::exists(dir + "/banks/new/x.yaml"));
  r = RunStereoped({"calibrate", "--left", "l*.png", "--right", "r*.png", "--board", "9x6", "--out",
                    dir + "/rig.yaml"});
  EXPECT_EQ(r.code, kExitUsage);
  EXPECT_NE((r.out + r.err).find("--square"), std::string::npos) << r.log();
}

}  // namespace
}  // namespace stereoped::app
