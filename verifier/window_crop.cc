#include "verifier/window_crop.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "verifier/axis_aligned_warp.h"

namespace stereoped::verifier {

cv::Mat CropWindow(const cv::Mat& image, const cv::Rect2d& region, cv::Size size) {
  cv::Mat out;
  CropWindow(image, region, size, &out);
  return out;
}

void CropWindow(const cv::Mat& image, const cv::Rect2d& region, cv::Size size, cv::Mat* out,
                std::vector<unsigned char>* shrunk) {
  if (image.empty()) throw std::invalid_argument("CropWindow: empty image");
  if (image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw std::invalid_argument("CropWindow: image type " + cv::typeToString(image.type()) +
                                ", expected 8-bit gray, BGR or BGRA");
  }
  if (!std::isfinite(region.x) || !std::isfinite(region.y) || !std::isfinite(region.width) ||
      !std::isfinite(region.height)) {
    throw std::invalid_argument("CropWindow: region is not finite");
  }
  if (size.width < 1 || size.height < 1) throw std::invalid_argument("CropWindow: empty size");
  const double w = std::max(region.width, 1.0), h = std::max(region.height, 1.0);
  const double sx = w / size.width, sy = h / size.height;  // image px per window px
  const double left = region.x + region.width / 2 - w / 2;
  const double top = region.y + region.height / 2 - h / 2;
  // The pixels the window reads (+1 for interpolation), clamped to the image; a region wholly
  // outside reads the nearest border pixels.
  auto clampi = [](double v, int lo, int hi) {
    return static_cast<int>(std::clamp(v, static_cast<double>(lo), static_cast<double>(hi)));
  };
  const int x0 = clampi(std::floor(left) - 1, 0, image.cols - 1);
  const int y0 = clampi(std::floor(top) - 1, 0, image.rows - 1);
  const int x1 = std::max(x0 + 1, clampi(std::ceil(left + w) + 1, 1, image.cols));
  const int y1 = std::max(y0 + 1, clampi(std::ceil(top + h) + 1, 1, image.rows));
  // Shrinking by k >= 2: area-average by the integer k first (OpenCV's fast path), so that the
  // bilinear warp that follows shrinks by less than 2 and does not alias.
  cv::Rect roi(x0, y0, x1 - x0, y1 - y0);
  const int k = std::min(
      {std::max(1, static_cast<int>(std::floor(std::min(sx, sy)))), image.cols, image.rows});
  if (k >= 2) {
    // Whole k x k blocks: widen the ROI to a multiple of k inside the image where possible.
    roi.width = std::max(k, (roi.width + k - 1) / k * k);
    roi.height = std::max(k, (roi.height + k - 1) / k * k);
    roi.x = std::max(0, std::min(roi.x, image.cols - roi.width));
    roi.y = std::max(0, std::min(roi.y, image.rows - roi.height));
    roi &= cv::Rect(0, 0, image.cols, image.rows);
    roi.width -= roi.width % k;
    roi.height -= roi.height % k;
  }
  cv::Mat src = image(roi);
  if (src.channels() == 1) {
    cv::cvtColor(src, src, cv::COLOR_GRAY2BGR);
  } else if (src.channels() == 4) {
    cv::cvtColor(src, src, cv::COLOR_BGRA2BGR);
  }
  double fx = 1.0, fy = 1.0;
  if (k >= 2) {
    fx = fy = 1.0 / k;
    const cv::Size small(roi.width / k, roi.height / k);
    cv::Mat dst;
    if (shrunk != nullptr) {
      const size_t bytes = static_cast<size_t>(small.area()) * src.elemSize();
      if (shrunk->size() < bytes) shrunk->resize(bytes);
      dst = cv::Mat(small, src.type(), shrunk->data());
    }
    cv::resize(src, dst, small, 0, 0, cv::INTER_AREA);
    src = dst;
  }
  // Window pixel u (centre u + 0.5) reads image x = left + (u + 0.5) sx, that is source pixel
  // (x - roi.x) fx - 0.5 of the (possibly shrunk) crop.
  const cv::Matx23d inverse(sx * fx, 0, (left + 0.5 * sx - roi.x) * fx - 0.5,  //
                            0, sy * fy, (top + 0.5 * sy - roi.y) * fy - 0.5);
  // cv::warpAffine(INTER_LINEAR | WARP_INVERSE_MAP, BORDER_REPLICATE), pixel for pixel, without
  // its per-call buffers.
  WarpAxisAligned(src, inverse, size, out);
}

}  // namespace stereoped::verifier
