#pragma once
// Ray-cast organised point clouds of synthetic scenes on a known ground plane: the ground,
// vertical rectangles (walls, box faces, people) and horizontal plates (awnings), seen by a
// 640x480 pinhole camera with stereo-like depth noise and random outlier pixels.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "groundplane/ground_plane.h"

namespace stereoped::testing {

struct VerticalRect {  // in ground coordinates: a segment on the ground, extruded upwards
  double x1, z1, x2, z2, bottom_m, top_m;
};
struct HorizontalPlate {  // at height_m above the ground
  double x1, z1, x2, z2, height_m;
};

struct SyntheticScene {
  groundplane::GroundPlane plane;
  std::vector<VerticalRect> verticals;
  std::vector<HorizontalPlate> plates;
  double f_px = 500, cx = 320, cy = 240;
  cv::Size size = cv::Size(640, 480);
  double max_range_m = 30.0;
  double depth_noise_per_m2 = 0.00125;  // sigma_z = k z^2 (0.25 px disparity noise at f B = 200)
  double outlier_fraction = 0.0;        // pixels replaced by random points in the frustum
  unsigned seed = 1;
};

struct GroundFrame {
  Eigen::Vector3d foot, ex, up, ez;
  explicit GroundFrame(const groundplane::GroundPlane& p) {
    up = p.normal;
    ex = (Eigen::Vector3d::UnitX() - up.x() * up).normalized();
    ez = up.cross(ex);
    foot = -p.d * up;
  }
  Eigen::Vector3d ToCamera(double x, double h, double z) const {
    return foot + x * ex + h * up + z * ez;
  }
  // (x, h, z) of a camera-frame point.
  Eigen::Vector3d FromCamera(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - foot;
    return {q.dot(ex), q.dot(up), q.dot(ez)};
  }
};

inline cv::Mat RenderCloud(const SyntheticScene& s, cv::Mat* truth_is_ground = nullptr) {
  const GroundFrame g(s.plane);
  cv::Mat cloud(s.size, CV_32FC3, cv::Scalar(0, 0, 0));
  if (truth_is_ground) *truth_is_ground = cv::Mat::zeros(s.size, CV_8U);
  cv::RNG rng(s.seed);
  // Per rectangle and plate its constants once, and the per-pixel loop in plain doubles: the
  // Eigen expressions are not inlined under the sanitizers, where they made this fixture 85 %
  // of the estimator tests' time.
  const auto dot = [](const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  const double n[3] = {s.plane.normal.x(), s.plane.normal.y(), s.plane.normal.z()};
  const double foot[3] = {g.foot.x(), g.foot.y(), g.foot.z()};
  const double ex[3] = {g.ex.x(), g.ex.y(), g.ex.z()}, ez[3] = {g.ez.x(), g.ez.y(), g.ez.z()};
  struct Wall {
    double m[3];       // normal of the wall's plane (perpendicular to the ground)
    double m_dot_a;    // m . a, a its first corner on the ground
    double dir_dot_a;  // dir . a, dir the unit vector along the wall
    double dir[3];
    double length, bottom_m, top_m;
  };
  std::vector<Wall> walls;
  for (const VerticalRect& w : s.verticals) {
    const Eigen::Vector3d a = g.ToCamera(w.x1, 0, w.z1), b = g.ToCamera(w.x2, 0, w.z2);
    const Eigen::Vector3d m = (b - a).cross(g.up).normalized(), dir = (b - a).normalized();
    walls.push_back({{m.x(), m.y(), m.z()},
                     m.dot(a),
                     dir.dot(a),
                     {dir.x(), dir.y(), dir.z()},
                     (b - a).norm(),
                     w.bottom_m,
                     w.top_m});
  }
  const double foot_x = dot(foot, ex), foot_z = dot(foot, ez);
  for (int v = 0; v < s.size.height; ++v) {
    for (int u = 0; u < s.size.width; ++u) {
      const double ray[3] = {(u - s.cx) / s.f_px, (v - s.cy) / s.f_px, 1.0};
      double best = std::numeric_limits<double>::infinity();
      bool ground = false;
      const double nr = dot(n, ray);
      if (nr < 0) {
        best = -s.plane.d / nr;
        ground = true;
      }
      for (const Wall& w : walls) {
        // The point t * ray on the wall's plane; along the wall and its height from there.
        const double denom = dot(w.m, ray);
        if (std::abs(denom) < 1e-9) continue;
        const double t = w.m_dot_a / denom;
        if (t <= 0 || t >= best) continue;
        const double along = t * dot(w.dir, ray) - w.dir_dot_a;
        const double h = t * nr + s.plane.d;
        if (along < 0 || along > w.length || h < w.bottom_m || h > w.top_m) continue;
        best = t;
        ground = false;
      }
      for (const HorizontalPlate& pl : s.plates) {
        const double t = (pl.height_m - s.plane.d) / nr;
        if (!(t > 0) || t >= best) continue;
        const double x = t * dot(ray, ex) - foot_x, z = t * dot(ray, ez) - foot_z;
        if (x < std::min(pl.x1, pl.x2) || x > std::max(pl.x1, pl.x2) ||
            z < std::min(pl.z1, pl.z2) || z > std::max(pl.z1, pl.z2))
          continue;
        best = t;
        ground = false;
      }
      if (!std::isfinite(best) || best * ray[2] > s.max_range_m) continue;
      double scale = best;
      if (s.outlier_fraction > 0 && rng.uniform(0.0, 1.0) < s.outlier_fraction) {
        scale = rng.uniform(1.0, s.max_range_m);
        ground = false;
      } else {
        const double z = best * ray[2];
        scale *= (z + rng.gaussian(s.depth_noise_per_m2 * z * z)) / z;
      }
      cloud.at<cv::Vec3f>(v, u) =
          cv::Vec3f(static_cast<float>(scale * ray[0]), static_cast<float>(scale * ray[1]),
                    static_cast<float>(scale * ray[2]));
      if (truth_is_ground && ground) truth_is_ground->at<uchar>(v, u) = 1;
    }
  }
  return cloud;
}

}  // namespace stereoped::testing
