#pragma once
// Dense disparity from a rectified pair with OpenCV's semi-global block matching.

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "stereo/rectified_geometry.h"
#include "stereo/speckle_filter.h"

namespace stereoped::stereo {

// cv::StereoSGBM's modes: sgbm (5 directions), hh (8 directions, full DP, slow and memory
// hungry), sgbm_3way (3 directions, the fastest on one core), hh4.
enum class SgbmMode { kSgbm, kHh, kSgbm3Way, kHh4 };
std::string SgbmModeName(SgbmMode mode);
// Throws std::invalid_argument naming the accepted names.
SgbmMode ParseSgbmMode(const std::string& name);

// Post-filling of invalid disparities (see DisparityOptions::hole_filling).
enum class HoleFilling { kNone, kBackground, kWls };
std::string HoleFillingName(HoleFilling filling);
HoleFilling ParseHoleFilling(const std::string& name);

struct DisparityOptions {
  SgbmMode mode = SgbmMode::kSgbm3Way;
  // Disparity search range at full resolution, px. 0 = auto (the default): the range that
  // reaches min_depth_m (stereo/matcher_resolution.h); 128 px on the ETH rig (f 504 px,
  // B 0.40 m), down to 1.6 m, closer than anyone walks up to the platform.
  int num_disparities_px = 0;
  int min_disparity_px = 0;
  // Matching block side (odd). 5 is the usual SGBM choice: detail on far people, stable on
  // pavement.
  int block_size_px = 5;
  // Smoothness penalties; 0 selects OpenCV's recommended 8 * channels * block^2 and 32 * ...
  int p1 = 0;
  int p2 = 0;
  int uniqueness_ratio = 10;      // % margin the best cost must win by
  int speckle_window_size = 100;  // px; 0 disables speckle filtering
  int speckle_range_px = 2;
  int disp12_max_diff_px = 1;  // left-right consistency check inside SGBM; < 0 disables
  int pre_filter_cap = 63;
  // SGBM runs on images scaled by this factor and its disparity is brought back to full
  // resolution: 0.5 quarters the cost of the matcher, the dominant stage of the frame loop.
  // 0 = auto (the default): 1/n chosen from the rig so that the matcher sees as much as the
  // ETH rig does at half scale, whatever the camera's pixel count or baseline
  // (stereo/matcher_resolution.h): 1/2 on the ETH rig, 1/3 on KITTI's.
  double processing_scale = 0.0;
  // What `auto` keeps for every rig, at the matcher's scale:
  //  - the disparity of a point 1 m away, px (f * scale * B): one matcher pixel spans
  //    Z^2 / 100 m of depth, 2.25 m at 15 m (SGBM's 1/16 px steps: 0.14 m);
  //  - the focal length, px: a 1.7 m person 15 m away spans 1.7 * 250 / 15 = 28 px.
  // The ETH rig at half scale has 101 and 252.
  double auto_disparity_at_1m_px = 100.0;
  double auto_focal_px = 250.0;
  // The nearest depth an automatic num_disparities_px reaches, m.
  double min_depth_m = 1.6;
  // SGBM leaves the leftmost num_disparities columns without disparity (their match could lie
  // left of the right image). Padding both images on the left by the search range (edge pixels
  // replicated) lets it match them too: near the border only small disparities are right, which
  // is what a far scene there has. Costs the padded width: on the ETH rig 9.2 -> 11.3 ms per
  // frame (budget 12) for a fifth of the image that had no depth at all; KITTI 2012 bad-3 over
  // all ground truth 11.2 -> 6.9 % (issue 8). The previously valid pixels do not change.
  bool pad_left_border = true;
  // Full left-right consistency check: a second SGBM pass on the mirrored pair gives the right
  // image's disparity; a left pixel whose right match disagrees by more than this (px at full
  // resolution) is invalidated. < 0 disables it (SGBM's cheaper built-in check,
  // disp12_max_diff_px, stays). Doubles the matcher's cost.
  double lr_check_max_diff_px = -1.0;
  // Median filter side on the disparity at the processing scale (0 = off; 3 or 5): removes
  // isolated outliers before hole filling spreads them.
  int median_filter_px = 0;
  // Hole filling, at the processing scale, of pixels the matcher left invalid:
  //  "none";
  //  "background": along each row, a hole between two valid pixels takes the smaller (farther)
  //    of their disparities, holes at the row ends the nearest valid one (KITTI's devkit
  //    interpolation): occlusion holes beside an object belong to the background behind it;
  //  "wls": edge-aware weighted-least-squares interpolation guided by the left image
  //    (fast global smoother over disparity x validity, divided by the smoothed validity).
  // Off by default: "background" takes KITTI bad-3 from 6.9 to 5.4-5.5 %, but on Bahnhof it
  // also closes gaps bounded by a person on both sides (arm and torso), so more pixels beside
  // people take their disparity (5.4 -> 6.6 %; "wls" 8.2 %; stereo_variants_benchmark).
  HoleFilling hole_filling = HoleFilling::kNone;
  // Holes wider than this (px at full resolution) stay invalid: a wide hole is usually a
  // texture-less surface (sky, a blank wall) whose depth nothing in the image supports. 0 = fill
  // every hole.
  int max_hole_width_px = 0;
  // "wls" smoothness (lambda) and edge sensitivity (sigma on gray levels); OpenCV's
  // DisparityWLSFilter defaults.
  double wls_lambda = 8000.0;
  double wls_sigma_color = 1.5;

  // Throws std::invalid_argument naming the violated constraint; `auto` values pass.
  void Check() const;
  // Whether processing_scale and num_disparities_px are given, not `auto`.
  bool IsResolved() const { return processing_scale > 0.0 && num_disparities_px > 0; }
};

struct DisparityResult {
  cv::Mat disparity_px;  // CV_32F, full (input) resolution, px; <= 0 invalid
  int valid_count = 0;
  bool success = false;
};

class DisparityEstimator {
 public:
  // `options` must be resolved (IsResolved()); throws std::invalid_argument otherwise.
  explicit DisparityEstimator(const DisparityOptions& options);
  // Resolves `auto` values for the rectified camera first (ResolveForRig).
  DisparityEstimator(const DisparityOptions& options, const RectifiedGeometry& geometry);
  // `left` and `right` are rectified images of the same size, 8-bit gray or BGR.
  DisparityResult Compute(const cv::Mat& left, const cv::Mat& right) const;
  // The same into `out`, reusing its buffers across frames.
  void Compute(const cv::Mat& left, const cv::Mat& right, DisparityResult* result) const;
  // The same from the pair already at the processing scale (8-bit gray, as ReduceForMatcher or
  // RectifyForMatcher make it: stereo/matcher_pair.h), the disparity brought back to
  // `full_size`, the rectified images' size.
  void ComputeFromMatcherPair(const cv::Mat& left, const cv::Mat& right, const cv::Size& full_size,
                              DisparityResult* result) const;
  const DisparityOptions& options() const { return options_; }
  // The search range SGBM runs with, px at the processing scale (a multiple of 16).
  int scaled_num_disparities() const { return scaled_num_disparities_; }

 private:
  DisparityOptions options_;
  cv::Ptr<cv::StereoSGBM> sgbm_;
  int scaled_num_disparities_ = 0;
  // Scratch images reused across frames (so one estimator serves one thread).
  mutable cv::Mat gray_[2], scaled_[2], padded_[2], padded_result_, fixed_point_, disparity_scaled_;
  mutable cv::Mat mirrored_[2], right_fixed_point_;
  mutable SpeckleScratch speckle_scratch_;

  // SGBM on a (processing-scale) pair into CV_16S x16 of the left image's size.
  void Match(const cv::Mat& left, const cv::Mat& right, cv::Mat* fixed_point) const;
  // Invalidates (sets to 0) pixels of `disparity` (px at processing scale) that fail the
  // left-right check against a match of the mirrored pair.
  void CheckLeftRight(const cv::Mat& left, const cv::Mat& right, cv::Mat* disparity) const;
};

// The hole-filling steps, exposed for tests. `disparity_px` is CV_32F, <= 0 = hole; holes wider
// than `max_hole_width_px` (0 = no limit) are left as they are.
void FillHolesWithBackground(int max_hole_width_px, cv::Mat* disparity_px);
void FillHolesWithWls(const cv::Mat& guide_gray, double lambda, double sigma_color,
                      int max_hole_width_px, cv::Mat* disparity_px);

// The SGBM mode constant for a mode name; throws std::invalid_argument for an unknown one.
int SgbmModeFromName(const std::string& mode);

}  // namespace stereoped::stereo
