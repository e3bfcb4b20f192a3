#pragma once
// The ground plane in the rectified left camera frame (x right, y down, z forward, metres):
// unit normal n pointing up (n ~ (0,-1,0)) and offset d, so height(X) = n.X + d and d is the
// camera's height above the ground.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace stereoped::groundplane {

struct GroundPlane {
  Eigen::Vector3d normal = Eigen::Vector3d(0, -1, 0);
  double d = 1.0;

  double HeightOf(const Eigen::Vector3d& point) const { return normal.dot(point) + d; }
  double camera_height_m() const { return d; }
  // Camera pitch in degrees, > 0 when the camera looks down (the normal leans towards -z).
  double pitch_deg() const;
  // Camera roll in degrees, > 0 when the ground's up direction leans towards +x in the image.
  double roll_deg() const;
  // Angle between this plane's normal and another's, degrees.
  double AngleToDeg(const GroundPlane& other) const;
  // Coordinates of the point's foot on the plane, metres: x along the camera's x axis
  // projected onto the plane, z along its forward axis (so a point ahead has z > 0).
  Eigen::Vector2d GroundCoordinates(const Eigen::Vector3d& point) const;
  // The plane's own axes, the one definition GroundCoordinates and every ground grid use: x is
  // the camera's x projected onto the plane, z = normal x x (ahead).
  void Axes(Eigen::Vector3d* ex, Eigen::Vector3d* ez) const;
  // The point of the plane at GroundCoordinates xz (its inverse on the plane).
  Eigen::Vector3d PointAt(const Eigen::Vector2d& xz) const;
  bool IsFinite() const { return normal.allFinite() && std::isfinite(d); }

  // The inverse of pitch_deg/roll_deg/camera_height_m.
  static GroundPlane FromHeightPitchRoll(double height_m, double pitch_deg, double roll_deg);
  // `normal` need not be unit; it is normalised and flipped to point up (y < 0).
  static GroundPlane FromNormalAndHeight(const Eigen::Vector3d& normal, double height_m);
};

}  // namespace stereoped::groundplane
