#include "groundplane/plane_refinement.h"

#include <ceres/ceres.h>

#include <stdexcept>
#include <string>

#include "groundplane/plane_refinement_cost.h"

namespace stereoped::groundplane {

PlaneRefinement::PlaneRefinement(int max_points)
    : problem_(std::make_unique<ceres::Problem>()), parameters_(new double[4]{0, -1, 0, 1}) {
  if (max_points < 1) {
    throw std::invalid_argument("PlaneRefinement: max_points must be >= 1, got " +
                                std::to_string(max_points));
  }
  double* normal = parameters_.get();
  double* d = parameters_.get() + 3;
  // Residuals are whitened, so the Cauchy loss bends at 1 sigma: points farther off are
  // down-weighted. One loss for every block; the problem deletes it once.
  ceres::LossFunction* loss = new ceres::CauchyLoss(1.0);
  const double origin[3] = {0, 0, 0};
  points_.reserve(max_points);
  for (int i = 0; i < max_points; ++i) {
    auto* cost = new PointToPlaneCost(origin, 1.0);
    cost->inv_sigma = 0.0;  // unused until SetPoints
    points_.push_back(cost);
    problem_->AddResidualBlock(new ceres::AutoDiffCostFunction<PointToPlaneCost, 1, 3, 1>(cost),
                               loss, normal, d);
  }
  const double up[3] = {0, -1, 0};
  prior_ = new PlanePriorCost(up, 1.0, 1.0, 1.0);
  problem_->AddResidualBlock(new ceres::AutoDiffCostFunction<PlanePriorCost, 4, 3, 1>(prior_),
                             nullptr, normal, d);
  ClearPrior();
  problem_->SetManifold(normal, new ceres::SphereManifold<3>());
}

PlaneRefinement::~PlaneRefinement() = default;
PlaneRefinement::PlaneRefinement(PlaneRefinement&&) noexcept = default;
PlaneRefinement& PlaneRefinement::operator=(PlaneRefinement&&) noexcept = default;

void PlaneRefinement::SetPoints(const std::vector<const Eigen::Vector3d*>& points,
                                const std::vector<double>& sigmas_m) {
  if (points.size() > points_.size() || sigmas_m.size() != points.size()) {
    throw std::invalid_argument("PlaneRefinement::SetPoints: " + std::to_string(points.size()) +
                                " points, " + std::to_string(sigmas_m.size()) +
                                " sigmas, room for " + std::to_string(points_.size()));
  }
  for (size_t i = 0; i < points_.size(); ++i) {
    PointToPlaneCost& cost = *points_[i];
    if (i < points.size()) {
      cost.x = points[i]->x();
      cost.y = points[i]->y();
      cost.z = points[i]->z();
      cost.inv_sigma = 1.0 / sigmas_m[i];
    } else {
      cost.x = cost.y = cost.z = 0.0;
      cost.inv_sigma = 0.0;  // residual and gradient 0: the block adds nothing
    }
  }
}

void PlaneRefinement::SetPrior(const GroundPlane& prior, double sigma_normal, double sigma_d_m) {
  prior_->nx = prior.normal.x();
  prior_->ny = prior.normal.y();
  prior_->nz = prior.normal.z();
  prior_->d0 = prior.d;
  prior_->inv_sigma_n = 1.0 / sigma_normal;
  prior_->inv_sigma_d = 1.0 / sigma_d_m;
}

void PlaneRefinement::ClearPrior() {
  prior_->inv_sigma_n = 0.0;
  prior_->inv_sigma_d = 0.0;
}

int PlaneRefinement::Solve(int max_iterations, Eigen::Vector3d* normal, double* d) {
  double* n = parameters_.get();
  n[0] = normal->x();
  n[1] = normal->y();
  n[2] = normal->z();
  n[3] = *d;
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 4 parameters: tiny normal equations
  solver.max_num_iterations = max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem_.get(), &summary);
  *normal = Eigen::Vector3d(n[0], n[1], n[2]);
  *d = n[3];
  return static_cast<int>(summary.iterations.size());
}

}  // namespace stereoped::groundplane
