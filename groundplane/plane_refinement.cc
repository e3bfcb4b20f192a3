#include "groundplane/plane_refinement.h"

#include <ceres/tiny_solver.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "groundplane/plane_refinement_residuals.h"

namespace stereoped::groundplane {

struct PlaneRefinement::Solver {
  explicit Solver(int max_points) : residuals(max_points) {}
  PlaneRefinementResiduals residuals;
  ceres::TinySolver<PlaneRefinementResiduals> tiny;
};

PlaneRefinement::PlaneRefinement(int max_points) {
  if (max_points < 1) {
    throw std::invalid_argument("PlaneRefinement: max_points must be >= 1, got " +
                                std::to_string(max_points));
  }
  solver_ = std::make_unique<Solver>(max_points);
}

PlaneRefinement::~PlaneRefinement() = default;
PlaneRefinement::PlaneRefinement(PlaneRefinement&&) noexcept = default;
PlaneRefinement& PlaneRefinement::operator=(PlaneRefinement&&) noexcept = default;

int PlaneRefinement::max_points() const {
  return solver_ ? static_cast<int>(solver_->residuals.x.size()) : 0;
}

void PlaneRefinement::SetPoints(const std::vector<const Eigen::Vector3d*>& points,
                                const std::vector<double>& sigmas_m) {
  PlaneRefinementResiduals& r = solver_->residuals;
  if (points.size() > r.x.size() || sigmas_m.size() != points.size()) {
    throw std::invalid_argument("PlaneRefinement::SetPoints: " + std::to_string(points.size()) +
                                " points, " + std::to_string(sigmas_m.size()) +
                                " sigmas, room for " + std::to_string(r.x.size()));
  }
  for (size_t i = 0; i < r.x.size(); ++i) {
    if (i < points.size()) {
      r.x[i] = points[i]->x();
      r.y[i] = points[i]->y();
      r.z[i] = points[i]->z();
      r.inv_sigma[i] = 1.0 / sigmas_m[i];
    } else {
      r.x[i] = r.y[i] = r.z[i] = 0.0;
      r.inv_sigma[i] = 0.0;  // residual and gradient 0: the row adds nothing
    }
  }
}

void PlaneRefinement::SetPrior(const GroundPlane& prior, double sigma_normal, double sigma_d_m) {
  PlaneRefinementResiduals& r = solver_->residuals;
  r.prior_normal = prior.normal;
  r.prior_d = prior.d;
  r.prior_inv_sigma_n = 1.0 / sigma_normal;
  r.prior_inv_sigma_d = 1.0 / sigma_d_m;
}

void PlaneRefinement::ClearPrior() {
  solver_->residuals.prior_inv_sigma_n = 0.0;
  solver_->residuals.prior_inv_sigma_d = 0.0;
}

int PlaneRefinement::Solve(int max_iterations, Eigen::Vector3d* normal, double* d) {
  PlaneRefinementResiduals& r = solver_->residuals;
  const double length = normal->norm();
  if (!(length > 0.0 && std::isfinite(length) && std::isfinite(*d))) {
    throw std::invalid_argument("PlaneRefinement::Solve: the start plane is degenerate (|n| = " +
                                std::to_string(length) + ", d = " + std::to_string(*d) + ")");
  }
  if (max_iterations < 0 || max_iterations > 100000) {
    throw std::invalid_argument("PlaneRefinement::Solve: max_iterations " +
                                std::to_string(max_iterations) + ", expected in [0, 100000]");
  }
  r.SetChart(*normal);
  Eigen::Vector3d x(0.0, 0.0, *d / length);
  // TinySolver counts its first evaluation as an iteration: one more gives max_iterations
  // steps, as Ceres' Solver::Options::max_num_iterations does.
  solver_->tiny.options.max_num_iterations = max_iterations + 1;
  const auto& summary = solver_->tiny.Solve(r, &x);
  *normal = r.Normal(x[0], x[1]);
  *d = x[2];
  return std::min(summary.iterations, max_iterations);
}

}  // namespace stereoped::groundplane
