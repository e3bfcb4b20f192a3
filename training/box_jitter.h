#pragma once
// The error of the frame loop's verifier box: where the window the verifier scores lies against
// the person it is about, measured on the candidates that match annotated people. Positives are
// rendered with it (positive_rendering.h), so that jointDeep learns people as the frame loop
// shows them, not as a crop centred by hand.

#include <vector>

#include "training/run_candidates.h"

namespace stereoped::training {

// The verifier box relative to the person's 3:1 box (AtAspect(annotation, 3)), both measured
// on the person's height h: centre offset (dx, dy) / h and log(height ratio). Drawn as normals
// truncated at 2.5 standard deviations. The defaults are what MeasureBoxJitter gives on the
// default run's 15 matched candidates of Bahnhof 1-5 (scripts/train_models.sh): the verifier's
// window is ~4 % shorter than the annotated box and off by 2 % of the height; train-verifier
// measures them again on its own fitting runs when it has annotated ones.
struct BoxJitter {
  double mean_dx = 0.011, sd_dx = 0.020;
  double mean_dy = 0.002, sd_dy = 0.024;
  double mean_log_scale = -0.038, sd_log_scale = 0.058;
  int measured_from = 0;  // matched candidates behind the figures (0: the defaults)

  void Check() const;
};

// The person's box at the verifier's 3:1 aspect, about its centre.
cv::Rect2d AtAspect(const cv::Rect2d& box, double height_per_width);

// The jitter of the positives of `candidates` (label 1, with their person). With fewer than
// `min_matches` of them, `fallback` is returned unchanged. Each standard deviation is at least
// `min_sd` (a handful of matches can agree by chance).
BoxJitter MeasureBoxJitter(const std::vector<RunCandidate>& candidates, const BoxJitter& fallback,
                           int min_matches = 5, double min_sd = 0.02);

}  // namespace stereoped::training
