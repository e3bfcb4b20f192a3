#include "app/visualization.h"

#include <opencv2/imgproc.hpp>

namespace stereoped::app {

cv::Mat ColorizeDisparity(const cv::Mat& disparity_px, double max_disparity_px) {
  cv::Mat scaled, colour;
  disparity_px.convertTo(scaled, CV_8U, 255.0 / max_disparity_px);
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), disparity_px <= 0.0f);
  return colour;
}

}  // namespace stereoped::app
