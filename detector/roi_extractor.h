#pragma once
// Regions of interest from the object points: a depth-compensated 2D histogram on the ground
// plane, smoothed and thresholded, its connected components gated on head height and
// distance, and each component's image box back-projected from its points with the bottom on
// the ground plane.

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "groundplane/ground_plane.h"
#include "groundplane/structure_labeler.h"
#include "stereo/rectifier.h"

namespace stereoped::detector {

struct RoiOptions {
  double cell_m = 0.05;  // histogram bin on the plane (the predecessor's 5 cm)
  double grid_half_width_m = 10.0;
  double grid_depth_m = 20.0;
  // Each point adds the fronto-parallel area of its pixel (z^2 / f^2 * stride^2), so a person
  // weighs the same at 2 m and at 12 m; the histogram is then blurred (sigma in cells).
  double blur_sigma_cells = 1.5;
  // A cell belongs to an object when its blurred area exceeds this: a person's front (0.5 m x
  // 1.7 m) spread over its ~0.25 m thick footprint gives ~0.02 m^2 per 5 cm cell.
  double min_cell_area_m2 = 0.002;
  int min_component_cells = 10;
  // Gates: the highest point (98th percentile) between these heights above the ground, and the
  // component within max_distance_m (stereo depth beyond that is too coarse for a template).
  double min_top_height_m = 1.0;
  double max_top_height_m = 2.3;
  double max_distance_m = 15.0;
  double width_growth = 0.2;  // the box is widened by this fraction (arms, noise)

  void Check() const;
};

struct Roi {
  cv::Rect2d box;            // rectified left image px; bottom on the ground plane
  Eigen::Vector2d ground_xz; // ground coordinates of the component's centre, m
  double top_height_m = 0;
  double median_depth_m = 0;
  int point_count = 0;
};

struct RoiInput {
  const std::vector<groundplane::ObjectPoint>* object_points = nullptr;
  groundplane::GroundPlane plane;
  stereo::RectifiedGeometry geometry;
  int point_stride_px = 1;  // the labeler's sampling stride, for the area weights
};

struct RoiResult {
  std::vector<Roi> rois;
  int components = 0;       // before the gates
  int rejected_height = 0;
  int rejected_distance = 0;
};

class RoiExtractor {
 public:
  explicit RoiExtractor(const RoiOptions& options);
  RoiResult Extract(const RoiInput& input) const;

 private:
  RoiOptions options_;
  int cells_x_ = 0, cells_z_ = 0;
};

// The image pixel (rectified) of a 3D point in the rectified left camera frame.
cv::Point2d ProjectPoint(const stereo::RectifiedGeometry& g, const Eigen::Vector3d& p);
// The 3D point on the plane at ground coordinates (x, z).
Eigen::Vector3d PointOnPlane(const groundplane::GroundPlane& plane, const Eigen::Vector2d& xz);

}  // namespace stereoped::detector
