#include "common/grid_filters.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace stereoped::common {

void Dilate3x3(const cv::Mat& in, cv::Mat* out, cv::Mat* row_max) {
  if (in.type() != CV_8UC1 || in.empty()) {
    throw std::invalid_argument("Dilate3x3: expected a non-empty CV_8UC1 grid, got " +
                                cv::typeToString(in.type()));
  }
  const int rows = in.rows, cols = in.cols;
  row_max->create(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    const uchar* src = in.ptr<uchar>(r);
    uchar* dst = row_max->ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) {
      uchar m = src[c];
      if (c > 0) m = std::max(m, src[c - 1]);
      if (c + 1 < cols) m = std::max(m, src[c + 1]);
      dst[c] = m;
    }
  }
  out->create(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    const uchar* above = row_max->ptr<uchar>(std::max(r - 1, 0));
    const uchar* here = row_max->ptr<uchar>(r);
    const uchar* below = row_max->ptr<uchar>(std::min(r + 1, rows - 1));
    uchar* dst = out->ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) dst[c] = std::max({above[c], here[c], below[c]});
  }
}

GaussianBlur32F::GaussianBlur32F(double sigma) {
  if (!(sigma > 0) || sigma > 1000) {
    throw std::invalid_argument("GaussianBlur32F: sigma " + std::to_string(sigma) +
                                ", expected in (0, 1000]");
  }
  // cv::GaussianBlur's size for a float image: cvRound(sigma * 4 * 2 + 1) | 1.
  const int taps = cvRound(sigma * 4 * 2 + 1) | 1;
  const cv::Mat k = cv::getGaussianKernel(taps, sigma, CV_32F);
  kernel_.assign(k.ptr<float>(), k.ptr<float>() + taps);
}

void GaussianBlur32F::Apply(const cv::Mat& in, cv::Mat* out) {
  if (in.type() != CV_32FC1 || in.empty()) {
    throw std::invalid_argument("GaussianBlur32F: expected a non-empty CV_32FC1 image, got " +
                                cv::typeToString(in.type()));
  }
  const int rows = in.rows, cols = in.cols, n = taps(), reach = n / 2;
  const float* k = kernel_.data();
  rows_.create(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r) {
    const float* src = in.ptr<float>(r);
    float* dst = rows_.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      float s = 0.0f;
      if (c >= reach && c + reach < cols) {
        for (int t = 0; t < n; ++t) s += k[t] * src[c - reach + t];
      } else {
        for (int t = 0; t < n; ++t) {
          s += k[t] * src[cv::borderInterpolate(c - reach + t, cols, cv::BORDER_REFLECT_101)];
        }
      }
      dst[c] = s;
    }
  }
  out->create(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r) {
    float* dst = out->ptr<float>(r);
    std::fill(dst, dst + cols, 0.0f);
    for (int t = 0; t < n; ++t) {
      const float* src =
          rows_.ptr<float>(cv::borderInterpolate(r - reach + t, rows, cv::BORDER_REFLECT_101));
      const float w = k[t];
      for (int c = 0; c < cols; ++c) dst[c] += w * src[c];
    }
  }
}

}  // namespace stereoped::common
