// The refinement is sized once and refilled per frame: the points it holds beyond a frame's
// count, and a cleared prior, must leave the answer as a refinement sized for that frame alone
// would give it. Not bit for bit: the zero rows change how Eigen blocks the normal equations'
// sums, so they round differently (the last of 16 digits). And its plane is the one a
// ceres::Problem with the same costs, sphere manifold and Cauchy loss finds.

#include "groundplane/plane_refinement.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace stereoped::groundplane {
namespace {

// Points on the plane y = 1.2 (camera 1.2 m above flat ground), with 2 cm noise and a few
// outliers 0.5 m above it, 2-12 m ahead.
std::vector<Eigen::Vector3d> GroundPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-4, 4), z(2, 12);
  std::normal_distribution<double> noise(0, 0.02);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double up = i % 10 == 0 ? -0.5 : noise(rng);
    points.emplace_back(x(rng), 1.2 + up, z(rng));
  }
  return points;
}

struct Fit {
  Eigen::Vector3d normal;
  double d;
  int iterations;
};

Fit Refine(PlaneRefinement* r, const std::vector<Eigen::Vector3d>& points,
           const GroundPlane* prior) {
  std::vector<const Eigen::Vector3d*> ptrs;
  std::vector<double> sigmas;
  for (const Eigen::Vector3d& p : points) {
    ptrs.push_back(&p);
    sigmas.push_back(0.05 + 0.001 * p.z() * p.z());
  }
  r->SetPoints(ptrs, sigmas);
  if (prior) {
    r->SetPrior(*prior, 0.02, 0.05);
  } else {
    r->ClearPrior();
  }
  // Start 3 degrees and 10 cm off.
  Fit fit{Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, -1, 0), 1.1, 0};
  fit.iterations = r->Solve(20, &fit.normal, &fit.d);
  return fit;
}

TEST(PlaneRefinement, ARefilledProblemAnswersAsAFreshOne) {
  const std::vector<Eigen::Vector3d> many = GroundPoints(300, 1), few = GroundPoints(120, 2);
  const GroundPlane tilted = GroundPlane::FromHeightPitchRoll(1.25, 2.0, 0.0);
  PlaneRefinement reused(300);
  Refine(&reused, many, &tilted);  // a frame with more points and a prior
  const Fit again = Refine(&reused, few, nullptr);
  PlaneRefinement fresh(120);
  const Fit alone = Refine(&fresh, few, nullptr);
  EXPECT_LT((again.normal - alone.normal).norm(), 1e-12);
  EXPECT_NEAR(again.d, alone.d, 1e-12);
  EXPECT_EQ(again.iterations, alone.iterations);
  // And the fit is the ground: the outliers are down-weighted by the Cauchy loss.
  EXPECT_NEAR(alone.d / alone.normal.norm(), 1.2, 0.01);
  EXPECT_LT(std::acos(std::min(1.0, -alone.normal.normalized().y())), 0.3 * M_PI / 180);
}

// The reference: the problem as a ceres::Problem, autodiff costs, solved to convergence.
struct PointCost {
  template <typename T>
  bool operator()(const T* n, const T* d, T* residual) const {
    residual[0] = (n[0] * T(p.x()) + n[1] * T(p.y()) + n[2] * T(p.z()) + d[0]) * T(inv_sigma);
    return true;
  }
  Eigen::Vector3d p;
  double inv_sigma;
};

struct PriorCost {
  template <typename T>
  bool operator()(const T* n, const T* d, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = (n[k] - T(prior.normal[k])) * T(inv_sigma_n);
    residual[3] = (d[0] - T(prior.d)) * T(inv_sigma_d);
    return true;
  }
  GroundPlane prior;
  double inv_sigma_n, inv_sigma_d;
};

Fit CeresProblemFit(const std::vector<Eigen::Vector3d>& points, const GroundPlane* prior) {
  const Eigen::Vector3d start =
      Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, -1, 0);
  double n[3] = {start.x(), start.y(), start.z()};
  double d = 1.1;
  ceres::Problem problem;
  ceres::LossFunction* loss = new ceres::CauchyLoss(1.0);
  for (const Eigen::Vector3d& p : points) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointCost, 1, 3, 1>(
                                 new PointCost{p, 1.0 / (0.05 + 0.001 * p.z() * p.z())}),
                             loss, n, &d);
  }
  if (prior != nullptr) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 4, 3, 1>(
                                 new PriorCost{*prior, 1.0 / 0.02, 1.0 / 0.05}),
                             nullptr, n, &d);
  }
  problem.SetManifold(n, new ceres::SphereManifold<3>());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return {Eigen::Vector3d(n[0], n[1], n[2]), d, static_cast<int>(summary.iterations.size())};
}

TEST(PlaneRefinement, FindsThePlaneOfACeresProblemWithTheSameCostsAndLoss) {
  const GroundPlane tilted = GroundPlane::FromHeightPitchRoll(1.25, 2.0, 0.0);
  for (const GroundPlane* prior : {static_cast<const GroundPlane*>(nullptr), &tilted}) {
    const std::vector<Eigen::Vector3d> points = GroundPoints(500, 5);
    PlaneRefinement r(600);
    const Fit tiny = Refine(&r, points, prior);
    const Fit reference = CeresProblemFit(points, prior);
    // TinySolver stops when a step changes the cost by less than 5e-7, the reference far later:
    // within a micrometre and a microradian.
    EXPECT_NEAR(tiny.normal.norm(), 1.0, 1e-12);
    EXPECT_LT((tiny.normal - reference.normal.normalized()).norm(), 1e-6) << (prior != nullptr);
    EXPECT_NEAR(tiny.d, reference.d, 1e-6) << (prior != nullptr);
    EXPECT_GE(tiny.iterations, 1);
    EXPECT_LE(tiny.iterations, 20);
  }
}

TEST(PlaneRefinement, ThePriorPullsAndTooManyPointsAreRejected) {
  const std::vector<Eigen::Vector3d> points = GroundPoints(40, 3);
  const GroundPlane high = GroundPlane::FromHeightPitchRoll(1.6, 0.0, 0.0);
  PlaneRefinement r(40);
  const Fit free_fit = Refine(&r, points, nullptr);
  const Fit pulled = Refine(&r, points, &high);
  EXPECT_GT(pulled.d, free_fit.d + 0.01) << "pulled towards the 1.6 m prior";
  EXPECT_THROW(Refine(&r, GroundPoints(41, 4), nullptr), std::invalid_argument);
  EXPECT_THROW(PlaneRefinement(0), std::invalid_argument);
  Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  double d = 1.0;
  EXPECT_THROW(r.Solve(5, &zero, &d), std::invalid_argument) << "no plane to start from";
}

}  // namespace
}  // namespace stereoped::groundplane
