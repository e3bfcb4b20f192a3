#include "stereo/area_halving.h"

#include <cstring>
#include <opencv2/imgproc.hpp>

namespace stereoped::stereo {

bool HalveByArea(const cv::Mat& src, cv::Mat* dst) {
  if (src.type() != CV_8UC1 || src.empty() || src.cols % 2 != 0 || src.rows % 2 != 0 ||
      src.data == dst->data) {
    return false;
  }
  dst->create(src.rows / 2, src.cols / 2, CV_8UC1);
  const int cols = dst->cols;
  for (int v = 0; v < dst->rows; ++v) {
    const uchar* a = src.ptr<uchar>(2 * v);
    const uchar* b = src.ptr<uchar>(2 * v + 1);
    uchar* out = dst->ptr<uchar>(v);
    for (int u = 0; u < cols; ++u) {
      const int sum = a[2 * u] + a[2 * u + 1] + b[2 * u] + b[2 * u + 1];
      out[u] = static_cast<uchar>((sum + 2) >> 2);
    }
  }
  return true;
}

void AverageBlocksWithBorder(const cv::Mat& raw, const cv::Rect& crop, int k, cv::Mat* padded) {
  CV_Assert(k >= 2 && crop.width % k == 0 && crop.height % k == 0 && crop.width > 0 &&
            crop.height > 0 && (crop & cv::Rect(0, 0, raw.cols, raw.rows)) == crop);
  const cv::Size shrunk(crop.width / k, crop.height / k);
  padded->create(shrunk.height + 2, shrunk.width + 2, raw.type());
  cv::Mat inside = (*padded)(cv::Rect(1, 1, shrunk.width, shrunk.height));
  if (k != 2 || !HalveByArea(raw(crop), &inside)) {
    cv::resize(raw(crop), inside, shrunk, 0, 0, cv::INTER_AREA);
  }
  CV_Assert(inside.data == padded->ptr(1, 1));  // written in place, not reallocated
  const size_t pixel = padded->elemSize();
  for (int r = 1; r <= shrunk.height; ++r) {
    uchar* row = padded->ptr(r);
    std::memcpy(row, row + pixel, pixel);
    std::memcpy(row + (shrunk.width + 1) * pixel, row + shrunk.width * pixel, pixel);
  }
  const size_t row_bytes = (shrunk.width + 2) * pixel;
  std::memcpy(padded->ptr(0), padded->ptr(1), row_bytes);
  std::memcpy(padded->ptr(shrunk.height + 1), padded->ptr(shrunk.height), row_bytes);
}

}  // namespace stereoped::stereo
