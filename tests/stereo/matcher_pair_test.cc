#include "stereo/matcher_pair.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "io/image_file.h"
#include "stereo/disparity_estimator.h"
#include "tests/stereo/bahnhof_fixture.h"

namespace stereoped::stereo {
namespace {

using stereoped::testing::BahnhofImage;
using stereoped::testing::BahnhofRig;

void ExpectSamePair(const RectifiedPair& a, const cv::Mat& left, const cv::Mat& right,
                    const std::string& what) {
  ASSERT_EQ(a.left.size(), left.size()) << what;
  EXPECT_EQ(cv::norm(a.left, left, cv::NORM_INF), 0.0) << what;
  EXPECT_EQ(cv::norm(a.right, right, cv::NORM_INF), 0.0) << what;
}

// What the frame loop matches is what the matcher would make of the full-size rectified pair: on
// the ETH rig at 1/2 (one pass), 1/3 and 1 (through the full-size pair), and on a rectified rig.
TEST(MatcherPair, IsTheReducedRectifiedPair) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  const cv::Mat left = io::ReadImage(BahnhofImage(3, 0), io::ImageMode::kGray);
  const cv::Mat right = io::ReadImage(BahnhofImage(3, 1), io::ImageMode::kGray);
  calib::StereoRig rectified_rig = BahnhofRig();
  rectified_rig.rectified = true;
  rectified_rig.left.D = cv::Mat::zeros(1, 5, CV_64F);
  rectified_rig.right.D = cv::Mat::zeros(1, 5, CV_64F);
  rectified_rig.right.K = rectified_rig.left.K;
  rectified_rig.R = cv::Matx33d::eye();
  for (const calib::StereoRig& rig : {BahnhofRig(), rectified_rig}) {
    const Rectifier rectifier(rig, RectifierOptions{});
    const RectifiedPair full = rectifier.Rectify(left, right);
    for (const double scale : {0.5, 1.0 / 3.0, 1.0}) {
      RectifiedPair scratch, pair;
      RectifyForMatcher(rectifier, scale, left, right, &scratch, &pair);
      cv::Mat want_left, want_right;
      cv::resize(full.left, want_left, cv::Size(), scale, scale, cv::INTER_AREA);
      cv::resize(full.right, want_right, cv::Size(), scale, scale, cv::INTER_AREA);
      ExpectSamePair(pair, want_left, want_right,
                     "scale " + std::to_string(scale) + (rig.rectified ? ", rectified rig" : ""));
    }
  }
}

// One pass only where it restates both steps: not for an already rectified pair, nor where the
// rectifier averages raw blocks first (a camera with more pixels than the detector needs).
TEST(MatcherPair, RectifiesHalvedInOnePassOnlyWhereItCan) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  const cv::Mat left = io::ReadImage(BahnhofImage(3, 0), io::ImageMode::kGray);
  RectifiedPair half;
  EXPECT_TRUE(Rectifier(BahnhofRig(), RectifierOptions{}).RectifyHalved(left, left, &half));
  EXPECT_EQ(half.left.size(), cv::Size(320, 240));
  calib::StereoRig big = BahnhofRig();
  big.left.K = cv::Matx33d(2, 0, 0, 0, 2, 0, 0, 0, 1) * big.left.K;
  big.right.K = cv::Matx33d(2, 0, 0, 0, 2, 0, 0, 0, 1) * big.right.K;
  big.image_size = cv::Size(1280, 960);
  const Rectifier shrinking(big, RectifierOptions{});
  ASSERT_EQ(shrinking.geometry().size, cv::Size(640, 480));
  cv::Mat big_left;
  cv::resize(left, big_left, big.image_size);
  EXPECT_FALSE(shrinking.RectifyHalved(big_left, big_left, &half));
  RectifierOptions cubic;
  cubic.interpolation = cv::INTER_CUBIC;
  EXPECT_FALSE(Rectifier(BahnhofRig(), cubic).RectifyHalved(left, left, &half));
}

// The disparity from the matcher's pair equals the one from the full-size pair.
TEST(MatcherPair, GivesTheDisparityOfTheFullSizePair) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  const cv::Mat left = io::ReadImage(BahnhofImage(3, 0), io::ImageMode::kGray);
  const cv::Mat right = io::ReadImage(BahnhofImage(3, 1), io::ImageMode::kGray);
  const Rectifier rectifier(BahnhofRig(), RectifierOptions{});
  const DisparityEstimator matcher(DisparityOptions{}, rectifier.geometry());
  ASSERT_EQ(matcher.options().processing_scale, 0.5);
  const RectifiedPair full = rectifier.Rectify(left, right);
  const DisparityResult want = matcher.Compute(full.left, full.right);
  RectifiedPair scratch, pair;
  RectifyForMatcher(rectifier, 0.5, left, right, &scratch, &pair);
  DisparityResult got;
  matcher.ComputeFromMatcherPair(pair.left, pair.right, rectifier.geometry().size, &got);
  ASSERT_EQ(got.disparity_px.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::norm(got.disparity_px, want.disparity_px, cv::NORM_INF), 0.0);
  EXPECT_EQ(got.valid_count, want.valid_count);
  EXPECT_THROW(
      matcher.ComputeFromMatcherPair(pair.left, full.right, rectifier.geometry().size, &got),
      std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::stereo
