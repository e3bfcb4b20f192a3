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

}  // namespace stereoped::verifier
