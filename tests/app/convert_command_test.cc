// `stereoped convert` makes recordings of a folder that `run` reads back with the folder's
// detections: a side-by-side video (FFV1, lossless) and a ROS 1 bag give exactly the same boxes
// and scores on Bahnhof 0-5. Bad command lines and inputs write nothing.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands.h"
#include "io/frame_source.h"
#include "io/ros1_bag_writer.h"
#include "tests/support/cli_capture.h"
#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

namespace stereoped::app {
namespace {
namespace fs = std::filesystem;
using stereoped::testing::DataPath;
using stereoped::testing::FileNames;
using stereoped::testing::kBahnhofCalib;
using stereoped::testing::kBahnhofPairs;
using stereoped::testing::MakeTempDir;

using Outcome = stereoped::testing::CliOutcome;

Outcome ConvertCommandLine(std::vector<std::string> args) {
  return stereoped::testing::RunCaptured(&RunConvert, "convert", std::move(args));
}
Outcome RunOnConverted(std::vector<std::string> args) {
  return stereoped::testing::RunCaptured(&RunRun, "run", std::move(args));
}

// Per frame of a run's detections.jsonl: every kept person's box, score and track id.
std::vector<nlohmann::json> People(const std::string& run) {
  std::ifstream in(run + "/detections.jsonl");
  std::vector<nlohmann::json> frames;
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json people = nlohmann::json::array();
    const nlohmann::json record = nlohmann::json::parse(line);
    for (const nlohmann::json& d : record.at("detections")) {
      people.push_back({d.at("box"), d.at("score"), d.value("track_id", -1)});
    }
    frames.push_back(people);
  }
  return frames;
}

class ConvertCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOPED_REQUIRE_DATA(kBahnhofCalib);
    dir_ = MakeTempDir("convert");
  }
  std::string dir_;
};

TEST_F(ConvertCommand, VideoAndBagGiveTheFoldersDetections) {
  const std::string calib = DataPath(kBahnhofCalib);
  const Outcome c = ConvertCommandLine(
      {"--sequence", DataPath(kBahnhofPairs), "--calib", calib, "--first", "0", "--last", "5",
       "--video", dir_ + "/both_views.avi", "--bag", dir_ + "/recording.bag", "--left-topic",
       "/stereo/left/image_raw", "--right-topic", "/stereo/right/image_raw"});
  ASSERT_EQ(c.code, kExitOk) << c.log;
  EXPECT_NE(c.log.find("6 pairs (frames 0..5)"), std::string::npos) << c.log;
  EXPECT_NE(c.out.find("both_views.avi"), std::string::npos) << c.out;
  for (const std::string& name : FileNames(dir_)) {
    EXPECT_EQ(name.find(".part"), std::string::npos) << name << " left behind";
  }
  ASSERT_EQ(RunOnConverted({"--sequence", DataPath(kBahnhofPairs), "--calib", calib, "--last", "5",
                            "--out", dir_ + "/folder"})
                .code,
            kExitOk);
  const Outcome video =
      RunOnConverted({"--video", dir_ + "/both_views.avi", "--layout", "side-by-side", "--calib",
                      calib, "--out", dir_ + "/video"});
  ASSERT_EQ(video.code, kExitOk) << video.log;
  const std::vector<nlohmann::json> folder = People(dir_ + "/folder");
  ASSERT_EQ(folder.size(), 6u);
  size_t people = 0;
  for (const nlohmann::json& f : folder) people += f.size();
  ASSERT_GT(people, 10u);
  EXPECT_EQ(People(dir_ + "/video"), folder) << "FFV1 is lossless: the same boxes and scores";
  if (io::Ros1BagWriterBuiltIn()) {
    const Outcome bag = RunOnConverted(
        {"--bag", dir_ + "/recording.bag", "--left-topic", "/stereo/left/image_raw",
         "--right-topic", "/stereo/right/image_raw", "--calib", calib, "--out", dir_ + "/bag"});
    ASSERT_EQ(bag.code, kExitOk) << bag.log;
    EXPECT_EQ(People(dir_ + "/bag"), folder) << "bgr8 images: the same boxes and scores";
    // Without --calib the rig is the bag's CameraInfo pair, which convert wrote from the rig.
    const Outcome info = RunOnConverted(
        {"--bag", dir_ + "/recording.bag", "--left-topic", "/stereo/left/image_raw",
         "--right-topic", "/stereo/right/image_raw", "--out", dir_ + "/bag_camera_info"});
    ASSERT_EQ(info.code, kExitOk) << info.log;
    EXPECT_NE(info.log.find("rig from the bag's CameraInfo"), std::string::npos) << info.log;
    const std::vector<nlohmann::json> from_info = People(dir_ + "/bag_camera_info");
    ASSERT_EQ(from_info.size(), folder.size());
    for (size_t i = 0; i < folder.size(); ++i) {
      ASSERT_EQ(from_info[i].size(), folder[i].size()) << "frame " << i;
      for (size_t j = 0; j < folder[i].size(); ++j) {
        for (int k = 0; k < 4; ++k) {
          EXPECT_NEAR(from_info[i][j][0][k].get<double>(), folder[i][j][0][k].get<double>(), 1.0)
              << "frame " << i << " box " << j;
        }
      }
    }
  }
}

// A KITTI folder's calib.txt is its rig; its times.txt spaces the stamps (the video's rate).
TEST_F(ConvertCommand, KittiFolderTakesItsCalibrationAndTimes) {
  STEREOPED_REQUIRE_DATA("kitti_odometry_slam_demo");
  const Outcome c = ConvertCommandLine({"--sequence", DataPath("kitti_odometry_slam_demo"),
                                        "--last", "2", "--video", dir_ + "/kitti.avi"});
  ASSERT_EQ(c.code, kExitOk) << c.log;
  EXPECT_NE(c.log.find("calib.txt (found beside the frames)"), std::string::npos) << c.log;
  const auto source = io::OpenStereoVideo(dir_ + "/kitti.avi", io::StereoLayout::kSideBySide);
  EXPECT_EQ(source->size(), 3);
  common::FrameInfo frame;
  common::StereoImages images;
  std::string reason;
  ASSERT_EQ(source->Next(&frame, &images, &reason), common::SourceStatus::kFrame);
  ASSERT_EQ(source->Next(&frame, &images, &reason), common::SourceStatus::kFrame);
  EXPECT_NEAR(frame.timestamp_s, 0.1036, 0.002) << "times.txt's spacing, about 9.65 fps";
  EXPECT_EQ(images.left.size(), cv::Size(1241, 376));
}

TEST_F(ConvertCommand, BadCommandLinesAndInputsWriteNothing) {
  const std::string seq = DataPath(kBahnhofPairs);
  EXPECT_EQ(ConvertCommandLine({"--sequence", seq}).code, kExitUsage) << "no output";
  EXPECT_EQ(ConvertCommandLine({"--sequence", seq, "--bag", dir_ + "/a.bag"}).code, kExitUsage)
      << "a bag without topics";
  EXPECT_EQ(
      ConvertCommandLine({"--sequence", seq, "--video", dir_ + "/a.avi", "--codec", "h264"}).code,
      kExitUsage);
  EXPECT_EQ(ConvertCommandLine(
                {"--sequence", seq, "--video", dir_ + "/a.avi", "--first", "4", "--last", "2"})
                .code,
            kExitUsage);
  const Outcome missing =
      ConvertCommandLine({"--sequence", dir_ + "/none", "--video", dir_ + "/a.avi"});
  EXPECT_EQ(missing.code, kExitError);
  EXPECT_NE(missing.log.find(dir_ + "/none: no such folder"), std::string::npos) << missing.log;
  const Outcome out = ConvertCommandLine({"--sequence", seq, "--video", dir_ + "/no/such/a.avi"});
  EXPECT_EQ(out.code, kExitError);
  EXPECT_NE(out.log.find(dir_ + "/no/such/a.avi"), std::string::npos) << out.log;
  const Outcome range =
      ConvertCommandLine({"--sequence", seq, "--video", dir_ + "/a.avi", "--first", "50"});
  EXPECT_EQ(range.code, kExitError);
  EXPECT_TRUE(FileNames(dir_).empty());
  EXPECT_EQ(ConvertCommandLine({"--help"}).code, kExitOk);
}

}  // namespace
}  // namespace stereoped::app
