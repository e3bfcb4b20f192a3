#pragma once
// Does a calibration fit the images? After rectification a point's two views lie on one row, so
// features matched between the rectified left and right images (ORB, OpenCV features2d) must
// differ in row by well under a pixel, and lie further left in the right image (positive
// disparity). A rig calibrated for other cameras, or for another resolution, leaves the rows
// pixels apart; a pair whose left and right files are exchanged keeps the rows but turns the
// disparities negative.

#include <opencv2/core.hpp>

namespace stereoped::stereo {

struct RectificationCheckOptions {
  int max_features = 1500;  // ORB keypoints per image
  double ratio = 0.75;      // Lowe's ratio test on the two nearest descriptors
  int min_matches = 20;     // fewer: the check says nothing (a blank or dark scene)
  // The rows fit when the median row offset is within this and most matches agree with it: a
  // calibration that fits gives under 0.5 px here (SGBM's window absorbs about one pixel).
  double max_row_offset_px = 1.5;
  double row_band_px = 2.0;  // a match "agrees" within this of the median offset
  // Fraction of the matches that must agree (wrong matches of repeated texture count against
  // it, as they should). Calibrations that fit give 88 % (ETH Bahnhof) and 94 % (KITTI); the
  // chessboard rig of OpenCV's samples on Bahnhof with the images exchanged, whose rows
  // happen to line up in part, 50-55 %.
  double min_agreeing = 0.7;
  void Check() const;
};

struct RectificationCheck {
  int matches = 0;                  // after the ratio test
  double median_row_offset_px = 0;  // right y - left y, median
  double agreeing = 0;              // fraction within row_band_px of the median
  double positive_disparity = 0;    // fraction of the agreeing matches with left x > right x
  bool measured = false;            // enough matches to say anything
  bool rows_fit = false;            // median offset and agreement within the options
  bool fits() const { return measured && rows_fit && positive_disparity >= 0.5; }
};

// left, right: the rectified pair (8-bit gray or BGR). The masks (8-bit, non-zero where
// features may be taken; empty: everywhere) keep repeated patterns out, such as a chessboard,
// whose squares match one another. Throws std::invalid_argument for empty images, other pixel
// types or masks of another size.
RectificationCheck CheckRectification(const cv::Mat& left, const cv::Mat& right,
                                      const RectificationCheckOptions& options = {},
                                      const cv::Mat& left_mask = cv::Mat(),
                                      const cv::Mat& right_mask = cv::Mat());

}  // namespace stereoped::stereo
