#pragma once
// RANSAC for a plane through 3D points, with a report (success, trials, inliers, model) and a
// seed for reproducible runs.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "groundplane/ground_plane.h"

namespace stereoped::groundplane {

struct RansacPlaneOptions {
  int iterations = 100;
  double inlier_threshold_m = 0.05;
  // Only models whose (upward) normal is within this angle of `reference_normal` are scored.
  double max_angle_to_reference_deg = 90.0;
  Eigen::Vector3d reference_normal = Eigen::Vector3d(0, -1, 0);
  int max_scoring_points = 2000;  // models are scored on a fixed random subset
  // The ground is the lowest extended surface: a point farther than inlier_threshold_m below a
  // model counts this much against it (0: plain RANSAC, inliers only). A plane tilted from the
  // road up to a kerb keeps road points below it on the kerb's side; the road's plane has none.
  double below_weight = 0.0;
  std::uint32_t seed = 1;
};

struct RansacPlaneReport {
  bool success = false;
  int trials = 0;
  GroundPlane plane;              // normal up, d = offset
  std::vector<bool> inlier_mask;  // over all input points, for the best model
  int inlier_count = 0;
};

// Fits into *report_out (its inlier mask reused), with *scoring_buffer for the scoring subset:
// a caller that keeps both allocates nothing once they have grown.
void FitPlaneRansac(const std::vector<Eigen::Vector3d>& points, const RansacPlaneOptions& options,
                    RansacPlaneReport* report_out, std::vector<int>* scoring_buffer);

}  // namespace stereoped::groundplane
