#pragma once
// Dense disparity from a rectified pair with OpenCV's semi-global block matching.

#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace stereoped::stereo {

struct DisparityOptions {
  // cv::StereoSGBM mode: "sgbm" (5 directions), "hh" (8 directions, full DP, slow and memory
  // hungry), "sgbm_3way" (3 directions, the fastest on one core), "hh4".
  std::string mode = "sgbm_3way";
  // Disparity search range at full resolution, px. 128 px on the ETH rig (f 504 px, B 0.40 m)
  // reaches down to 1.6 m, closer than anyone walks up to the platform.
  int num_disparities_px = 128;
  int min_disparity_px = 0;
  // Matching block side (odd). 5 is the usual SGBM choice: detail on far people, stable on
  // pavement.
  int block_size_px = 5;
  // Smoothness penalties; 0 selects OpenCV's recommended 8 * channels * block^2 and 32 * ...
  int p1 = 0;
  int p2 = 0;
  int uniqueness_ratio = 10;     // % margin the best cost must win by
  int speckle_window_size = 100; // px; 0 disables speckle filtering
  int speckle_range_px = 2;
  int disp12_max_diff_px = 1;    // left-right consistency check inside SGBM; < 0 disables
  int pre_filter_cap = 63;
  // SGBM runs on images scaled by this factor and its disparity is brought back to full
  // resolution: 0.5 quarters the cost of the matcher, the dominant stage of the frame loop.
  double processing_scale = 0.5;

  void Check() const;
};

struct DisparityResult {
  cv::Mat disparity_px;  // CV_32F, full (input) resolution, px; <= 0 invalid
  int valid_count = 0;
  bool success = false;
};

class DisparityEstimator {
 public:
  explicit DisparityEstimator(const DisparityOptions& options);
  // `left` and `right` are rectified images of the same size, 8-bit gray or BGR.
  DisparityResult Compute(const cv::Mat& left, const cv::Mat& right) const;
  // The same into `out`, reusing its buffers across frames.
  void Compute(const cv::Mat& left, const cv::Mat& right, DisparityResult* out) const;
  const DisparityOptions& options() const { return options_; }

 private:
  DisparityOptions options_;
  cv::Ptr<cv::StereoSGBM> sgbm_;
  int scaled_num_disparities_ = 0;
  // Scratch images reused across frames (so one estimator serves one thread).
  mutable cv::Mat gray_[2], scaled_[2], fixed_point_, disparity_scaled_;
};

// The SGBM mode constant for a mode name; throws std::invalid_argument for an unknown one.
int SgbmModeFromName(const std::string& mode);

}  // namespace stereoped::stereo
