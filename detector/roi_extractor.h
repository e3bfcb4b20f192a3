#pragma once
// Regions of interest from the object points: a depth-compensated 2D histogram on the ground
// plane, smoothed and thresholded, its connected components split where their lateral mass
// profile has a deep valley (a person beside a pole or another person), each part gated on head
// height and distance, and its image box back-projected from robust extents of its points with
// the bottom on the ground plane.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "common/grid_components.h"
#include "common/grid_filters.h"
#include "detector/index_groups.h"
#include "groundplane/ground_plane.h"
#include "groundplane/structure_labeler.h"
#include "stereo/rectified_geometry.h"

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
  // Gates: the highest point (98th percentile) at least this high above the ground, and the
  // component within max_distance_m. There is no upper height gate here: the object points
  // stop at labeling.object_max_m, and what rises above it is labelled free space or elevated
  // structure (PipelineConfig::Check keeps this gate inside the object band).
  double min_top_height_m = 1.0;
  // 20 m: a 1.75 m person is ~45 px tall there on the ETH rig (the evaluation counts people from
  // 50 px), and the appearance proposals score people the depth templates cannot resolve. The
  // predecessor's 15 m cut people at 13-15 m whose stereo depth read slightly beyond it.
  double max_distance_m = 20.0;
  double width_growth = 0.2;  // the box is widened by this fraction (arms, noise)
  // The box's sides and top come from this lower and upper percentile of the points' image
  // columns and rows, not their extremes: one stray point would widen the box.
  double extent_percentile = 0.02;
  // The top from this one: 0, the highest point. The head is narrow and the template search
  // takes the person height from the box, so a few px lost on a 60 px person cost the match
  // (Bahnhof 1-5, depth only: 0.005 loses one 66 px person at IoU 0.45); the object band ends at
  // labeling.object_max_m, so no point lies far above a head.
  double top_percentile = 0.0;
  // A component is split at the deepest valley of its lateral mass profile (ground x, bins of
  // cell_m, area weights) when the valley holds less than this fraction of the smaller of the
  // two peaks beside it, and both parts are at least min_part_width_m wide. A person's profile
  // is one hump ~0.5 m wide; a pole beside them is a second, narrow one. 0 disables splitting.
  double split_valley_ratio = 0.35;
  double min_part_width_m = 0.15;

  void Check() const;
};

struct Roi {
  cv::Rect2d box;  // rectified left image px; bottom on the ground plane
  Eigen::Vector2d ground_xz =
      Eigen::Vector2d::Zero();  // the component's centre, ground coordinates, m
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
  // Per object point (the input's order): the index of the ROI it belongs to, -1 for none.
  std::vector<int> point_roi;
  int components = 0;  // parts after splitting, before the gates
  int splits = 0;      // components split into more than one part
  int rejected_height = 0;
  int rejected_distance = 0;
};

class RoiExtractor {
 public:
  explicit RoiExtractor(const RoiOptions& options);
  // Into `out`, reusing its vectors and the extractor's own buffers: once they have grown, a
  // frame allocates only inside OpenCV's blur and connected components. Not const: the buffers
  // are the extractor's, so one extractor serves one thread.
  void Extract(const RoiInput& input, RoiResult* out);
  RoiResult Extract(const RoiInput& input);

 private:
  // A run of scratch_.components.members (point indices): one component, or one part of it
  // after the splits.
  struct Range {
    int begin = 0, end = 0;
  };
  struct Scratch {
    cv::Mat histogram, occupied;
    common::GridComponents grid_components;  // of the occupied cells
    std::vector<int> cell_of, label_of, split;
    IndexGroups components;  // the points by component label
    std::vector<Range> parts;
    std::vector<double> mass, smooth, left, right;  // SplitLaterally's profiles
    std::vector<float> heights, depths, us, vs;
  };
  // Splits members[range] at the deepest valley of its lateral mass profile, recursively (the
  // points keep their order within each side), appending the parts to scratch_.parts.
  void SplitLaterally(const std::vector<groundplane::ObjectPoint>& points, Range range, int depth);

  RoiOptions options_;
  int cells_x_ = 0, cells_z_ = 0;
  std::optional<common::GaussianBlur32F> blur_;  // when blur_sigma_cells > 0
  Scratch scratch_;
};

// The image pixel (rectified) of a 3D point in the rectified left camera frame.
cv::Point2d ProjectPoint(const stereo::RectifiedGeometry& g, const Eigen::Vector3d& p);

}  // namespace stereoped::detector
