#pragma once
// Stereo rig calibration from chessboard pairs: mono calibration of each camera, then
// cv::stereoCalibrate and cv::stereoRectify, with a report that says how good the result is.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "calib/board_detection.h"
#include "calib/stereo_rig.h"

namespace stereoped::calib {

struct StereoCalibrationOptions {
  ChessboardOptions board;
  // false: cv::stereoCalibrate refines both cameras' intrinsics together with R, t, starting
  // from the mono calibrations (CALIB_USE_INTRINSIC_GUESS); true: keeps the mono intrinsics
  // (CALIB_FIX_INTRINSIC). Measured on the OpenCV sample set by leave-one-pair-out rectified
  // |dy| (calibrate on 12 pairs, rectify the 13th's corners): joint 0.087 px median / 0.279 px
  // p95, fixed 0.089 / 0.289 px; on all 13 pairs 0.081 against 0.086 px median |dy|. The gap is
  // small with good corners and grows with a bad view (OpenCV's 11 px corner window: 0.088 /
  // 0.33 px joint against 0.105 / 0.39 px fixed), because the pair constraint (one board seen by
  // both cameras at once) pins the focal lengths down better than either camera alone.
  bool fix_intrinsics = false;
  // Distortion model k1 k2 p1 p2 k3 with k3 held at 0: a free k3 changed nothing on the sample
  // set (held-out |dy| 0.088 against 0.087 px median) and is the first term to over-fit few
  // views; dropping the tangential terms as well cost 0.02 px.
  bool fix_k3 = true;
  // Levenberg-Marquardt iterations of each calibration (OpenCV's default of 30 can stop early
  // for the joint stereo problem).
  int max_iterations = 100;
  // cv::stereoRectify free scaling; 0 (only valid pixels) is the default of stereo::Rectifier,
  // so that P1, P2, Q written here are the ones `stereoped run` rebuilds from the rig.
  double rectify_alpha = 0.0;

  // A pair "stands out" when its RMS reprojection error exceeds this many times the median of
  // all pairs (and outlier_min_px): twice the median catches a misdetected or blurred board
  // while leaving the spread of good pairs (0.15-0.31 px around a 0.2 px median) alone.
  double outlier_rms_factor = 2.0;
  // ...and this absolute floor, so that a very good calibration does not name pairs for
  // hundredths of a pixel.
  double outlier_min_px = 0.3;
  // false: outliers are named in the report but kept (the user decides, e.g. re-shoots);
  // true: they are dropped and the rig is calibrated once more without them.
  bool drop_outliers = false;

  // Fewer pairs than this get a warning (OpenCV's and Zhang's advice: 10-20 views); fewer than 3
  // is an error (calibrateCamera cannot constrain the intrinsics).
  int min_pairs = 10;
  // Board coverage of the image (see StereoCalibrationResult::coverage_left) below this gets a
  // warning: distortion is only known where corners were seen, and the image edges are where
  // it is largest. The sample set (13 pairs, a good rig) covers 0.43 of either image; its last 4
  // pairs alone cover 0.27.
  double min_coverage = 0.35;
  // Quality verdict thresholds: RMS reprojection error and median rectified |dy| of the corners.
  // Half a pixel is what SGBM tolerates on rows without losing matches.
  double max_good_rms_px = 0.5;
  double max_good_median_dy_px = 0.5;

  // Throws std::invalid_argument naming the violated constraint.
  void Check() const;
};

// One stereo pair's detections; the names only label the report.
struct BoardPair {
  std::string left_name;
  std::string right_name;
  BoardDetection left;
  BoardDetection right;
};

struct PairReport {
  std::string left_name;
  std::string right_name;
  bool used = false;        // in the final calibration
  std::string skip_reason;  // when not used: "board not found in the left image", ...
  // Figures of the final calibration (also for dropped outliers; 0 when not found).
  double rms_left_px = 0.0;
  double rms_right_px = 0.0;
  double rms_px = 0.0;  // sqrt((left^2 + right^2) / 2)
  double median_abs_dy_px = 0.0;
  double max_abs_dy_px = 0.0;
  bool outlier = false;
};

struct StereoCalibrationResult {
  StereoRig rig;  // K, D of both cameras, R, t (x_right = R x_left + t, metres), image size
  // cv::stereoRectify with CALIB_ZERO_DISPARITY and options.rectify_alpha.
  cv::Matx33d R1, R2;
  cv::Matx34d P1, P2;
  cv::Matx44d Q;

  double rms_px = 0.0;            // cv::stereoCalibrate's RMS over both images of all pairs
  double mono_rms_left_px = 0.0;  // the mono calibrations
  double mono_rms_right_px = 0.0;
  // |y_left - y_right| of every corner of the used pairs after undistortion and rectification.
  double median_abs_dy_px = 0.0;
  double max_abs_dy_px = 0.0;
  double baseline_m = 0.0;
  double focal_px = 0.0;            // rectified focal length (P1)
  double fov_horizontal_deg = 0.0;  // of the rectified left camera
  double fov_vertical_deg = 0.0;
  // Fraction of the image covered by the union of the boards' outlines (convex hull of the
  // detected corners) over the used pairs, per camera.
  double coverage_left = 0.0;
  double coverage_right = 0.0;
  double outlier_threshold_px = 0.0;  // the per-pair RMS above which a pair stands out

  std::vector<PairReport> pairs;  // one per input pair, in input order
  int used_pairs = 0;
  bool good = false;  // RMS and median |dy| within the options' max_good_* thresholds
  std::vector<std::string> warnings;

  // A few lines for people: the figures, the verdict, skipped and outlying pairs, warnings.
  std::string Summary() const;
};

// Calibrates the rig from the pairs where the board was found in both images. Throws
// std::invalid_argument when the board was found in no pair (naming the board size, since a
// wrong --board is the usual cause), in fewer than 3 pairs, for an empty image size, or bad
// options.
StereoCalibrationResult CalibrateStereo(const std::vector<BoardPair>& pairs,
                                        const cv::Size& image_size,
                                        const StereoCalibrationOptions& options);

}  // namespace stereoped::calib
