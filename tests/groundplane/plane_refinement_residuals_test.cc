// The refinement's rows and their analytic Jacobian, against central differences and against
// the cost they stand for.

#include "groundplane/plane_refinement_residuals.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace stereoped::groundplane {
namespace {

PlaneRefinementResiduals RandomProblem(int points, unsigned seed, bool prior) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-5, 5), y(0.5, 2.5), z(1.5, 20), sigma(0.02, 0.4);
  PlaneRefinementResiduals r(points + 2);  // two unused rows too
  for (int i = 0; i < points; ++i) {
    r.x[i] = x(rng);
    r.y[i] = y(rng);
    r.z[i] = z(rng);
    r.inv_sigma[i] = 1.0 / sigma(rng);
  }
  if (prior) {
    r.prior_normal = Eigen::Vector3d(0.05, -1, 0.1).normalized();
    r.prior_d = 1.3;
    r.prior_inv_sigma_n = 1.0 / 0.02;
    r.prior_inv_sigma_d = 1.0 / 0.05;
  }
  // A normal 8 degrees off the vertical, as a helmet's.
  r.SetChart(Eigen::AngleAxisd(0.14, Eigen::Vector3d(1, 0, 0.3).normalized()) *
             Eigen::Vector3d(0, -1, 0));
  return r;
}

TEST(PlaneRefinementResiduals, JacobianMatchesCentralDifferences) {
  for (const bool prior : {false, true}) {
    const PlaneRefinementResiduals r = RandomProblem(50, prior ? 2 : 1, prior);
    const int rows = r.NumResiduals();
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 1.2), Eigen::Vector3d(0.03, -0.05, 1.5),
                                     Eigen::Vector3d(-0.2, 0.1, 0.9)}) {
      std::vector<double> f(rows), jacobian(rows * 3), plus(rows), minus(rows);
      ASSERT_TRUE(r(x.data(), f.data(), jacobian.data()));
      for (int j = 0; j < 3; ++j) {
        const double h = 1e-6;
        Eigen::Vector3d xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        r(xp.data(), plus.data(), nullptr);
        r(xm.data(), minus.data(), nullptr);
        for (int i = 0; i < rows; ++i) {
          const double numeric = (plus[i] - minus[i]) / (2 * h);
          EXPECT_NEAR(jacobian[j * rows + i], numeric, 1e-6 * (1 + std::abs(numeric)))
              << "row " << i << " parameter " << j << " prior " << prior;
        }
      }
    }
  }
}

TEST(PlaneRefinementResiduals, PointRowsCarryTheCauchyCostOfTheWhitenedDistance) {
  PlaneRefinementResiduals r = RandomProblem(30, 3, false);
  const Eigen::Vector3d x(0.02, 0.01, 1.1);
  std::vector<double> f(r.NumResiduals());
  r(x.data(), f.data(), nullptr);
  const Eigen::Vector3d n = r.Normal(x[0], x[1]);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  for (int i = 0; i < 30; ++i) {
    const double s = (n.dot(Eigen::Vector3d(r.x[i], r.y[i], r.z[i])) + x[2]) * r.inv_sigma[i];
    // ceres::CauchyLoss(1): rho(s^2) = log(1 + s^2), the residual keeps the distance's sign.
    EXPECT_NEAR(f[i] * f[i], std::log1p(s * s), 1e-12 * (1 + s * s)) << i;
    EXPECT_EQ(f[i] > 0, s > 0) << i;
  }
  // The unused rows and the cleared prior are zero.
  for (int i = 30; i < r.NumResiduals(); ++i) EXPECT_EQ(f[i], 0.0) << i;
  // Near zero distance the row is the distance itself (no 0/0).
  r.x[0] = r.y[0] = r.z[0] = 0.0;
  r.inv_sigma[0] = 1.0;
  std::vector<double> jacobian(r.NumResiduals() * 3);
  const Eigen::Vector3d on_plane(0.0, 0.0, 1e-9);
  r(on_plane.data(), f.data(), jacobian.data());
  EXPECT_NEAR(f[0], 1e-9, 1e-20);
  EXPECT_NEAR(jacobian[2 * r.NumResiduals()], 1.0, 1e-12);
}

}  // namespace
}  // namespace stereoped::groundplane
