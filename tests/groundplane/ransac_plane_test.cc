// RANSAC's one-sided rule (RansacPlaneOptions::below_weight): the ground is the lowest extended
// surface. A road beside a wider platform 30 cm higher, models within 0.5 degrees of level:
// counting inliers alone, the platform's plane wins; with a point below a plane counting against
// it, the road's does.

#include "groundplane/ransac_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace stereoped::groundplane {
namespace {

constexpr double kCameraHeightM = 1.65;
constexpr double kKerbM = 0.3;  // a raised platform beside a road

// Camera frame (x right, y down, z ahead): road at y = h for x in [-2, 0.5], platform at
// y = h - kerb for x in [0.5, 5], z in [5, 15], 1 cm of noise.
std::vector<Eigen::Vector3d> RoadAndSidewalk() {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> points;
  for (double z = 5; z <= 15; z += 0.25) {
    for (double x = -2; x <= 5; x += 0.1) {
      const double y = x < 0.5 ? kCameraHeightM : kCameraHeightM - kKerbM;
      points.emplace_back(x, y + noise(rng), z);
    }
  }
  return points;
}

GroundPlane Fit(const std::vector<Eigen::Vector3d>& points, double below_weight) {
  RansacPlaneOptions options;
  options.iterations = 300;
  options.inlier_threshold_m = 0.05;
  options.below_weight = below_weight;
  options.max_angle_to_reference_deg = 0.5;  // no model can span both surfaces
  options.seed = 3;
  RansacPlaneReport report;
  std::vector<int> scoring;
  FitPlaneRansac(points, options, &report, &scoring);
  EXPECT_TRUE(report.success);
  return report.plane;
}

TEST(RansacPlane, TheLowestSupportedSurfaceIsTheGround) {
  const std::vector<Eigen::Vector3d> points = RoadAndSidewalk();
  const GroundPlane inliers_only = Fit(points, 0.0);
  EXPECT_NEAR(inliers_only.camera_height_m(), kCameraHeightM - kKerbM, 0.03)
      << "the wider platform has more inliers";
  const GroundPlane lowest = Fit(points, 1.0);
  EXPECT_NEAR(lowest.camera_height_m(), kCameraHeightM, 0.03);
  EXPECT_LT(std::abs(lowest.roll_deg()), 1.0);
}

TEST(RansacPlane, NoPointsBelowChangesNothing) {
  // A single flat road: the rule has nothing to count, both fits agree.
  std::vector<Eigen::Vector3d> road;
  for (double z = 5; z <= 15; z += 0.5) {
    for (double x = -3; x <= 3; x += 0.2) road.emplace_back(x, kCameraHeightM, z);
  }
  const GroundPlane a = Fit(road, 0.0), b = Fit(road, 1.0);
  EXPECT_NEAR(a.camera_height_m(), kCameraHeightM, 1e-9);
  EXPECT_NEAR(b.camera_height_m(), kCameraHeightM, 1e-9);
}

}  // namespace
}  // namespace stereoped::groundplane
