#include "detector/roi_extractor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace stereoped::detector {

void RoiOptions::Check() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("RoiOptions::" + what); };
  if (!(cell_m > 0)) fail("cell_m. Violated constraint: > 0");
  if (!(grid_half_width_m > 0 && grid_depth_m > 0)) fail("grid_depth_m. Violated constraint: > 0");
  if ((2 * grid_half_width_m / cell_m) * (grid_depth_m / cell_m) > 4e7)
    fail("cell_m. Violated constraint: at most 4e7 cells");
  if (!(blur_sigma_cells >= 0)) fail("blur_sigma_cells. Violated constraint: >= 0");
  if (!(min_cell_area_m2 > 0)) fail("min_cell_area_m2. Violated constraint: > 0");
  if (min_component_cells < 1) fail("min_component_cells. Violated constraint: >= 1");
  if (!(min_top_height_m >= 0)) fail("min_top_height_m. Violated constraint: >= 0");
  if (!(max_distance_m > 0)) fail("max_distance_m. Violated constraint: > 0");
  if (!(width_growth >= 0)) fail("width_growth. Violated constraint: >= 0");
  if (!(extent_percentile >= 0 && extent_percentile < 0.5))
    fail("extent_percentile. Violated constraint: in [0, 0.5)");
  if (!(top_percentile >= 0 && top_percentile < 0.5))
    fail("top_percentile. Violated constraint: in [0, 0.5)");
  if (!(split_valley_ratio >= 0 && split_valley_ratio < 1))
    fail("split_valley_ratio. Violated constraint: in [0, 1)");
  if (!(min_part_width_m > 0)) fail("min_part_width_m. Violated constraint: > 0");
}

cv::Point2d ProjectPoint(const stereo::RectifiedGeometry& g, const Eigen::Vector3d& p) {
  return cv::Point2d(g.f_px * p.x() / p.z() + g.cx_px, g.f_px * p.y() / p.z() + g.cy_px);
}

RoiExtractor::RoiExtractor(const RoiOptions& options) : options_(options) {
  options_.Check();
  cells_x_ = static_cast<int>(std::ceil(2 * options_.grid_half_width_m / options_.cell_m));
  cells_z_ = static_cast<int>(std::ceil(options_.grid_depth_m / options_.cell_m));
}

namespace {

// Splits `part` (indices into the points) at the deepest valley of its lateral mass profile,
// recursively, into `out`.
void SplitLaterally(const std::vector<groundplane::ObjectPoint>& points, std::vector<int> part,
                    const RoiOptions& o, int depth, std::vector<std::vector<int>>* out) {
  if (o.split_valley_ratio <= 0 || depth >= 3 || part.size() < 8) {
    out->push_back(std::move(part));
    return;
  }
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (int i : part) {
    lo = std::min(lo, points[i].ground.x());
    hi = std::max(hi, points[i].ground.x());
  }
  const double bin = o.cell_m;
  const int bins = static_cast<int>((hi - lo) / bin) + 1;
  if (bins < 5) {
    out->push_back(std::move(part));
    return;
  }
  std::vector<double> mass(bins, 0.0);
  for (int i : part) {
    const float z = points[i].point.z();
    mass[static_cast<int>((points[i].ground.x() - lo) / bin)] += z * z;
  }
  std::vector<double> smooth(bins);
  for (int b = 0; b < bins; ++b) {
    smooth[b] = (2 * mass[b] + (b > 0 ? mass[b - 1] : 0) + (b + 1 < bins ? mass[b + 1] : 0)) / 4;
  }
  // Running peaks from both sides.
  std::vector<double> left(bins), right(bins);
  for (int b = 0; b < bins; ++b) left[b] = std::max(smooth[b], b > 0 ? left[b - 1] : 0.0);
  for (int b = bins - 1; b >= 0; --b)
    right[b] = std::max(smooth[b], b + 1 < bins ? right[b + 1] : 0.0);
  const int min_bins = std::max(1, static_cast<int>(std::ceil(o.min_part_width_m / bin)));
  int best = -1;
  double best_ratio = o.split_valley_ratio;
  for (int b = min_bins; b < bins - min_bins; ++b) {
    const double peak = std::min(left[b - 1], right[b + 1]);
    if (peak <= 0) continue;
    const double ratio = smooth[b] / peak;
    if (ratio < best_ratio) {
      best_ratio = ratio;
      best = b;
    }
  }
  if (best < 0) {
    out->push_back(std::move(part));
    return;
  }
  const float cut = lo + static_cast<float>((best + 0.5) * bin);
  std::vector<int> a, b;
  for (int i : part) (points[i].ground.x() < cut ? a : b).push_back(i);
  SplitLaterally(points, std::move(a), o, depth + 1, out);
  SplitLaterally(points, std::move(b), o, depth + 1, out);
}

// The q-quantile (q in [0, 1]) of `values`, reordering them; 0 for none.
float Quantile(std::vector<float>* values, double q) {
  if (values->empty()) return 0.0f;
  const size_t k = std::min(values->size() - 1, static_cast<size_t>(q * values->size()));
  std::nth_element(values->begin(), values->begin() + k, values->end());
  return (*values)[k];
}

}  // namespace

RoiResult RoiExtractor::Extract(const RoiInput& input) const {
  RoiResult result;
  if (!input.object_points || input.object_points->empty()) return result;
  const std::vector<groundplane::ObjectPoint>& points = *input.object_points;
  result.point_roi.assign(points.size(), -1);
  const double f = input.geometry.f_px;
  const float area_scale =
      static_cast<float>(input.point_stride_px * input.point_stride_px / (f * f));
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
  std::vector<std::vector<int>> parts;
  for (int c = 1; c < n; ++c) {
    if (stats.at<int>(c, cv::CC_STAT_AREA) < options_.min_component_cells || members[c].empty())
      continue;
    const size_t before = parts.size();
    SplitLaterally(points, std::move(members[c]), options_, 0, &parts);
    if (parts.size() > before + 1) ++result.splits;
  }
  const double q = options_.extent_percentile;
  std::vector<float> heights, depths, us, vs;
  for (const std::vector<int>& part : parts) {
    ++result.components;
    heights.clear();
    depths.clear();
    us.clear();
    vs.clear();
    double sum_x = 0, sum_z = 0;
    for (int i : part) {
      const groundplane::ObjectPoint& p = points[i];
      heights.push_back(p.height_m);
      depths.push_back(p.point.z());
      us.push_back(static_cast<float>(p.u));
      vs.push_back(static_cast<float>(p.v));
      sum_x += p.ground.x();
      sum_z += p.ground.y();
    }
    const size_t k = heights.size();
    const double top = Quantile(&heights, 0.98);
    const double depth = Quantile(&depths, 0.5);
    if (top < options_.min_top_height_m) {
      ++result.rejected_height;
      continue;
    }
    if (depth > options_.max_distance_m) {
      ++result.rejected_distance;
      continue;
    }
    const double u_min = Quantile(&us, q), u_max = Quantile(&us, 1.0 - q);
    const double v_min = Quantile(&vs, options_.top_percentile);
    Roi roi;
    roi.ground_xz = Eigen::Vector2d(sum_x / k, sum_z / k);
    roi.top_height_m = top;
    roi.median_depth_m = depth;
    roi.point_count = static_cast<int>(k);
    const Eigen::Vector3d foot = input.plane.PointAt(roi.ground_xz);
    const double v_bottom = foot.z() > 0 ? ProjectPoint(input.geometry, foot).y : v_min;
    const double width = (u_max - u_min + input.point_stride_px) * (1.0 + options_.width_growth);
    const double u_centre = 0.5 * (u_min + u_max);
    roi.box = cv::Rect2d(u_centre - width / 2, v_min, width, std::max(1.0, v_bottom - v_min));
    for (int i : part) result.point_roi[i] = static_cast<int>(result.rois.size());
    result.rois.push_back(roi);
  }
  return result;
}

}  // namespace stereoped::detector
