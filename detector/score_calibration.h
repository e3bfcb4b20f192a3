#pragma once
// Fits the bank's score mapping: a logistic regression of "is a person" on the template
// distance, so that a score is a probability and th_hard / th_soft mean what they say.
// Being monotonic, it never changes the ranking of detections (nor recall/FPPI curves).

#include <vector>

#include "detector/template_bank.h"

namespace stereoped::detector {

// `distances[i]` with `is_person[i]`. Needs both classes; otherwise returns the default
// (unfitted) calibration. Platt's smoothed targets keep separable data finite.
ScoreCalibration FitScoreCalibration(const std::vector<double>& distances,
                                     const std::vector<bool>& is_person);

}  // namespace stereoped::detector
