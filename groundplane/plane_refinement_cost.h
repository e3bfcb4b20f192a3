#pragma once
// Ceres cost functors of the ground-plane refinement. The plane is (n, d) with n on the unit
// sphere (ceres::SphereManifold<3>) and height(X) = n.X + d.

#include <ceres/ceres.h>

namespace stereoped::groundplane {

// Signed distance of one ground point to the plane in units of the point noise sigma_m, so
// that point residuals and the prior's are on one (whitened) scale.
struct PointToPlaneCost {
  PointToPlaneCost(const double* point, double sigma_m)
      : x(point[0]), y(point[1]), z(point[2]), inv_sigma(1.0 / sigma_m) {}

  template <typename T>
  bool operator()(const T* normal, const T* d, T* residual) const {
    residual[0] = (normal[0] * T(x) + normal[1] * T(y) + normal[2] * T(z) + d[0]) * T(inv_sigma);
    return true;
  }

  static ceres::CostFunction* Create(const double* point, double sigma_m) {
    return new ceres::AutoDiffCostFunction<PointToPlaneCost, 1, 3, 1>(
        new PointToPlaneCost(point, sigma_m));
  }

  double x, y, z, inv_sigma;
};

// Ties the plane to the previous frame's: a helmet moves smoothly, so a plane that jumps is
// more likely a fit to the wrong surface. Residuals are the normal difference scaled by
// 1/sigma_normal and the offset difference by 1/sigma_d.
struct PlanePriorCost {
  PlanePriorCost(const double* prior_normal, double prior_d, double sigma_normal, double sigma_d)
      : nx(prior_normal[0]),
        ny(prior_normal[1]),
        nz(prior_normal[2]),
        d0(prior_d),
        inv_sigma_n(1.0 / sigma_normal),
        inv_sigma_d(1.0 / sigma_d) {}

  template <typename T>
  bool operator()(const T* normal, const T* d, T* residual) const {
    residual[0] = (normal[0] - T(nx)) * T(inv_sigma_n);
    residual[1] = (normal[1] - T(ny)) * T(inv_sigma_n);
    residual[2] = (normal[2] - T(nz)) * T(inv_sigma_n);
    residual[3] = (d[0] - T(d0)) * T(inv_sigma_d);
    return true;
  }

  static ceres::CostFunction* Create(const double* prior_normal, double prior_d,
                                     double sigma_normal, double sigma_d) {
    return new ceres::AutoDiffCostFunction<PlanePriorCost, 4, 3, 1>(
        new PlanePriorCost(prior_normal, prior_d, sigma_normal, sigma_d));
  }

  double nx, ny, nz, d0, inv_sigma_n, inv_sigma_d;
};

}  // namespace stereoped::groundplane
