#pragma once
// The one image-file reader: every command and library reads pictures through it, so that a
// missing, empty, truncated or corrupt file is the same clear error everywhere.

#include <opencv2/core.hpp>
#include <string>

#include "io/image_codec.h"

namespace stereoped::io {

// Reads the PNG, JPEG or PPM / PGM file `path` (io/image_codec.h says how `mode` converts it). The
// whole file is decoded from memory, so a truncated file is an error rather than a partial image.
// Throws std::invalid_argument naming the file: no such file, not a regular file, empty, or
// cannot be decoded.
cv::Mat ReadImage(const std::string& path, ImageMode mode = ImageMode::kColor);

}  // namespace stereoped::io
