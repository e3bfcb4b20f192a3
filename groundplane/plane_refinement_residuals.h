#pragma once
// The residuals of the ground-plane refinement, in the form ceres::TinySolver minimises: a
// fixed number of rows (max_points point rows, then 4 prior rows) over 3 parameters, with an
// analytic Jacobian.
//
// The plane is height(X) = n.X + d with n on the unit sphere. The normal is charted around a
// start normal n0 with orthonormal tangents t1, t2: n(a, b) = (n0 + a t1 + b t2) / |...|, so
// the parameters are x = (a, b, d) and x = (0, 0, d0) is the start.
//
// Point row i: s = (n.p_i + d) / sigma_i, the signed distance in units of the point's noise,
// under a Cauchy loss: the row is f(s) = sign(s) sqrt(log(1 + s^2)), so that 1/2 f^2 is
// Ceres' CauchyLoss(1) cost 1/2 log(1 + s^2) and the minimum is the one a ceres::Problem with
// that loss finds. A row with inv_sigma 0 is 0 with a zero gradient: it adds nothing.
// Prior rows: (n - n_prior) / sigma_normal (3 rows) and (d - d_prior) / sigma_d; inv_sigma 0
// for both when there is no prior.

#include <Eigen/Core>
#include <vector>

namespace stereoped::groundplane {

struct PlaneRefinementResiduals {
  // What ceres::TinySolver asks of its function.
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 3 };
  static constexpr int kPriorRows = 4;

  explicit PlaneRefinementResiduals(int max_points);

  int NumResiduals() const { return static_cast<int>(x.size()) + kPriorRows; }
  // residuals: NumResiduals() values; jacobian (may be null): column-major NumResiduals() x 3.
  bool operator()(const double* parameters, double* residuals, double* jacobian) const;

  // Charts the normal around `start_normal` (need not be unit length).
  void SetChart(const Eigen::Vector3d& start_normal);
  // The unit normal at the chart's (a, b).
  Eigen::Vector3d Normal(double a, double b) const;

  Eigen::Vector3d n0{0, -1, 0}, t1{1, 0, 0}, t2{0, 0, 1};
  std::vector<double> x, y, z, inv_sigma;  // one per point row
  Eigen::Vector3d prior_normal{0, -1, 0};
  double prior_d = 0.0, prior_inv_sigma_n = 0.0, prior_inv_sigma_d = 0.0;
};

}  // namespace stereoped::groundplane
