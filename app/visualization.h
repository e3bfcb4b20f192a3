#pragma once
// Pictures for people: colour-mapped disparity and overlays.

#include <opencv2/core.hpp>

namespace stereoped::app {

// Disparity (CV_32F px, <= 0 invalid) as a BGR image: TURBO colour map scaled to
// [0, max_disparity_px], invalid pixels black.
cv::Mat ColorizeDisparity(const cv::Mat& disparity_px, double max_disparity_px);

}  // namespace stereoped::app
