#include "eval/binary_metrics.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace stereoped::eval {

double RocAuc(const std::vector<float>& scores, const std::vector<float>& labels) {
  if (scores.size() != labels.size()) throw std::invalid_argument("RocAuc: sizes differ");
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  // Mann-Whitney: the sum of the positives' ranks (ties get their mean rank).
  double positive_rank_sum = 0, positives = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mean_rank = (i + 1 + j) / 2.0;  // ranks i+1 .. j
    for (size_t k = i; k < j; ++k) {
      if (labels[order[k]] > 0.5f) {
        positive_rank_sum += mean_rank;
        positives += 1;
      }
    }
    i = j;
  }
  const double negatives = static_cast<double>(scores.size()) - positives;
  if (positives == 0 || negatives == 0) return 0.5;
  return (positive_rank_sum - positives * (positives + 1) / 2) / (positives * negatives);
}

double Accuracy(const std::vector<float>& scores, const std::vector<float>& labels,
                double threshold) {
  if (scores.size() != labels.size()) throw std::invalid_argument("Accuracy: sizes differ");
  if (scores.empty()) return 0;
  size_t right = 0;
  for (size_t i = 0; i < scores.size(); ++i) {
    right += ((scores[i] >= threshold) == (labels[i] > 0.5f)) ? 1 : 0;
  }
  return static_cast<double>(right) / scores.size();
}

}  // namespace stereoped::eval
