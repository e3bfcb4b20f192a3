#include "detector/score_calibration.h"

#include <algorithm>
#include <cmath>

namespace stereoped::detector {

ScoreCalibration FitScoreCalibration(const std::vector<double>& distances,
                                     const std::vector<bool>& is_person) {
  ScoreCalibration c;
  int positives = 0;
  for (bool p : is_person) positives += p;
  const int n = static_cast<int>(distances.size());
  const int negatives = n - positives;
  if (positives == 0 || negatives == 0) return c;
  // Platt's targets: (N+ + 1) / (N+ + 2) and 1 / (N- + 2) instead of 1 and 0, so that a few
  // separable training windows give a finite, honest slope instead of a step.
  const double target_pos = (positives + 1.0) / (positives + 2.0);
  const double target_neg = 1.0 / (negatives + 2.0);
  double b0 = c.bias, b1 = c.slope;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double g0 = 0, g1 = 0, h00 = 1e-12, h01 = 0, h11 = 1e-12;
    for (int i = 0; i < n; ++i) {
      const double x = distances[i];
      const double p = 1.0 / (1.0 + std::exp(-(b0 + b1 * x)));
      const double e = p - (is_person[i] ? target_pos : target_neg);
      const double w = std::max(p * (1 - p), 1e-12);
      g0 += e;
      g1 += e * x;
      h00 += w;
      h01 += w * x;
      h11 += w * x * x;
    }
    const double det = h00 * h11 - h01 * h01;
    if (!(std::abs(det) > 1e-18)) break;
    double d0 = (h11 * g0 - h01 * g1) / det, d1 = (h00 * g1 - h01 * g0) / det;
    // Damped Newton: never move the logit by more than a few units per step.
    const double step = std::max(std::abs(d0), std::abs(d1) * 0.1);
    if (step > 5.0) {
      d0 *= 5.0 / step;
      d1 *= 5.0 / step;
    }
    b0 -= d0;
    b1 -= d1;
    if (std::abs(d0) + std::abs(d1) < 1e-10) break;
  }
  if (std::isfinite(b0) && std::isfinite(b1) && b1 < 0) {
    c.bias = b0;
    c.slope = b1;
    c.fitted = true;
  }
  return c;
}

}  // namespace stereoped::detector
