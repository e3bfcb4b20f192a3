#include "training/box_jitter.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/options_check.h"

namespace stereoped::training {

void BoxJitter::Check() const {
  const common::Violation violated("BoxJitter");
  for (const auto& [name, v] : {std::pair<const char*, double>{"mean_dx", mean_dx},
                                {"mean_dy", mean_dy},
                                {"mean_log_scale", mean_log_scale}}) {
    if (!(std::abs(v) <= 0.5)) violated(name, v, "in [-0.5, 0.5]");
  }
  for (const auto& [name, v] : {std::pair<const char*, double>{"sd_dx", sd_dx},
                                {"sd_dy", sd_dy},
                                {"sd_log_scale", sd_log_scale}}) {
    if (!(v >= 0 && v <= 0.5)) violated(name, v, "in [0, 0.5]");
  }
}

cv::Rect2d AtAspect(const cv::Rect2d& box, double height_per_width) {
  const double w = box.height / height_per_width;
  return {box.x + box.width / 2 - w / 2, box.y, w, box.height};
}

BoxJitter MeasureBoxJitter(const std::vector<RunCandidate>& candidates, const BoxJitter& fallback,
                           int min_matches, double min_sd) {
  std::vector<double> dx, dy, ls;
  for (const RunCandidate& c : candidates) {
    if (c.label < 0.5f || !(c.person.height > 0) || !(c.box.height > 0)) continue;
    const double h = c.person.height;
    dx.push_back((c.box.x + c.box.width / 2 - (c.person.x + c.person.width / 2)) / h);
    dy.push_back((c.box.y + c.box.height / 2 - (c.person.y + c.person.height / 2)) / h);
    ls.push_back(std::log(c.box.height / h));
  }
  if (static_cast<int>(dx.size()) < std::max(min_matches, 2)) return fallback;
  auto mean_sd = [min_sd](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x;
    m /= v.size();
    for (double x : v) s += (x - m) * (x - m);
    // Clamped to the range BoxJitter::Check accepts: a wild candidate stays a wide spread.
    return std::pair<double, double>(std::clamp(m, -0.5, 0.5),
                                     std::clamp(std::sqrt(s / (v.size() - 1)), min_sd, 0.5));
  };
  BoxJitter j;
  std::tie(j.mean_dx, j.sd_dx) = mean_sd(dx);
  std::tie(j.mean_dy, j.sd_dy) = mean_sd(dy);
  std::tie(j.mean_log_scale, j.sd_log_scale) = mean_sd(ls);
  j.measured_from = static_cast<int>(dx.size());
  return j;
}

}  // namespace stereoped::training
