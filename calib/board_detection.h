#pragma once
// Chessboard detection with sub-pixel corners, one image at a time, for rig calibration.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::calib {

struct ChessboardOptions {
  // Inner corners per row and column (a board of 10x7 squares has 9x6). The sample board the
  // tests use (OpenCV's stereo_calib set) is 9x6.
  cv::Size inner_corners = cv::Size(9, 6);
  // Side of one square in metres; it sets the scale of the baseline. 25 mm is the sample board.
  double square_m = 0.025;
  // cv::cornerSubPix half window as a fraction of the smallest distance between neighbouring
  // corners in that image. The window must stay short of the neighbouring corners, or the
  // refinement is pulled onto them: on the OpenCV sample set OpenCV's own fixed 11 px half window
  // (23x23) ruins pair 02 (1.2 px RMS, 21 px squares); 0.30 gives 0.197 px stereo RMS, 0.35
  // 0.194 px, 0.40 already breaks a pair again (0.46 px RMS), so 0.30 keeps a margin.
  double subpix_window_fraction = 0.30;
  // Bounds of that half window in pixels: below 2 px there is too little gradient to refine on;
  // above 15 px the cost grows (quadratically) with no gain in accuracy.
  int subpix_min_half_window_px = 2;
  int subpix_max_half_window_px = 15;

  // Throws std::invalid_argument naming the violated constraint.
  void Check() const;
};

struct BoardDetection {
  bool found = false;
  // inner_corners.area() corners, row by row, refined to sub-pixel; empty when not found.
  std::vector<cv::Point2f> corners;
  double min_corner_spacing_px = 0.0;  // smallest distance between neighbouring corners
  int subpix_half_window_px = 0;       // the cornerSubPix half window that was used
};

// Finds the board in an 8-bit gray or BGR image (cv::findChessboardCorners with adaptive
// threshold and normalisation, then cv::cornerSubPix with a window scaled to the board).
// Throws std::invalid_argument for an empty image or an unsupported type.
BoardDetection DetectChessboard(const cv::Mat& image, const ChessboardOptions& options);

// A wrong board size is not always "not found": cv::findChessboardCorners happily finds an 8x6
// sub-grid on a 9x6 board (in 11 of the 13 sample images), and then the left and right images
// may pick different sub-grids. So a few images where the board was found are probed for one
// more column or row of corners. Returns the larger grid found in most of `images` (at least 2
// of them, or the only one), or an empty size. Costs ~0.1 s per image (failed searches are slow),
// so pass a few (3), not all: a single image may show a spurious larger grid (one of 13 of the
// sample set shows 10x6).
cv::Size FindLargerBoard(const std::vector<cv::Mat>& images, const ChessboardOptions& options);

// The board's corners in its own frame (z = 0), metres, in the order DetectChessboard returns.
std::vector<cv::Point3f> ChessboardObjectPoints(const ChessboardOptions& options);

// Parses "9x6" (inner corners, columns x rows); throws std::invalid_argument otherwise.
cv::Size ParseBoardSize(const std::string& text);

}  // namespace stereoped::calib
