#include "eval/disparity_metrics.h"

#include <cmath>
#include <stdexcept>

namespace stereoped::eval {
namespace {

void CheckPair(const cv::Mat& estimate_px, const cv::Mat& ground_truth_px) {
  if (estimate_px.type() != CV_32F || ground_truth_px.type() != CV_32F ||
      estimate_px.size() != ground_truth_px.size()) {
    throw std::invalid_argument(
        "disparity metrics: estimate and ground truth must be CV_32F of "
        "one size");
  }
}

// KITTI devkit's error colour map: |error| / 3 px upper bounds and their RGB colours.
struct ErrorColour {
  float upper;
  unsigned char r, g, b;
};
constexpr ErrorColour kErrorColours[] = {
    {0.0625f, 49, 54, 149}, {0.125f, 69, 117, 180}, {0.25f, 116, 173, 209}, {0.5f, 171, 217, 233},
    {1.0f, 224, 243, 248},  {2.0f, 254, 224, 144},  {4.0f, 253, 174, 97},   {8.0f, 244, 109, 67},
    {16.0f, 215, 48, 39},   {1e30f, 165, 0, 38},
};

}  // namespace

DisparityErrorCounts& DisparityErrorCounts::operator+=(const DisparityErrorCounts& other) {
  ground_truth_pixels += other.ground_truth_pixels;
  estimated_pixels += other.estimated_pixels;
  for (size_t i = 0; i < bad_estimated.size(); ++i) bad_estimated[i] += other.bad_estimated[i];
  end_point_error_sum_px += other.end_point_error_sum_px;
  return *this;
}

DisparityMetrics MetricsFromCounts(const DisparityErrorCounts& counts) {
  DisparityMetrics m;
  m.counts = counts;
  const double gt = static_cast<double>(counts.ground_truth_pixels);
  const double est = static_cast<double>(counts.estimated_pixels);
  const double missing = gt - est;
  for (size_t i = 0; i < kBadThresholdsPx.size(); ++i) {
    m.bad_all[i] = gt > 0 ? (counts.bad_estimated[i] + missing) / gt : 0.0;
    m.bad_estimated[i] = est > 0 ? counts.bad_estimated[i] / est : 0.0;
  }
  m.density = gt > 0 ? est / gt : 0.0;
  m.mean_epe_px = est > 0 ? counts.end_point_error_sum_px / est : 0.0;
  return m;
}

DisparityMetrics CompareDisparity(const cv::Mat& estimate_px, const cv::Mat& ground_truth_px) {
  CheckPair(estimate_px, ground_truth_px);
  DisparityErrorCounts c;
  for (int v = 0; v < ground_truth_px.rows; ++v) {
    const float* g = ground_truth_px.ptr<float>(v);
    const float* e = estimate_px.ptr<float>(v);
    for (int u = 0; u < ground_truth_px.cols; ++u) {
      if (!(g[u] > 0.0f)) continue;
      ++c.ground_truth_pixels;
      if (!(e[u] > 0.0f)) continue;
      ++c.estimated_pixels;
      const double error = std::abs(static_cast<double>(e[u]) - g[u]);
      c.end_point_error_sum_px += error;
      for (size_t i = 0; i < kBadThresholdsPx.size(); ++i) {
        c.bad_estimated[i] += error > kBadThresholdsPx[i];
      }
    }
  }
  return MetricsFromCounts(c);
}

cv::Mat DisparityErrorImage(const cv::Mat& estimate_px, const cv::Mat& ground_truth_px) {
  CheckPair(estimate_px, ground_truth_px);
  cv::Mat image(ground_truth_px.size(), CV_8UC3);
  for (int v = 0; v < image.rows; ++v) {
    const float* g = ground_truth_px.ptr<float>(v);
    const float* e = estimate_px.ptr<float>(v);
    cv::Vec3b* out = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < image.cols; ++u) {
      if (!(g[u] > 0.0f)) {
        out[u] = e[u] > 0.0f ? cv::Vec3b(48, 48, 48) : cv::Vec3b(0, 0, 0);
      } else if (!(e[u] > 0.0f)) {
        out[u] = cv::Vec3b(255, 255, 255);
      } else {
        const float relative = std::abs(e[u] - g[u]) / 3.0f;
        const ErrorColour* c = kErrorColours;
        while (relative >= c->upper) ++c;
        out[u] = cv::Vec3b(c->b, c->g, c->r);
      }
    }
  }
  return image;
}

}  // namespace stereoped::eval
