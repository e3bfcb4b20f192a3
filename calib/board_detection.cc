#include "calib/board_detection.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stereoped::calib {
namespace {

void Fail(const std::string& field, const std::string& value, const std::string& constraint) {
  throw std::invalid_argument("ChessboardOptions::" + field + " = " + value +
                              ". Violated constraint: " + constraint);
}

double MinCornerSpacingPx(const std::vector<cv::Point2f>& corners, const cv::Size& grid) {
  double spacing = 1e30;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const int i = y * grid.width + x;
      if (x + 1 < grid.width) spacing = std::min(spacing, cv::norm(corners[i] - corners[i + 1]));
      if (y + 1 < grid.height) {
        spacing = std::min(spacing, cv::norm(corners[i] - corners[i + grid.width]));
      }
    }
  }
  return spacing;
}

}  // namespace

void ChessboardOptions::Check() const {
  // A 2x2 grid is the smallest whose orientation findChessboardCorners can tell; below 3
  // corners in a direction the pose of a view is degenerate.
  if (inner_corners.width < 3 || inner_corners.height < 3) {
    Fail("inner_corners",
         std::to_string(inner_corners.width) + "x" + std::to_string(inner_corners.height),
         ">= 3x3 inner corners (a board of 10x7 squares has 9x6)");
  }
  if (!(square_m > 0.0) || !std::isfinite(square_m)) {
    Fail("square_m", std::to_string(square_m), "> 0 (metres, e.g. 0.025)");
  }
  if (!(subpix_window_fraction > 0.0 && subpix_window_fraction < 0.5)) {
    Fail("subpix_window_fraction", std::to_string(subpix_window_fraction),
         "in (0, 0.5): the window must not reach the neighbouring corners");
  }
  if (subpix_min_half_window_px < 1 || subpix_max_half_window_px < subpix_min_half_window_px) {
    Fail(
        "subpix_min_half_window_px/subpix_max_half_window_px",
        std::to_string(subpix_min_half_window_px) + "/" + std::to_string(subpix_max_half_window_px),
        "1 <= min <= max");
  }
}

BoardDetection DetectChessboard(const cv::Mat& image, const ChessboardOptions& options) {
  options.Check();
  if (image.empty()) throw std::invalid_argument("DetectChessboard: empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("DetectChessboard: expected an 8-bit gray or BGR image");
  }
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);

  BoardDetection detection;
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(gray, options.inner_corners, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return detection;
  }
  detection.min_corner_spacing_px = MinCornerSpacingPx(corners, options.inner_corners);
  const int half_window =
      std::clamp(static_cast<int>(
                     std::lround(options.subpix_window_fraction * detection.min_corner_spacing_px)),
                 options.subpix_min_half_window_px, options.subpix_max_half_window_px);
  cv::cornerSubPix(gray, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
  detection.found = true;
  detection.corners = std::move(corners);
  detection.subpix_half_window_px = half_window;
  return detection;
}

cv::Size FindLargerBoard(const std::vector<cv::Mat>& images, const ChessboardOptions& options) {
  options.Check();
  const cv::Size grid = options.inner_corners;
  const std::vector<cv::Size> candidates = {cv::Size(grid.width + 1, grid.height),
                                            cv::Size(grid.width, grid.height + 1)};
  std::vector<int> hits(candidates.size(), 0);
  for (const cv::Mat& image : images) {
    if (image.empty()) continue;
    cv::Mat gray = image;
    if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    for (size_t i = 0; i < candidates.size(); ++i) {
      std::vector<cv::Point2f> corners;
      hits[i] += cv::findChessboardCorners(
          gray, candidates[i], corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
    }
  }
  const int needed = images.size() <= 1 ? 1 : std::max<int>(2, (images.size() + 1) / 2);
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (hits[i] >= needed) return candidates[i];
  }
  return cv::Size();
}

std::vector<cv::Point3f> ChessboardObjectPoints(const ChessboardOptions& options) {
  std::vector<cv::Point3f> points;
  points.reserve(options.inner_corners.area());
  for (int y = 0; y < options.inner_corners.height; ++y) {
    for (int x = 0; x < options.inner_corners.width; ++x) {
      points.emplace_back(static_cast<float>(x * options.square_m),
                          static_cast<float>(y * options.square_m), 0.0f);
    }
  }
  return points;
}

cv::Size ParseBoardSize(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  const auto bad = [&]() {
    return std::invalid_argument("board size '" + text +
                                 "': expected inner corners as COLSxROWS, e.g. 9x6");
  };
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) throw bad();
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 4 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(a) || !digits(b)) throw bad();
  return cv::Size(std::stoi(a), std::stoi(b));
}

}  // namespace stereoped::calib
