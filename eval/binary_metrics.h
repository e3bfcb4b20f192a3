#pragma once
// Figures of a binary classifier on a labelled set: accuracy at a threshold and ROC AUC.

#include <vector>

namespace stereoped::eval {

// The area under the ROC curve: the probability that a random positive scores above a random
// negative, ties counting one half. Labels are 0 or 1; 0.5 when a class is missing.
double RocAuc(const std::vector<float>& scores, const std::vector<float>& labels);
// The fraction of samples with (score >= threshold) == (label == 1).
double Accuracy(const std::vector<float>& scores, const std::vector<float>& labels,
                double threshold = 0.5);

}  // namespace stereoped::eval
