#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "groundplane/plane_refinement_cost.h"

namespace stereoped::groundplane {
namespace {

// Every Jacobian of the refinement against numeric differentiation, through the sphere
// manifold the normal lives on.
void ExpectJacobiansMatchNumeric(ceres::CostFunction* cost, const double* normal, double d) {
  std::unique_ptr<ceres::CostFunction> owned(cost);
  ceres::SphereManifold<3> sphere;
  ceres::EuclideanManifold<1> line;
  std::vector<const ceres::Manifold*> manifolds = {&sphere, &line};
  ceres::NumericDiffOptions numeric;
  ceres::GradientChecker checker(owned.get(), &manifolds, numeric);
  const double* parameters[] = {normal, &d};
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
  EXPECT_LT(results.maximum_relative_error, 1e-7);
}

TEST(PlaneRefinementCost, PointToPlaneJacobian) {
  cv::RNG rng(11);
  for (int i = 0; i < 20; ++i) {
    const double point[3] = {rng.uniform(-5.0, 5.0), rng.uniform(0.5, 1.5), rng.uniform(1.0, 15.0)};
    Eigen::Vector3d n(rng.uniform(-0.2, 0.2), -1.0, rng.uniform(-0.2, 0.2));
    n.normalize();
    ExpectJacobiansMatchNumeric(PointToPlaneCost::Create(point, 0.03), n.data(),
                                rng.uniform(0.5, 2.0));
  }
}

TEST(PlaneRefinementCost, PriorJacobian) {
  cv::RNG rng(12);
  for (int i = 0; i < 20; ++i) {
    Eigen::Vector3d prior(rng.uniform(-0.1, 0.1), -1.0, rng.uniform(-0.1, 0.1));
    prior.normalize();
    Eigen::Vector3d n(rng.uniform(-0.2, 0.2), -1.0, rng.uniform(-0.2, 0.2));
    n.normalize();
    ExpectJacobiansMatchNumeric(PlanePriorCost::Create(prior.data(), 1.0, 0.02, 0.05), n.data(),
                                rng.uniform(0.5, 2.0));
  }
}

TEST(PlaneRefinementCost, ResidualIsSignedDistance) {
  const double point[3] = {0.3, 0.5, 4.0};
  const double n[3] = {0, -1, 0}, d = 1.0;
  double residual = 0;
  PointToPlaneCost cost(point, 0.25);
  cost(n, &d, &residual);
  EXPECT_DOUBLE_EQ(residual, 2.0);  // 0.5 m above a plane 1 m below the camera, in 0.25 m units
}

}  // namespace
}  // namespace stereoped::groundplane
