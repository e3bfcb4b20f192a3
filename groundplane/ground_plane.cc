#include "groundplane/ground_plane.h"

#include <algorithm>
#include <cmath>

namespace stereoped::groundplane {
namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}

double GroundPlane::pitch_deg() const {
  return std::asin(std::clamp(-normal.z(), -1.0, 1.0)) * kRadToDeg;
}

double GroundPlane::roll_deg() const { return std::atan2(normal.x(), -normal.y()) * kRadToDeg; }

double GroundPlane::AngleToDeg(const GroundPlane& other) const {
  return std::acos(std::clamp(normal.dot(other.normal), -1.0, 1.0)) * kRadToDeg;
}

void GroundPlane::Axes(Eigen::Vector3d* ex, Eigen::Vector3d* ez) const {
  *ex = (Eigen::Vector3d::UnitX() - normal.x() * normal).normalized();
  *ez = normal.cross(*ex);
}

Eigen::Vector2d GroundPlane::GroundCoordinates(const Eigen::Vector3d& point) const {
  Eigen::Vector3d ex, ez;
  Axes(&ex, &ez);
  return Eigen::Vector2d(ex.dot(point), ez.dot(point));
}

Eigen::Vector3d GroundPlane::PointAt(const Eigen::Vector2d& xz) const {
  Eigen::Vector3d ex, ez;
  Axes(&ex, &ez);
  return -d * normal + xz.x() * ex + xz.y() * ez;
}

GroundPlane GroundPlane::FromHeightPitchRoll(double height_m, double pitch_deg, double roll_deg) {
  const double p = pitch_deg / kRadToDeg, r = roll_deg / kRadToDeg;
  GroundPlane plane;
  plane.normal =
      Eigen::Vector3d(std::sin(r) * std::cos(p), -std::cos(r) * std::cos(p), -std::sin(p));
  plane.d = height_m;
  return plane;
}

GroundPlane GroundPlane::FromNormalAndHeight(const Eigen::Vector3d& normal, double height_m) {
  GroundPlane plane;
  plane.normal = normal.normalized();
  if (plane.normal.y() > 0) plane.normal = -plane.normal;
  plane.d = height_m;
  return plane;
}

}  // namespace stereoped::groundplane
