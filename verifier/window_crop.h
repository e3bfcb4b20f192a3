#pragma once
// Cutting a resized window out of an image, for the verifiers: any region, also partly or wholly
// outside the image (the image border is repeated) and tiny (sides below 1 px are raised to 1 px).

#include <opencv2/core.hpp>
#include <vector>

namespace stereoped::verifier {

// region: in image pixels, (x, y) its top-left corner, continuous coordinates (pixel i covers
// [i, i + 1)). image: 8-bit gray, BGR or BGRA. Returns 8-bit BGR of `size`. Shrinking by more than
// 2x averages areas first so the bilinear resampling does not alias. Throws
// std::invalid_argument for an empty image, another pixel type or a non-finite region.
cv::Mat CropWindow(const cv::Mat& image, const cv::Rect2d& region, cv::Size size);
// The same into `out`, reusing its buffer when it already has the size and type. `shrunk`, when
// given, holds the area-averaged crop of a large region between calls: it grows to the largest
// one seen and is not reallocated for smaller ones.
void CropWindow(const cv::Mat& image, const cv::Rect2d& region, cv::Size size, cv::Mat* out,
                std::vector<unsigned char>* shrunk = nullptr);

}  // namespace stereoped::verifier
