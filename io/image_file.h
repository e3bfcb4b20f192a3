#pragma once
// The one image-file reader: every command and library reads pictures through it, so that a
// missing, empty, truncated or corrupt file is the same clear error everywhere.

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace stereoped::io {

// Reads `path` with OpenCV's `flags` (cv::IMREAD_COLOR: 8-bit BGR; IMREAD_GRAYSCALE;
// IMREAD_UNCHANGED keeps 16-bit and alpha). The whole file is decoded from memory, so a truncated
// file is an error rather than a partial image; a PNG's embedded colour profile is dropped
// first (libpng would warn about many cameras' profile on stderr, outside the log). Throws
// std::invalid_argument naming the file: no such file, not a regular file, empty, or cannot be
// decoded.
cv::Mat ReadImage(const std::string& path, int flags = cv::IMREAD_COLOR);

}  // namespace stereoped::io
