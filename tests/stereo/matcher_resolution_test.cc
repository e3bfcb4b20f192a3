#include "stereo/matcher_resolution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "stereo/disparity_estimator.h"

namespace stereoped::stereo {
namespace {

// The Bahnhof rig after rectification (what `stereoped run` logs for it).
constexpr double kEthF = 503.7, kEthB = 0.401;

// Both left to the rig (the defaults), written out so that the tests do not hang on them.
DisparityOptions Auto() {
  DisparityOptions o;
  o.processing_scale = 0.0;
  o.num_disparities_px = 0;
  return o;
}

// The range SGBM runs with, px at the matcher's scale: the estimator's own rounding.
int ScaledRange(const DisparityOptions& o) {
  return DisparityEstimator(o).scaled_num_disparities();
}

// Auto gives the ETH rig what the fixed defaults before stop 28 gave it.
TEST(MatcherResolution, EthRigGetsHalfScaleAndTheRangeToOnePointSixMetres) {
  const DisparityOptions o = ResolveForRig(Auto(), kEthF, kEthB);
  EXPECT_TRUE(o.IsResolved());
  EXPECT_DOUBLE_EQ(o.processing_scale, 0.5);
  EXPECT_EQ(o.num_disparities_px, 128);
  EXPECT_LE(kEthF * kEthB / o.num_disparities_px, DisparityOptions{}.min_depth_m);
}

// KITTI's colour pair (f 718.9 px, B 0.532 m): a finer depth resolution than ETH's, but only
// 1.4x its focal length; the pixels on a person decide: 1/3, not the 1/4 that depth alone allows.
TEST(MatcherResolution, KittiIsDecimatedByItsFocalLength) {
  const DisparityOptions o = ResolveForRig(Auto(), 718.856, 0.532);
  EXPECT_DOUBLE_EQ(o.processing_scale, 1.0 / 3);
  EXPECT_EQ(ScaledRange(o), 80);  // 718.856 * 0.532 / 3 / 1.6 = 79.7
}

// A camera with 2x or 3x the pixels of the same field of view has 2x or 3x the focal length: it
// is matched at 1/4 or 1/6 with the same 64 px range, so SGBM's cost stays what it is at VGA.
TEST(MatcherResolution, MorePixelsAreMatchedAtTheSameCost) {
  for (int k : {2, 3}) {
    const DisparityOptions o = ResolveForRig(Auto(), k * kEthF, kEthB);
    EXPECT_DOUBLE_EQ(o.processing_scale, 1.0 / (2 * k)) << k;
    EXPECT_EQ(ScaledRange(o), 64) << k;
    // The search still reaches the same nearest depth.
    EXPECT_LE(k * kEthF * kEthB / o.num_disparities_px, DisparityOptions{}.min_depth_m) << k;
  }
}

// Over rigs from a 6 cm baseline webcam to a wide automotive pair: the scale is a whole-pixel
// decimation; neither the disparity of a point 1 m away nor the focal length at the matcher's
// scale falls more than half a decimation step below its target, and the tighter of the two ends
// within half a step of it; the range reaches min_depth_m and is no more than 16 px longer than
// it needs.
TEST(MatcherResolution, DepthResolutionAndRangeFollowTheRig) {
  const DisparityOptions defaults = Auto();
  for (double f : {300.0, 504.0, 721.0, 1000.0, 1400.0, 2000.0}) {
    for (double b : {0.06, 0.12, 0.3, 0.4, 0.54}) {
      const DisparityOptions o = ResolveForRig(defaults, f, b);
      const double n = 1.0 / o.processing_scale;
      EXPECT_NEAR(n, std::round(n), 1e-9) << f << " " << b;
      const double at_1m = f * b * o.processing_scale / defaults.auto_disparity_at_1m_px;
      const double focal = f * o.processing_scale / defaults.auto_focal_px;
      const double tighter = std::min(at_1m, focal);
      if (n > 1) {
        EXPECT_GE(tighter, 1.0 - 0.5 / n) << f << " " << b;
      }
      if (n < 9) {
        EXPECT_LT(tighter, 1.0 + 0.5 / n) << f << " " << b;
      }
      const int scaled = ScaledRange(o);
      const double needed = f * b * o.processing_scale / defaults.min_depth_m;
      EXPECT_EQ(scaled % 16, 0) << f << " " << b;
      EXPECT_GE(scaled, needed - 1e-9) << f << " " << b;
      EXPECT_LT(scaled, std::max(16.0, needed + 16)) << f << " " << b;
      // The estimator takes the resolved options as they are.
      EXPECT_NO_THROW(DisparityEstimator{o}) << f << " " << b;
    }
  }
}

TEST(MatcherResolution, GivenValuesAreKept) {
  DisparityOptions given = Auto();
  given.processing_scale = 0.5;
  given.num_disparities_px = 96;
  const DisparityOptions o = ResolveForRig(given, 3 * kEthF, kEthB);
  EXPECT_DOUBLE_EQ(o.processing_scale, 0.5);
  EXPECT_EQ(o.num_disparities_px, 96);
  // Only the range automatic: it follows the given scale, also one that is not 1/n, and SGBM
  // runs with exactly the multiple of 16 that reaches min_depth_m (rounding the full-resolution
  // range up would add 16: 32 px at 0.3 is 106.7 px, and 107 px comes back as 48).
  given.num_disparities_px = 0;
  EXPECT_EQ(ScaledRange(ResolveForRig(given, 3 * kEthF, kEthB)), 192);
  for (double scale : {0.3, 0.45, 0.7, 1.0 / 3, 1.0 / 7, 0.15}) {
    given.processing_scale = scale;
    for (double f : {300.0, 504.0, 1511.0}) {
      const double needed = f * kEthB * scale / given.min_depth_m;
      const int want = std::max(16, static_cast<int>(std::ceil(needed / 16.0)) * 16);
      EXPECT_EQ(ScaledRange(ResolveForRig(given, f, kEthB)), want) << scale << " " << f;
    }
  }
}

// A baseline given in millimetres would ask for a range no SGBM can hold: said, not attempted.
TEST(MatcherResolution, RigInTheWrongUnitsIsRefused) {
  try {
    ResolveForRig(Auto(), kEthF, 401.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("millimetres"), std::string::npos) << e.what();
  }
}

TEST(MatcherResolution, DecimationStopsAtNine) {
  const DisparityOptions o = ResolveForRig(Auto(), 4000.0, 1.0);
  EXPECT_DOUBLE_EQ(o.processing_scale, 1.0 / 9);
  EXPECT_NO_THROW(o.Check());
}

TEST(MatcherResolution, NeedsAPositiveFocalLengthAndBaseline) {
  const DisparityOptions o = Auto();
  EXPECT_THROW(ResolveForRig(o, 0.0, kEthB), std::invalid_argument);
  EXPECT_THROW(ResolveForRig(o, kEthF, -0.4), std::invalid_argument);
  EXPECT_THROW(ResolveForRig(o, std::numeric_limits<double>::quiet_NaN(), kEthB),
               std::invalid_argument);
  DisparityOptions bad = Auto();
  bad.min_depth_m = -1.0;
  EXPECT_THROW(ResolveForRig(bad, kEthF, kEthB), std::invalid_argument);
}

TEST(MatcherResolution, EstimatorRefusesAutoWithoutTheRig) {
  EXPECT_FALSE(DisparityOptions{}.IsResolved()) << "auto is the default";
  EXPECT_THROW(DisparityEstimator{Auto()}, std::invalid_argument);
  RectifiedGeometry geometry;
  geometry.f_px = kEthF;
  geometry.baseline_m = kEthB;
  const DisparityEstimator estimator(Auto(), geometry);
  EXPECT_DOUBLE_EQ(estimator.options().processing_scale, 0.5);
  EXPECT_EQ(estimator.options().num_disparities_px, 128);
}

}  // namespace
}  // namespace stereoped::stereo
