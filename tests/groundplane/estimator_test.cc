#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "groundplane/ground_plane_estimator.h"
#include "tests/groundplane/synthetic_scene.h"

namespace stereoped::groundplane {
namespace {

using stereoped::testing::RenderCloud;
using stereoped::testing::SyntheticScene;

// Walls, boxes and noise: together about 40 % of the valid points are not ground.
SyntheticScene ClutteredScene(double height, double pitch, double roll, unsigned seed) {
  SyntheticScene s;
  s.plane = GroundPlane::FromHeightPitchRoll(height, pitch, roll);
  s.verticals = {{-6, 4, -2, 14, 0, 6},       // building front on the left
                 {2.5, 3, 4, 12, 0, 5},       // wall on the right
                 {-1.2, 6, -0.6, 6, 0, 1.8},  // a person-sized box
                 {0.5, 8, 1.5, 8.3, 0, 1.0},  // a crate
                 {-4, 16, 4, 16, 0, 8}};      // the end of the street
  s.outlier_fraction = 0.25;
  s.seed = seed;
  return s;
}

double OutlierShare(const cv::Mat& cloud, const cv::Mat& is_ground) {
  int valid = 0, ground = 0;
  for (int v = 0; v < cloud.rows; ++v) {
    for (int u = 0; u < cloud.cols; ++u) {
      if (cloud.at<cv::Vec3f>(v, u)[2] > 0) {
        ++valid;
        ground += is_ground.at<uchar>(v, u);
      }
    }
  }
  return 1.0 - static_cast<double>(ground) / valid;
}

// The matcher the synthetic scenes stand for: 100 px of disparity at 1 m, about the ETH rig's at
// half scale (100.7): depth noise 0.00125 z^2, candidates to 12 m.
constexpr double kDisparityAt1mPx = 100.0;

// auto follows the matcher's depth resolution: a finer matcher has less depth noise and sees
// usable ground farther; given values are kept; a matcher without a resolution is refused.
TEST(GroundPlaneEstimator, AutoNoiseAndRangeFollowTheMatcher) {
  const GroundPlaneOptions defaults;
  EXPECT_FALSE(defaults.IsResolved());
  const GroundPlaneOptions eth = ResolveForMatcher(defaults, kDisparityAt1mPx);
  ASSERT_TRUE(eth.IsResolved());
  EXPECT_DOUBLE_EQ(eth.depth_noise_per_m2, 0.00125);
  EXPECT_NEAR(eth.max_range_m, 12.0, 1e-9);
  // KITTI at half scale (718.9 px x 0.5 x 0.537 m) and at a third.
  const GroundPlaneOptions kitti_half = ResolveForMatcher(defaults, 193.0);
  EXPECT_NEAR(kitti_half.depth_noise_per_m2, 0.125 / 193.0, 1e-12);
  EXPECT_NEAR(kitti_half.max_range_m, 16.67, 0.01);
  EXPECT_NEAR(ResolveForMatcher(defaults, 128.7).max_range_m, 13.61, 0.01);
  // At the auto range the depth noise is max_range_noise_m, whatever the matcher.
  for (const double d : {20.0, 100.0, 400.0}) {
    const GroundPlaneOptions o = ResolveForMatcher(defaults, d);
    EXPECT_NEAR(o.depth_noise_per_m2 * o.max_range_m * o.max_range_m, o.max_range_noise_m, 1e-12);
  }
  // Given values are kept; a given noise sets the auto range.
  GroundPlaneOptions given;
  given.depth_noise_per_m2 = 0.002;
  given.max_range_m = 9.0;
  EXPECT_EQ(ResolveForMatcher(given, 193.0).depth_noise_per_m2, 0.002);
  EXPECT_EQ(ResolveForMatcher(given, 193.0).max_range_m, 9.0);
  given.max_range_m = 0.0;
  EXPECT_NEAR(ResolveForMatcher(given, 193.0).max_range_m, std::sqrt(0.18 / 0.002), 1e-9);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(ResolveForMatcher(defaults, bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW(SearchGroundPlane(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0, 1, 5)), defaults),
               std::invalid_argument);
  GroundPlaneOptions negative;
  negative.max_range_m = -1.0;
  EXPECT_THROW(negative.Check(), std::invalid_argument);
  // The estimator works with the resolved options.
  const GroundPlaneEstimator estimator(defaults, 193.0);
  EXPECT_EQ(estimator.options().max_range_m, kitti_half.max_range_m);
}

TEST(GroundPlaneEstimator, RecoversKnownPlanesAmongOutliers) {
  unsigned seed = 1;
  int scored = 0, unscored = 0, within_1cm = 0;
  double worst_height_error = 0;
  for (double height : {0.5, 1.0, 2.0}) {
    // Pitch down to -12 only: a camera with a 51 degree vertical field of view that looks up
    // by 20 degrees sees no ground within 10 m (nothing to estimate from). Roll goes to +-20.
    // Scenes with less than 10 % ground in view are counted, printed and not scored.
    for (double pitch : {-12.0, -5.0, 0.0, 8.0, 20.0}) {
      for (double roll : {-20.0, 0.0, 15.0}) {
        const SyntheticScene scene = ClutteredScene(height, pitch, roll, ++seed);
        cv::Mat is_ground;
        const cv::Mat cloud = RenderCloud(scene, &is_ground);
        const double outliers = OutlierShare(cloud, is_ground);
        // The prior is a rough guess: 3 degrees and 10 cm off.
        GroundPlaneOptions options;
        options.camera_height_m = height + 0.1;
        options.pitch_deg = pitch + 3.0;
        options.roll_deg = roll - 2.0;
        GroundPlaneEstimator estimator(options, kDisparityAt1mPx);
        const GroundPlaneResult r = estimator.Estimate({cloud, scene.f_px});
        SCOPED_TRACE(::testing::Message() << "h " << height << " pitch " << pitch << " roll "
                                          << roll << " outliers " << outliers);
        EXPECT_GT(outliers, 0.35);
        if (outliers > 0.9) {
          // Looking up from 2 m, the first ground is 8 m away: too little to fit to 0.3 deg.
          std::printf("not scored: h %.1f pitch %.0f roll %.0f, %.0f %% ground in view\n", height,
                      pitch, roll, 100 * (1 - outliers));
          ++unscored;
          continue;
        }
        ++scored;
        ASSERT_TRUE(r.estimated()) << r.Describe() << " candidates " << r.candidate_count;
        EXPECT_LT(r.plane.AngleToDeg(scene.plane), 0.3);
        const double height_error = std::abs(r.plane.d - height);
        EXPECT_LT(height_error, 0.02);
        within_1cm += height_error < 0.01;
        worst_height_error = std::max(worst_height_error, height_error);
      }
    }
  }
  EXPECT_GE(scored, 42) << unscored << " scenes had less than 10 % ground in view";
  // Measured: 41 of 42 within 1 cm; the worst, 1.02 cm, is 2 m high looking up 5 degrees
  // with roll -20, where the nearest ground in view is 3.4 m away and d is extrapolated.
  EXPECT_GE(within_1cm, scored - 1) << "worst height error " << worst_height_error << " m";
}

TEST(GroundPlaneEstimator, IsReproducibleWithASeed) {
  const SyntheticScene scene = ClutteredScene(1.0, 2.0, 1.0, 5);
  const cv::Mat cloud = RenderCloud(scene);
  GroundPlaneEstimator a{GroundPlaneOptions{}, kDisparityAt1mPx},
      b{GroundPlaneOptions{}, kDisparityAt1mPx};
  const GroundPlaneResult ra = a.Estimate({cloud, 500}), rb = b.Estimate({cloud, 500});
  EXPECT_EQ(ra.plane.normal, rb.plane.normal);
  EXPECT_EQ(ra.plane.d, rb.plane.d);
  EXPECT_EQ(ra.inlier_count, rb.inlier_count);
}

TEST(GroundPlaneEstimator, FixedModeReturnsTheConfiguredPlane) {
  GroundPlaneOptions options;
  options.mode = GroundMode::kFixed;
  options.camera_height_m = 0.964;
  options.normal = {0.00897, -0.99953, -0.02929};
  GroundPlaneEstimator estimator(options, kDisparityAt1mPx);
  const GroundPlaneResult r = estimator.Estimate({cv::Mat(), 500});
  EXPECT_EQ(r.status, GroundStatus::kFixed);
  EXPECT_NEAR(r.plane.pitch_deg(), 1.68, 0.01);
  EXPECT_DOUBLE_EQ(r.plane.d, 0.964);
}

TEST(GroundPlaneEstimator, NoDepthFallsBackWithoutNaN) {
  GroundPlaneEstimator estimator{GroundPlaneOptions{}, kDisparityAt1mPx};
  const GroundPlaneResult r =
      estimator.Estimate({cv::Mat(480, 640, CV_32FC3, cv::Scalar(0, 0, 0)), 500});
  EXPECT_FALSE(r.estimated());
  EXPECT_EQ(r.status, GroundStatus::kFallback);
  EXPECT_FALSE(r.fallback_reason.empty());
  EXPECT_TRUE(r.plane.IsFinite());
  EXPECT_DOUBLE_EQ(r.plane.d, GroundPlaneOptions{}.camera_height_m);
}

TEST(GroundPlaneEstimator, WallFillingTheImageKeepsThePreviousPlane) {
  GroundPlaneEstimator estimator{GroundPlaneOptions{}, kDisparityAt1mPx};
  const SyntheticScene good = ClutteredScene(1.0, 2.0, 0.0, 9);
  const GroundPlaneResult first = estimator.Estimate({RenderCloud(good), 500});
  ASSERT_TRUE(first.estimated()) << first.Describe();
  SyntheticScene wall;
  wall.plane = good.plane;
  wall.verticals = {{-20, 1.5, 20, 1.5, -5, 20}};  // a wall 1.5 m ahead covers everything
  const GroundPlaneResult r = estimator.Estimate({RenderCloud(wall), 500});
  EXPECT_FALSE(r.estimated());
  EXPECT_NE(r.fallback_reason.find("previous plane kept"), std::string::npos) << r.Describe();
  EXPECT_EQ(r.plane.normal, first.plane.normal);
  EXPECT_TRUE(r.plane.IsFinite());
}

TEST(GroundPlaneEstimator, TemporalPriorTracksAMovingHelmet) {
  GroundPlaneOptions options;
  options.camera_height_m = 1.6;  // a person's helmet
  GroundPlaneEstimator estimator(options, kDisparityAt1mPx);
  for (int frame = 0; frame < 10; ++frame) {
    const double pitch = 2.0 * frame, roll = -1.0 * frame;  // the head turns 2 deg per frame
    const SyntheticScene scene = ClutteredScene(1.6, pitch, roll, 100 + frame);
    const GroundPlaneResult r = estimator.Estimate({RenderCloud(scene), 500});
    ASSERT_TRUE(r.estimated()) << "frame " << frame << ": " << r.Describe();
    EXPECT_LT(r.plane.AngleToDeg(scene.plane), 0.3) << "frame " << frame;
  }
}

TEST(GroundPlaneOptions, CheckNamesTheField) {
  GroundPlaneOptions o;
  EXPECT_THROW(ParseGroundMode("magic"), std::invalid_argument);
  EXPECT_EQ(ParseGroundMode(GroundModeName(GroundMode::kFixed)), GroundMode::kFixed);
  o.normal = {0, 1, 0};
  try {
    o.Check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GroundPlaneOptions::normal"), std::string::npos);
  }
}

}  // namespace
}  // namespace stereoped::groundplane
