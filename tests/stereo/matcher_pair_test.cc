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

// One pass only where it restates both steps: also where the rectifier averages raw blocks
// first (a camera with more pixels than the detector needs), not for an already rectified pair
// or another interpolation.
TEST(MatcherPair, RectifiesHalvedInOnePassWhereItCan) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  const cv::Mat left = io::ReadImage(BahnhofImage(3, 0), io::ImageMode::kGray);
  const cv::Mat right = io::ReadImage(BahnhofImage(3, 1), io::ImageMode::kGray);
  RectifiedPair half;
  EXPECT_TRUE(Rectifier(BahnhofRig(), RectifierOptions{}).RectifyHalved(left, right, &half));
  EXPECT_EQ(half.left.size(), cv::Size(320, 240));
  for (const int k : {2, 3}) {
    calib::StereoRig big = BahnhofRig();
    const cv::Matx33d times_k(k, 0, 0, 0, k, 0, 0, 0, 1);
    big.left.K = times_k * big.left.K;
    big.right.K = times_k * big.right.K;
    big.image_size = cv::Size(640 * k, 480 * k);
    const Rectifier shrinking(big, RectifierOptions{});
    ASSERT_EQ(shrinking.geometry().size, cv::Size(640, 480));
    cv::Mat big_left, big_right;
    cv::resize(left, big_left, big.image_size, 0, 0, cv::INTER_CUBIC);
    cv::resize(right, big_right, big.image_size, 0, 0, cv::INTER_CUBIC);
    ASSERT_TRUE(shrinking.RectifyHalved(big_left, big_right, &half)) << k;
    const RectifiedPair full = shrinking.Rectify(big_left, big_right);
    cv::Mat want_left, want_right;
    cv::resize(full.left, want_left, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    cv::resize(full.right, want_right, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    ExpectSamePair(half, want_left, want_right, "camera x " + std::to_string(k));
  }
  calib::StereoRig rectified = BahnhofRig();
  rectified.rectified = true;
  EXPECT_FALSE(Rectifier(rectified, RectifierOptions{}).RectifyHalved(left, right, &half));
  RectifierOptions cubic;
  cubic.interpolation = cv::INTER_CUBIC;
  EXPECT_FALSE(Rectifier(BahnhofRig(), cubic).RectifyHalved(left, right, &half));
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
