#include "groundplane/ransac_plane.h"

#include <cmath>
#include <random>

namespace stereoped::groundplane {

void FitPlaneRansac(const std::vector<Eigen::Vector3d>& points, const RansacPlaneOptions& options,
                    RansacPlaneReport* report_out, std::vector<int>* scoring_buffer) {
  RansacPlaneReport& report = *report_out;
  report.success = false;
  report.trials = 0;
  report.plane = GroundPlane();
  report.inlier_mask.clear();
  report.inlier_count = 0;
  const int n = static_cast<int>(points.size());
  if (n < 3) return;
  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int>& scoring = *scoring_buffer;
  scoring.clear();
  if (n <= options.max_scoring_points) {
    for (int i = 0; i < n; ++i) scoring.push_back(i);
  } else {
    for (int i = 0; i < options.max_scoring_points; ++i) scoring.push_back(pick(rng));
  }
  const double cos_max = std::cos(options.max_angle_to_reference_deg * M_PI / 180.0);
  double best_score = 0;
  int best_inliers = -1;  // of the best model; -1: none scored
  for (int trial = 0; trial < options.iterations; ++trial) {
    ++report.trials;
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    Eigen::Vector3d normal = (b - a).cross(c - a);
    const double norm = normal.norm();
    if (norm < 1e-9) continue;  // degenerate sample
    normal /= norm;
    if (normal.dot(options.reference_normal) < 0) normal = -normal;
    if (normal.dot(options.reference_normal) < cos_max) continue;
    const double d = -normal.dot(a);
    int inliers = 0, below = 0;
    for (int i : scoring) {
      const double h = normal.dot(points[i]) + d;
      inliers += std::abs(h) < options.inlier_threshold_m;
      below += h <= -options.inlier_threshold_m;
    }
    const double score = inliers - options.below_weight * below;
    if (best_inliers < 0 || score > best_score) {
      best_score = score;
      best_inliers = inliers;
      report.plane.normal = normal;
      report.plane.d = d;
    }
  }
  if (best_inliers < 3) return;
  report.inlier_mask.assign(n, false);
  for (int i = 0; i < n; ++i) {
    if (std::abs(report.plane.HeightOf(points[i])) < options.inlier_threshold_m) {
      report.inlier_mask[i] = true;
      ++report.inlier_count;
    }
  }
  report.success = report.inlier_count >= 3;
}

}  // namespace stereoped::groundplane
