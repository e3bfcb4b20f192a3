#include "groundplane/plane_refinement_residuals.h"

#include <Eigen/Geometry>
#include <cmath>

namespace stereoped::groundplane {

PlaneRefinementResiduals::PlaneRefinementResiduals(int max_points)
    : x(max_points, 0.0), y(max_points, 0.0), z(max_points, 0.0), inv_sigma(max_points, 0.0) {}

void PlaneRefinementResiduals::SetChart(const Eigen::Vector3d& start_normal) {
  n0 = start_normal.normalized();
  // The tangents from the axis least aligned with n0: well conditioned for any normal.
  Eigen::Index axis = 0;
  n0.cwiseAbs().minCoeff(&axis);
  t1 = n0.cross(Eigen::Vector3d::Unit(axis)).normalized();
  t2 = n0.cross(t1);
}

Eigen::Vector3d PlaneRefinementResiduals::Normal(double a, double b) const {
  return (n0 + a * t1 + b * t2).normalized();
}

bool PlaneRefinementResiduals::operator()(const double* parameters, double* residuals,
                                          double* jacobian) const {
  const Eigen::Vector3d m = n0 + parameters[0] * t1 + parameters[1] * t2;
  const double length = m.norm();
  const Eigen::Vector3d n = m / length;
  const double d = parameters[2];
  // dn/da and dn/db: the tangent's part across n, over |m|.
  const Eigen::Vector3d dn_da = (t1 - n * n.dot(t1)) / length;
  const Eigen::Vector3d dn_db = (t2 - n * n.dot(t2)) / length;
  const int points = static_cast<int>(x.size());
  const int rows = NumResiduals();
  for (int i = 0; i < points; ++i) {
    const double w = inv_sigma[i];
    const double s = (n.x() * x[i] + n.y() * y[i] + n.z() * z[i] + d) * w;
    // f = s g with g = sqrt(log(1 + s^2) / s^2) (-> 1 as s -> 0), f' = 1 / ((1 + s^2) g).
    const double q = s * s;
    const double g = q > 1e-12 ? std::sqrt(std::log1p(q) / q) : 1.0 - 0.25 * q;
    residuals[i] = s * g;
    if (jacobian != nullptr) {
      const double ds = w / ((1.0 + q) * g);
      jacobian[i] = ds * (dn_da.x() * x[i] + dn_da.y() * y[i] + dn_da.z() * z[i]);
      jacobian[rows + i] = ds * (dn_db.x() * x[i] + dn_db.y() * y[i] + dn_db.z() * z[i]);
      jacobian[2 * rows + i] = ds;
    }
  }
  for (int k = 0; k < 3; ++k) {
    residuals[points + k] = (n[k] - prior_normal[k]) * prior_inv_sigma_n;
    if (jacobian != nullptr) {
      jacobian[points + k] = dn_da[k] * prior_inv_sigma_n;
      jacobian[rows + points + k] = dn_db[k] * prior_inv_sigma_n;
      jacobian[2 * rows + points + k] = 0.0;
    }
  }
  residuals[points + 3] = (d - prior_d) * prior_inv_sigma_d;
  if (jacobian != nullptr) {
    jacobian[points + 3] = 0.0;
    jacobian[rows + points + 3] = 0.0;
    jacobian[2 * rows + points + 3] = prior_inv_sigma_d;
  }
  return true;
}

}  // namespace stereoped::groundplane
