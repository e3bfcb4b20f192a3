#include "detector/roi_extractor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace stereoped::detector {

void RoiOptions::Check() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("RoiOptions::" + what); };
  if (!(cell_m > 0)) fail("cell_m. Violated constraint: > 0");
  if (!(grid_half_width_m > 0 && grid_depth_m > 0)) fail("grid_depth_m. Violated constraint: > 0");
  if ((2 * grid_half_width_m / cell_m) * (grid_depth_m / cell_m) > 4e7) fail("cell_m. Violated constraint: at most 4e7 cells");
  if (!(blur_sigma_cells >= 0)) fail("blur_sigma_cells. Violated constraint: >= 0");
  if (!(min_cell_area_m2 > 0)) fail("min_cell_area_m2. Violated constraint: > 0");
  if (min_component_cells < 1) fail("min_component_cells. Violated constraint: >= 1");
  if (!(min_top_height_m >= 0 && max_top_height_m > min_top_height_m)) fail("max_top_height_m. Violated constraint: > min_top_height_m >= 0");
  if (!(max_distance_m > 0)) fail("max_distance_m. Violated constraint: > 0");
  if (!(width_growth >= 0)) fail("width_growth. Violated constraint: >= 0");
}

cv::Point2d ProjectPoint(const stereo::RectifiedGeometry& g, const Eigen::Vector3d& p) {
  return cv::Point2d(g.f_px * p.x() / p.z() + g.cx_px, g.f_px * p.y() / p.z() + g.cy_px);
}

Eigen::Vector3d PointOnPlane(const groundplane::GroundPlane& plane, const Eigen::Vector2d& xz) {
  const Eigen::Vector3d ex = (Eigen::Vector3d::UnitX() - plane.normal.x() * plane.normal).normalized();
  const Eigen::Vector3d ez = plane.normal.cross(ex);
  return -plane.d * plane.normal + xz.x() * ex + xz.y() * ez;
}

RoiExtractor::RoiExtractor(const RoiOptions& options) : options_(options) {
  options_.Check();
  cells_x_ = static_cast<int>(std::ceil(2 * options_.grid_half_width_m / options_.cell_m));
  cells_z_ = static_cast<int>(std::ceil(options_.grid_depth_m / options_.cell_m));
}

RoiResult RoiExtractor::Extract(const RoiInput& input) const {
  RoiResult result;
  if (!input.object_points || input.object_points->empty()) return result;
  const std::vector<groundplane::ObjectPoint>& points = *input.object_points;
  const double f = input.geometry.f_px;
  const float area_scale = static_cast<float>(input.point_stride_px * input.point_stride_px / (f * f));
  const float inv_cell = static_cast<float>(1.0 / options_.cell_m);
  const float x0 = static_cast<float>(options_.grid_half_width_m);
  cv::Mat histogram = cv::Mat::zeros(cells_z_, cells_x_, CV_32F);
  std::vector<int> cell_of(points.size(), -1);
  for (size_t i = 0; i < points.size(); ++i) {
    const groundplane::ObjectPoint& p = points[i];
    const int cx = static_cast<int>(std::floor((p.ground.x() + x0) * inv_cell));
    const int cz = static_cast<int>(std::floor(p.ground.y() * inv_cell));
    if (cx < 0 || cx >= cells_x_ || cz < 0 || cz >= cells_z_) continue;
    histogram.at<float>(cz, cx) += p.point.z() * p.point.z() * area_scale;
    cell_of[i] = cz * cells_x_ + cx;
  }
  if (options_.blur_sigma_cells > 0) {
    cv::GaussianBlur(histogram, histogram, cv::Size(0, 0), options_.blur_sigma_cells);
  }
  const cv::Mat occupied = histogram > options_.min_cell_area_m2;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(occupied, labels, stats, centroids, 8, CV_32S);
  // Gather each component's points.
  std::vector<std::vector<int>> members(n);
  for (size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] < 0) continue;
    const int label = labels.at<int>(cell_of[i] / cells_x_, cell_of[i] % cells_x_);
    if (label > 0) members[label].push_back(static_cast<int>(i));
  }
  for (int c = 1; c < n; ++c) {
    if (stats.at<int>(c, cv::CC_STAT_AREA) < options_.min_component_cells || members[c].empty()) continue;
    ++result.components;
    std::vector<float> heights, depths;
    double sum_x = 0, sum_z = 0, u_min = 1e9, u_max = -1e9, v_min = 1e9;
    for (int i : members[c]) {
      const groundplane::ObjectPoint& p = points[i];
      heights.push_back(p.height_m);
      depths.push_back(p.point.z());
      sum_x += p.ground.x();
      sum_z += p.ground.y();
      u_min = std::min<double>(u_min, p.u);
      u_max = std::max<double>(u_max, p.u);
      v_min = std::min<double>(v_min, p.v);
    }
    const size_t k = heights.size();
    std::nth_element(heights.begin(), heights.begin() + (k * 98) / 100, heights.end());
    const double top = heights[(k * 98) / 100];
    std::nth_element(depths.begin(), depths.begin() + k / 2, depths.end());
    const double depth = depths[k / 2];
    if (top < options_.min_top_height_m || top > options_.max_top_height_m) {
      ++result.rejected_height;
      continue;
    }
    if (depth > options_.max_distance_m) {
      ++result.rejected_distance;
      continue;
    }
    Roi roi;
    roi.ground_xz = Eigen::Vector2d(sum_x / k, sum_z / k);
    roi.top_height_m = top;
    roi.median_depth_m = depth;
    roi.point_count = static_cast<int>(k);
    const Eigen::Vector3d foot = PointOnPlane(input.plane, roi.ground_xz);
    const double v_bottom = foot.z() > 0 ? ProjectPoint(input.geometry, foot).y : v_min;
    const double width = (u_max - u_min + input.point_stride_px) * (1.0 + options_.width_growth);
    const double u_centre = 0.5 * (u_min + u_max);
    roi.box = cv::Rect2d(u_centre - width / 2, v_min, width, std::max(1.0, v_bottom - v_min));
    result.rois.push_back(roi);
  }
  return result;
}

}  // namespace stereoped::detector
