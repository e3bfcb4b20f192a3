#pragma once
// Figures of a binary classifier on a labelled set: accuracy at a threshold, ROC AUC, and the
// miss rate at a false-positive rate (per window, as Dalal & Triggs report a window classifier).

#include <optional>
#include <vector>

namespace stereoped::eval {

// The area under the ROC curve: the probability that a random positive scores above a random
// negative, ties counting one half. Labels are 0 or 1; 0.5 when a class is missing.
double RocAuc(const std::vector<float>& scores, const std::vector<float>& labels);
// The fraction of samples with (score >= threshold) == (label == 1).
double Accuracy(const std::vector<float>& scores, const std::vector<float>& labels,
                double threshold = 0.5);

// The fraction of positives a threshold misses when it lets through at most `fppw` of the
// negatives (false positives per window): the threshold is the lowest score above which at most
// floor(fppw * negatives) negatives lie, and positives at or below it are missed. Empty when
// there are no positives, or too few negatives for the rate to mean anything
// (fewer than 1 / fppw).
std::optional<double> MissRateAtFppw(const std::vector<float>& scores,
                                     const std::vector<float>& labels, double fppw);

}  // namespace stereoped::eval
