#pragma once
// ETH-style stereo sequences: image_%08d_0.png (left) and image_%08d_1.png (right), or the same
// as .jpg, either side by side in one folder or in left/ and right/ sub-folders.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/stereo_frame.h"

namespace stereoped::io {

struct FramePaths {
  int index = 0;
  std::string left;
  std::string right;
  // The name the ETH annotation files use: "left/image_%08d_0.png".
  std::string annotation_name;
};

// The frames with first <= index <= last (last < 0: no upper bound), in index order, found by
// their left images. Throws std::invalid_argument naming `dir` when it does not exist or holds no
// left images in the range. A missing right image is not an error here: the frame loop reports
// and skips it.
std::vector<FramePaths> FindFrames(const std::string& dir, int first, int last);

// Reads a pair as 8-bit BGR (grayscale and 16-bit files are converted). Throws
// std::invalid_argument naming the file when it is missing, unreadable or truncated, or when the
// two images differ in size.
common::StereoImages ReadStereoImages(const FramePaths& frame);

}  // namespace stereoped::io
