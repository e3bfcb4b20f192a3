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
  // Each rectangle's plane once, not per pixel (the per-pixel version took 2 minutes of the
  // sanitizer suite).
  struct Wall {
    Eigen::Vector3d a, m, dir;
    double length, bottom_m, top_m;
  };
  std::vector<Wall> walls;
  for (const VerticalRect& w : s.verticals) {
    const Eigen::Vector3d a = g.ToCamera(w.x1, 0, w.z1), b = g.ToCamera(w.x2, 0, w.z2);
    walls.push_back({a, (b - a).cross(g.up).normalized(), (b - a).normalized(), (b - a).norm(),
                     w.bottom_m, w.top_m});
  }
  for (int v = 0; v < s.size.height; ++v) {
    for (int u = 0; u < s.size.width; ++u) {
      const Eigen::Vector3d ray((u - s.cx) / s.f_px, (v - s.cy) / s.f_px, 1.0);
      double best = std::numeric_limits<double>::infinity();
      bool ground = false;
      const double nr = s.plane.normal.dot(ray);
      if (nr < 0) {
        best = -s.plane.d / nr;
        ground = true;
      }
      for (const Wall& w : walls) {
        // Plane through the segment, perpendicular to the ground.
        const double denom = w.m.dot(ray);
        if (std::abs(denom) < 1e-9) continue;
        const double t = w.m.dot(w.a) / denom;
        if (t <= 0 || t >= best) continue;
        const Eigen::Vector3d p = t * ray;
        const double along = (p - w.a).dot(w.dir);
        const double h = s.plane.HeightOf(p);
        if (along < 0 || along > w.length || h < w.bottom_m || h > w.top_m) continue;
        best = t;
        ground = false;
      }
      for (const HorizontalPlate& pl : s.plates) {
        const double t = (pl.height_m - s.plane.d) / nr;
        if (!(t > 0) || t >= best) continue;
        const Eigen::Vector3d p = t * ray - g.foot;
        const double x = p.dot(g.ex), z = p.dot(g.ez);
        if (x < std::min(pl.x1, pl.x2) || x > std::max(pl.x1, pl.x2) ||
            z < std::min(pl.z1, pl.z2) || z > std::max(pl.z1, pl.z2))
          continue;
        best = t;
        ground = false;
      }
      if (!std::isfinite(best) || best * ray.z() > s.max_range_m) continue;
      Eigen::Vector3d p = best * ray;
      if (s.outlier_fraction > 0 && rng.uniform(0.0, 1.0) < s.outlier_fraction) {
        p = rng.uniform(1.0, s.max_range_m) * ray;
        ground = false;
      } else {
        const double z = p.z();
        p *= (z + rng.gaussian(s.depth_noise_per_m2 * z * z)) / z;
      }
      cloud.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
      if (truth_is_ground && ground) truth_is_ground->at<uchar>(v, u) = 1;
    }
  }
  return cloud;
}

}  // namespace stereoped::testing
