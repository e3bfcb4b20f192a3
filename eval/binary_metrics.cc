#include "eval/binary_metrics.h"

#include <algorithm>
#include <cmath>
#include <functional>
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

std::optional<double> MissRateAtFppw(const std::vector<float>& scores,
                                     const std::vector<float>& labels, double fppw) {
  if (scores.size() != labels.size()) throw std::invalid_argument("MissRateAtFppw: sizes differ");
  if (!(fppw > 0 && fppw < 1)) throw std::invalid_argument("MissRateAtFppw: fppw not in (0, 1)");
  std::vector<float> negatives, positives;
  for (size_t i = 0; i < scores.size(); ++i) {
    (labels[i] > 0.5f ? positives : negatives).push_back(scores[i]);
  }
  if (positives.empty() || negatives.size() * fppw < 1.0 - 1e-9) return std::nullopt;
  std::sort(negatives.begin(), negatives.end(), std::greater<float>());
  const size_t allowed = static_cast<size_t>(std::floor(negatives.size() * fppw + 1e-9));
  // Scores strictly above the threshold pass; the allowed-th highest negative is the threshold
  // (ties with it are held back as well).
  const float threshold = negatives[std::min(allowed, negatives.size() - 1)];
  size_t missed = 0;
  for (float p : positives) missed += p <= threshold ? 1 : 0;
  return static_cast<double>(missed) / positives.size();
}

}  // namespace stereoped::eval
