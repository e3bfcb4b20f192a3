#pragma once
// PASCAL annotation files (INRIA Person: "# PASCAL Annotation Version 1.00"): the object boxes.
//   Bounding box for object 1 "PASperson" (Xmin, Ymin) - (Xmax, Ymax) : (173, 74) - (322, 598)

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::io {

// The boxes (x, y, width, height; inclusive pixel corners as in the file, so width = Xmax - Xmin)
// in file order. Throws std::invalid_argument naming `source` and the line on a malformed box
// line, or when the text is not a PASCAL annotation.
std::vector<cv::Rect2d> ParsePascalBoxes(const std::string& text, const std::string& source);
// Throws std::runtime_error when `path` cannot be read.
std::vector<cv::Rect2d> ReadPascalBoxes(const std::string& path);

}  // namespace stereoped::io
