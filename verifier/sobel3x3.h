#pragma once
// OpenCV's 3x3 Sobel derivatives of a float image, without its per-call filter engine.
// cv::Sobel builds a separable filter engine on every call (about 15 heap allocations); the
// jointDeep input takes six derivatives of tiny images per verified window, so that was most of
// the frame loop's allocations. The same kernels, the same row-then-column passes and the same
// border (BORDER_REFLECT_101), so the values agree with cv::Sobel's to rounding: OpenCV's own
// order of additions differs between its SIMD paths and its scalar tail, and so between CPUs;
// this one is the same on every CPU (tests/verifier/sobel3x3_test.cc).

#include <opencv2/core.hpp>

namespace stereoped::verifier {

// Row-pass buffers, kept between calls.
struct Sobel3x3Scratch {
  cv::Mat row_dx, row_smooth;
};

// `src` CV_32F, one channel, at least 1x1. `gx` = d/dx ([-1 0 1] along rows, [1 2 1] down
// columns), `gy` = d/dy (the transpose), both CV_32F of src's size, reusing their buffers.
void Sobel3x3(const cv::Mat& src, cv::Mat* gx, cv::Mat* gy, Sobel3x3Scratch* scratch);

}  // namespace stereoped::verifier
