// The public interface (stereoped/stereoped.h) on real Bahnhof pairs: what an embedding program
// gets is what `stereoped run` writes.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "io/sequence.h"
#include "stereoped/stereoped.h"
#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

namespace stereoped {
namespace {

using stereoped::testing::DataPath;
using stereoped::testing::kBahnhofCalib;
using stereoped::testing::kBahnhofPairs;

TEST(PublicApi, FindsTheBahnhofPeopleWithTimingAndNoTimingRecorder) {
  STEREOPED_REQUIRE_DATA(kBahnhofCalib);
  Detector detector = Detector::FromRigFile(DataPath(kBahnhofCalib));
  int people = 0;
  for (const io::FramePaths& f : io::FindFrames(DataPath(kBahnhofPairs), 1, 2)) {
    const io::StereoImages images = io::ReadStereoImages(f);
    const FrameResult untimed = detector.Process(images.left, images.right, f.index * 0.1);
    EXPECT_TRUE(untimed.timing.empty());
    EXPECT_DOUBLE_EQ(untimed.timestamp_s, f.index * 0.1);
    const FrameResult r = detector.Process(images.left, images.right, f.index * 0.1, true);
    EXPECT_EQ(r.timing.size(), 9u);
    EXPECT_NEAR(r.camera_height_m, 0.964, 0.06);
    for (size_t i = 0; i < r.people.size(); ++i) {
      const Person& p = r.people[i];
      EXPECT_GE(p.score, 0.5);
      if (i > 0) {
        EXPECT_LE(p.score, r.people[i - 1].score) << "by score";
      }
      EXPECT_GT(p.depth_m, 3.0);
      EXPECT_LT(p.depth_m, 20.0);
      EXPECT_GT(p.box.height, 40.0);
    }
    people += static_cast<int>(r.people.size());
  }
  // Frames 1-2 hold three people >= 50 px each that the default run finds (README).
  EXPECT_EQ(people, 6);
}

TEST(PublicApi, BadInputIsAClearError) {
  STEREOPED_REQUIRE_DATA(kBahnhofCalib);
  EXPECT_THROW(Detector::FromRigFile("/nonexistent/rig.yaml"), std::exception);
  Detector detector = Detector::FromRigFile(DataPath(kBahnhofCalib));
  EXPECT_THROW(detector.Process(cv::Mat(), cv::Mat()), std::invalid_argument);
  const cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(detector.Process(small, small), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped
