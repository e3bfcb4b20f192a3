#pragma once
// The Ceres refinement of a ground plane (n on the unit sphere, d): one point-to-plane residual
// per point, whitened by the point's noise sigma, under a Cauchy loss, and an optional soft prior
// towards another plane (groundplane/plane_refinement_residuals.h has the rows). It is solved by
// ceres::TinySolver, Ceres' Levenberg-Marquardt for small dense problems, with an analytic
// Jacobian: its buffers are sized once for max_points points and refilled per frame (points
// beyond this frame's count get a zero row), so a frame allocates nothing. A ceres::Problem
// with the same costs, manifold and loss gives the same plane (plane_refinement_test); it cost
// about 165 heap allocations and 0.7 ms per frame (Solve's own set-up and evaluators).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "groundplane/ground_plane.h"

namespace stereoped::groundplane {

class PlaneRefinement {
 public:
  explicit PlaneRefinement(int max_points);
  ~PlaneRefinement();
  PlaneRefinement(PlaneRefinement&&) noexcept;
  PlaneRefinement& operator=(PlaneRefinement&&) noexcept;
  PlaneRefinement(const PlaneRefinement&) = delete;
  PlaneRefinement& operator=(const PlaneRefinement&) = delete;

  int max_points() const;
  // The points of this frame, at most max_points(), each with its noise sigma in metres.
  void SetPoints(const std::vector<const Eigen::Vector3d*>& points,
                 const std::vector<double>& sigmas_m);
  // A soft pull towards `prior`: its normal differences over sigma_normal, its offset over
  // sigma_d_m. ClearPrior() removes it.
  void SetPrior(const GroundPlane& prior, double sigma_normal, double sigma_d_m);
  void ClearPrior();
  // Refines the plane from its current value, at most max_iterations Levenberg-Marquardt
  // iterations (accepted or not, as Ceres counts them); returns the iterations run. *normal
  // need not be unit length on input: the plane n.X + d is rescaled to a unit normal first
  // (throws std::invalid_argument for a zero or non-finite one). On output it is unit length.
  int Solve(int max_iterations, Eigen::Vector3d* normal, double* d);

 private:
  struct Solver;
  std::unique_ptr<Solver> solver_;
};

}  // namespace stereoped::groundplane
