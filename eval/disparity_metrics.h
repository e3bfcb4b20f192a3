#pragma once
// Disparity accuracy against ground truth, the way stereo benchmarks count it (KITTI 2012): the
// share of ground-truth pixels whose estimate is off by more than a threshold, over all
// ground-truth pixels (a pixel left without an estimate counts as bad, so holes cost as much as
// errors) and over the estimated ones only; density; mean end-point error.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

namespace stereoped::eval {

// The thresholds reported, px: KITTI's 2, 3 (its headline) and 5.
inline constexpr std::array<double, 3> kBadThresholdsPx = {2.0, 3.0, 5.0};

// Pixel counts of one or more pairs; the rates are computed from them, so pairs pool exactly.
struct DisparityErrorCounts {
  std::int64_t ground_truth_pixels = 0;  // ground truth > 0
  std::int64_t estimated_pixels = 0;     // ground truth > 0 and estimate > 0
  // Per kBadThresholdsPx: estimated pixels with |estimate - truth| > threshold.
  std::array<std::int64_t, 3> bad_estimated = {0, 0, 0};
  double end_point_error_sum_px = 0.0;  // over estimated pixels

  DisparityErrorCounts& operator+=(const DisparityErrorCounts& other);
};

struct DisparityMetrics {
  DisparityErrorCounts counts;
  // Fractions in [0, 1] per kBadThresholdsPx. "all": bad or unestimated over ground-truth pixels;
  // "estimated": bad over estimated pixels. 0 when the denominator is 0.
  std::array<double, 3> bad_all = {0, 0, 0};
  std::array<double, 3> bad_estimated = {0, 0, 0};
  double density = 0.0;      // estimated / ground-truth pixels
  double mean_epe_px = 0.0;  // mean |estimate - truth| over estimated pixels
};

// The rates of `counts`.
DisparityMetrics MetricsFromCounts(const DisparityErrorCounts& counts);

// Compares `estimate_px` with `ground_truth_px` (both CV_32F px of one size; <= 0 = none).
// Throws std::invalid_argument when sizes or types differ.
DisparityMetrics CompareDisparity(const cv::Mat& estimate_px, const cv::Mat& ground_truth_px);

// A picture of the errors (CV_8UC3 BGR, the ground truth's size), coloured like KITTI's devkit:
// ground-truth pixels by |error| / 3 px on its blue (< 3 px) to red (>> 3 px) log scale, ground-
// truth pixels without an estimate white, pixels without ground truth the estimate's validity
// in dark (estimated) or black (no estimate).
cv::Mat DisparityErrorImage(const cv::Mat& estimate_px, const cv::Mat& ground_truth_px);

}  // namespace stereoped::eval
