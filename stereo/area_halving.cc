#include "stereo/area_halving.h"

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

}  // namespace stereoped::stereo
