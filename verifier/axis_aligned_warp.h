#pragma once
// Bilinear resampling of an 8-bit BGR image through an axis-aligned map (a scale and a shift per
// axis), exactly as cv::warpAffine(src, dst, m, size, INTER_LINEAR | WARP_INVERSE_MAP,
// BORDER_REPLICATE) computes it, without its per-call buffers and parallel body (about ten heap
// allocations per verified window). OpenCV's arithmetic, restated: source coordinates in 1/32
// px fixed point (the map's terms rounded to 1/1024 px, as cvRound rounds), 15-bit bilinear
// weights (32 (32 - fy)(32 - fx) ...), the sum rounded and shifted back, border pixels
// replicated. tests/verifier/axis_aligned_warp_test.cc compares it with cv::warpAffine pixel
// for pixel.

#include <opencv2/core.hpp>

namespace stereoped::verifier {

// dst(v, u) = src(m(1,1) v + m(1,2), m(0,0) u + m(0,2)). `src` CV_8UC3, non-empty; m(0,1) and
// m(1,0) must be 0. `dst` gets `size` and CV_8UC3, reusing its buffer. Throws
// std::invalid_argument for another type, an empty image or a map with rotation or shear.
void WarpAxisAligned(const cv::Mat& src, const cv::Matx23d& m, cv::Size size, cv::Mat* dst);

}  // namespace stereoped::verifier
