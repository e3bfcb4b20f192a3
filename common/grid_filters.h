#pragma once
// Two of OpenCV's filters restated for the small occupancy grids of the labeller and the ROI
// extractor, into buffers the caller keeps: cv::dilate and cv::GaussianBlur build a filter
// engine (about ten heap allocations) on every call (issue 17: no allocation per frame). And a
// fill, since cv::Mat::setTo allocates a block buffer for any Mat above 1 KB.

#include <algorithm>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace stereoped::common {

// out(r, c) = the maximum of in over the 3x3 cells around (r, c) that lie inside the grid: what
// cv::dilate(in, out, 3x3 rectangle) gives with its default border. in: CV_8UC1; out may be in.
// `row_max` is the caller's buffer.
void Dilate3x3(const cv::Mat& in, cv::Mat* out, cv::Mat* row_max);

// m->setTo(value) for a single-channel Mat of T, without setTo's per-call block buffer.
template <typename T>
void Fill(cv::Mat* m, T value) {
  CV_Assert(m->elemSize() == sizeof(T) && m->channels() == 1);
  for (int r = 0; r < m->rows; ++r) {
    T* row = m->ptr<T>(r);
    std::fill(row, row + m->cols, value);
  }
}

// cv::GaussianBlur(in, out, cv::Size(0, 0), sigma) for one-channel float images: the kernel
// OpenCV picks for that sigma (cv::getGaussianKernel, cvRound(8 sigma + 1) | 1 taps), applied
// separably with its default border (BORDER_REFLECT_101), rows then columns. Equal to OpenCV's
// to float rounding (its SIMD sums pair the symmetric taps).
class GaussianBlur32F {
 public:
  explicit GaussianBlur32F(double sigma);
  // in: CV_32FC1; out may be in.
  void Apply(const cv::Mat& in, cv::Mat* out);
  int taps() const { return static_cast<int>(kernel_.size()); }

 private:
  std::vector<float> kernel_;
  cv::Mat rows_;                            // the row pass
  std::vector<float> padded_;               // one input row with its borders
  std::vector<const float*> taps_;          // the rows each tap reads
  std::vector<std::pair<int, int>> spans_;  // per row pass row: the columns that may be non-zero
};

}  // namespace stereoped::common
