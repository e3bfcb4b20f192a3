#include "verifier/candidate_boxes.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/options_check.h"

namespace stereoped::verifier {
void CandidateOptions::Check() const {
  const common::Violation violated("CandidateOptions");
  if (scales.empty()) violated("scales.size()", 0, ">= 1");
  if (shifts_y.empty()) violated("shifts_y.size()", 0, ">= 1");
  if (shifts_x.empty()) violated("shifts_x.size()", 0, ">= 1");
  for (double s : scales) {
    if (!(s >= 0.25 && s <= 4.0)) violated("scales[]", s, "in [0.25, 4]");
  }
  for (double s : shifts_y) {
    if (!(std::abs(s) <= 1.0)) violated("shifts_y[]", s, "in [-1, 1]");
  }
  for (double s : shifts_x) {
    if (!(std::abs(s) <= 1.0)) violated("shifts_x[]", s, "in [-1, 1]");
  }
  if (!(height_per_width >= 0.5 && height_per_width <= 10.0))
    violated("height_per_width", height_per_width, "in [0.5, 10]");
  if (count() > 64) violated("count()", count(), "<= 64 candidates");
}

std::vector<cv::Rect2d> CandidateBoxes(const cv::Rect2d& box, const CandidateOptions& o) {
  const double cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  std::vector<cv::Rect2d> out;
  out.reserve(o.count());
  for (double scale : o.scales) {
    const double h = box.height * scale, w = h / o.height_per_width;
    for (double sy : o.shifts_y) {
      for (double sx : o.shifts_x) {
        const double x = cx + sx * w, y = cy + sy * h;
        out.emplace_back(x - w / 2, y - h / 2, w, h);
      }
    }
  }
  return out;
}

}  // namespace stereoped::verifier
