#include "stereo/disparity_estimator.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace stereoped::stereo {
namespace {

void Violated(const std::string& field, double value, const std::string& constraint) {
  throw std::invalid_argument("DisparityOptions::" + field + " = " + std::to_string(value) +
                              ". Violated constraint: " + constraint);
}

}  // namespace

int SgbmModeFromName(const std::string& mode) {
  if (mode == "sgbm") return cv::StereoSGBM::MODE_SGBM;
  if (mode == "hh") return cv::StereoSGBM::MODE_HH;
  if (mode == "sgbm_3way") return cv::StereoSGBM::MODE_SGBM_3WAY;
  if (mode == "hh4") return cv::StereoSGBM::MODE_HH4;
  throw std::invalid_argument("DisparityOptions::mode = '" + mode +
                              "'. Violated constraint: one of sgbm, hh, sgbm_3way, hh4");
}

void DisparityOptions::Check() const {
  SgbmModeFromName(mode);
  if (num_disparities_px < 16) Violated("num_disparities_px", num_disparities_px, ">= 16");
  if (min_disparity_px < 0) Violated("min_disparity_px", min_disparity_px, ">= 0");
  if (block_size_px < 1 || block_size_px % 2 == 0 || block_size_px > 31) {
    Violated("block_size_px", block_size_px, "odd, in [1, 31]");
  }
  if (p1 < 0) Violated("p1", p1, ">= 0");
  if (p2 < 0 || (p2 > 0 && p2 <= p1)) Violated("p2", p2, "0 (automatic) or > p1");
  if (uniqueness_ratio < 0 || uniqueness_ratio > 100) {
    Violated("uniqueness_ratio", uniqueness_ratio, "in [0, 100]");
  }
  if (speckle_window_size < 0) Violated("speckle_window_size", speckle_window_size, ">= 0");
  if (speckle_range_px < 0) Violated("speckle_range_px", speckle_range_px, ">= 0");
  if (pre_filter_cap < 1 || pre_filter_cap > 63) Violated("pre_filter_cap", pre_filter_cap, "in [1, 63]");
  if (!(processing_scale > 0.1 && processing_scale <= 1.0)) {
    Violated("processing_scale", processing_scale, "in (0.1, 1]");
  }
}

DisparityEstimator::DisparityEstimator(const DisparityOptions& options) : options_(options) {
  options_.Check();
  const double s = options_.processing_scale;
  // SGBM wants a multiple of 16 disparities at the scale it runs at.
  scaled_num_disparities_ =
      std::max(16, static_cast<int>(std::ceil(options_.num_disparities_px * s / 16.0)) * 16);
  const int block = options_.block_size_px;
  sgbm_ = cv::StereoSGBM::create(
      static_cast<int>(std::round(options_.min_disparity_px * s)), scaled_num_disparities_, block,
      options_.p1 > 0 ? options_.p1 : 8 * block * block,
      options_.p2 > 0 ? options_.p2 : 32 * block * block, options_.disp12_max_diff_px,
      options_.pre_filter_cap, options_.uniqueness_ratio, options_.speckle_window_size,
      options_.speckle_range_px, SgbmModeFromName(options_.mode));
}

DisparityResult DisparityEstimator::Compute(const cv::Mat& left, const cv::Mat& right) const {
  DisparityResult result;
  Compute(left, right, &result);
  return result;
}

void DisparityEstimator::Compute(const cv::Mat& left, const cv::Mat& right,
                                 DisparityResult* result) const {
  if (left.empty() || left.size() != right.size() || left.type() != right.type()) {
    throw std::invalid_argument("DisparityEstimator: left and right must be non-empty images of "
                                "one size and type");
  }
  cv::Mat left_gray = left, right_gray = right;
  if (left.channels() == 3) {
    cv::cvtColor(left, gray_[0], cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, gray_[1], cv::COLOR_BGR2GRAY);
    left_gray = gray_[0];
    right_gray = gray_[1];
  }
  const double s = options_.processing_scale;
  if (s != 1.0) {
    cv::resize(left_gray, scaled_[0], cv::Size(), s, s, cv::INTER_AREA);
    cv::resize(right_gray, scaled_[1], cv::Size(), s, s, cv::INTER_AREA);
    left_gray = scaled_[0];
    right_gray = scaled_[1];
  }
  // CV_16S, disparity * 16, invalid = (min_disparity - 1) * 16.
  sgbm_->compute(left_gray, right_gray, fixed_point_);

  // x16 fixed point to pixels at full resolution; invalid values become negative, then 0.
  cv::Mat& target = s != 1.0 ? disparity_scaled_ : result->disparity_px;
  fixed_point_.convertTo(target, CV_32F, 1.0 / (16.0 * s));
  cv::threshold(target, target, 0.0, 0.0, cv::THRESH_TOZERO);
  if (s != 1.0) {
    // Nearest neighbour: interpolating across a depth edge would invent surfaces in between.
    cv::resize(disparity_scaled_, result->disparity_px, left.size(), 0, 0, cv::INTER_NEAREST);
  }
  result->valid_count = cv::countNonZero(result->disparity_px);
  result->success = result->valid_count > 0;
}

}  // namespace stereoped::stereo
