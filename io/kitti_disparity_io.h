#pragma once
// KITTI's disparity PNG format (Stereo 2012 / 2015 ground truth and submissions): 16-bit
// single-channel PNG, disparity = value / 256 px, 0 = no disparity.

#include <opencv2/core.hpp>
#include <string>

namespace stereoped::io {

// Reads a KITTI disparity PNG into CV_32F px (0 = none). Throws std::invalid_argument naming the
// file when it is missing or unreadable, or not a 16-bit single-channel image (an 8-bit PNG is
// refused: it would silently read as disparities of at most 1 px).
cv::Mat ReadKittiDisparity(const std::string& path);

// CV_32F px (<= 0 or not finite = none) to the 16-bit image KITTI stores: round(d * 256), at least
// 1 for any positive disparity (so that it stays valid), at most 65535 (256 px).
cv::Mat EncodeKittiDisparity(const cv::Mat& disparity_px);

// Writes EncodeKittiDisparity(disparity_px) to `path`; throws std::runtime_error naming it.
void WriteKittiDisparity(const std::string& path, const cv::Mat& disparity_px);

}  // namespace stereoped::io
