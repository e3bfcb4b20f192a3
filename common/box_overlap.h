#pragma once
// Box overlap, the one definition every stage and tool uses (the evaluation's matching, NMS,
// duplicate suppression, miss attribution, training-set selection). Boxes are cv::Rect2d (x, y,
// width, height); an empty or negative-sized box has area 0.

#include <algorithm>
#include <opencv2/core.hpp>

namespace stereoped::common {

inline double BoxArea(const cv::Rect2d& r) {
  return r.width > 0 && r.height > 0 ? r.width * r.height : 0.0;
}

inline double IntersectionArea(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double w = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0.0;
}

// Intersection over union; 0 when both boxes are empty.
inline double IoU(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = IntersectionArea(a, b);
  const double uni = BoxArea(a) + BoxArea(b) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace stereoped::common
