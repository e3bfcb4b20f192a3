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

namespace {

// dst[c] = sum over t of k[t] * src[t][c] for c in [begin, end), the taps summed in order from
// t = 0 (both passes of the blur). Blocks of columns are summed in registers: one load per tap
// and cell, no store.
void WeightedSum(const float* const* src, const float* k, int n, int begin, int end, float* dst) {
  constexpr int kBlock = 16;
  int c = begin;
  for (; c + kBlock <= end; c += kBlock) {
    float acc[kBlock] = {};
    for (int t = 0; t < n; ++t) {
      const float w = k[t];
      const float* s = src[t] + c;
      for (int j = 0; j < kBlock; ++j) acc[j] += w * s[j];
    }
    std::copy(acc, acc + kBlock, dst + c);
  }
  for (; c < end; ++c) {
    float sum = 0.0f;
    for (int t = 0; t < n; ++t) sum += k[t] * src[t][c];
    dst[c] = sum;
  }
}

}  // namespace

void GaussianBlur32F::Apply(const cv::Mat& in, cv::Mat* out) {
  if (in.type() != CV_32FC1 || in.empty()) {
    throw std::invalid_argument("GaussianBlur32F: expected a non-empty CV_32FC1 image, got " +
                                cv::typeToString(in.type()));
  }
  const int rows = in.rows, cols = in.cols, n = taps(), reach = n / 2;
  const float* k = kernel_.data();
  taps_.resize(static_cast<size_t>(n));
  spans_.resize(static_cast<size_t>(rows));
  // The grids are mostly empty. A cell is read only by the outputs within `reach` of it (the
  // reflected border folds positions, which brings none farther), so an output whose window
  // holds only zeros is 0 and is written as such; every other output sums all its taps in order.
  // The values are those of summing everywhere, to the bit.
  rows_.create(rows, cols, CV_32FC1);
  // Tap t of output c reads padded cell c + t: the row with its reflected borders.
  padded_.resize(static_cast<size_t>(cols) + 2 * static_cast<size_t>(reach));
  float* pad = padded_.data();
  for (int t = 0; t < n; ++t) taps_[t] = pad + t;
  for (int r = 0; r < rows; ++r) {
    const float* src = in.ptr<float>(r);
    float* dst = rows_.ptr<float>(r);
    int first = 0, last = cols - 1;
    while (first < cols && src[first] == 0.0f) ++first;
    while (last > first && src[last] == 0.0f) --last;
    if (first == cols) {
      spans_[r] = {0, 0};
      std::fill(dst, dst + cols, 0.0f);
      continue;
    }
    const int lo = std::max(0, first - reach), hi = std::min(cols, last + reach + 1);
    spans_[r] = {lo, hi};
    std::copy(src, src + cols, pad + reach);
    for (int i = 0; i < reach; ++i) {
      pad[i] = src[cv::borderInterpolate(i - reach, cols, cv::BORDER_REFLECT_101)];
      pad[reach + cols + i] = src[cv::borderInterpolate(cols + i, cols, cv::BORDER_REFLECT_101)];
    }
    std::fill(dst, dst + lo, 0.0f);
    WeightedSum(taps_.data(), k, n, lo, hi, dst);
    std::fill(dst + hi, dst + cols, 0.0f);
  }
  // The column pass: tap t of row r is row r - reach + t of the row pass, reflected likewise;
  // its outputs may be non-zero only within the union of those rows' spans.
  out->create(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r) {
    int lo = cols, hi = 0;
    for (int t = 0; t < n; ++t) {
      const int row = cv::borderInterpolate(r - reach + t, rows, cv::BORDER_REFLECT_101);
      taps_[t] = rows_.ptr<float>(row);
      if (spans_[row].first < spans_[row].second) {
        lo = std::min(lo, spans_[row].first);
        hi = std::max(hi, spans_[row].second);
      }
    }
    float* dst = out->ptr<float>(r);
    if (lo >= hi) {
      std::fill(dst, dst + cols, 0.0f);
      continue;
    }
    std::fill(dst, dst + lo, 0.0f);
    WeightedSum(taps_.data(), k, n, lo, hi, dst);
    std::fill(dst + hi, dst + cols, 0.0f);
  }
}

}  // namespace stereoped::common
