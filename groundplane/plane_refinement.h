#pragma once
// The Ceres refinement of a ground plane (n on the unit sphere, d): one point-to-plane residual
// per point, whitened by the point's noise sigma, under a Cauchy loss, and an optional soft prior
// towards another plane. The problem is built once for max_points points and refilled per frame
// (points beyond this frame's count get a zero residual): building it per frame cost about
// 7,600 heap allocations, one problem, ~1000 cost functions and their residual blocks.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "groundplane/ground_plane.h"

namespace ceres {
class Problem;
}  // namespace ceres

namespace stereoped::groundplane {

struct PointToPlaneCost;
struct PlanePriorCost;

class PlaneRefinement {
 public:
  explicit PlaneRefinement(int max_points);
  ~PlaneRefinement();
  PlaneRefinement(PlaneRefinement&&) noexcept;
  PlaneRefinement& operator=(PlaneRefinement&&) noexcept;
  PlaneRefinement(const PlaneRefinement&) = delete;
  PlaneRefinement& operator=(const PlaneRefinement&) = delete;

  int max_points() const { return static_cast<int>(points_.size()); }
  // The points of this frame, at most max_points(), each with its noise sigma in metres.
  void SetPoints(const std::vector<const Eigen::Vector3d*>& points,
                 const std::vector<double>& sigmas_m);
  // A soft pull towards `prior`: its normal differences over sigma_normal, its offset over
  // sigma_d_m. ClearPrior() removes it.
  void SetPrior(const GroundPlane& prior, double sigma_normal, double sigma_d_m);
  void ClearPrior();
  // Refines *plane from its current value, at most max_iterations Levenberg-Marquardt steps;
  // returns the iterations run. *plane is unnormalised input and output (n on the sphere).
  int Solve(int max_iterations, Eigen::Vector3d* normal, double* d);

 private:
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<PointToPlaneCost*> points_;  // owned by their cost functions, in problem_
  PlanePriorCost* prior_ = nullptr;
  std::unique_ptr<double[]> parameters_;  // n (3) then d: stable addresses for problem_
};

}  // namespace stereoped::groundplane
