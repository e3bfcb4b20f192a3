#include "training/verifier_figures.h"

#include <fmt/format.h>

#include <stdexcept>

#include "eval/binary_metrics.h"

namespace stereoped::training {

std::vector<HeightBand> DefaultHeightBands() {
  return {{">= 50 px", 50, 0}, {"50-80 px", 50, 80}, {"80-150 px", 80, 150}, {">= 150 px", 150, 0}};
}

std::vector<BandFigures> FiguresByHeight(const std::vector<float>& scores,
                                         const std::vector<float>& labels,
                                         const std::vector<double>& heights,
                                         const std::vector<HeightBand>& bands) {
  if (scores.size() != labels.size() || scores.size() != heights.size()) {
    throw std::invalid_argument("FiguresByHeight: scores, labels and heights differ in size");
  }
  std::vector<BandFigures> out;
  for (const HeightBand& band : bands) {
    std::vector<float> s, l;
    BandFigures f;
    f.band = band;
    for (size_t i = 0; i < scores.size(); ++i) {
      const bool positive = labels[i] > 0.5f;
      if (positive && (heights[i] < band.min_px || (band.max_px > 0 && heights[i] >= band.max_px)))
        continue;
      s.push_back(scores[i]);
      l.push_back(labels[i]);
      (positive ? f.positives : f.negatives)++;
    }
    f.auc = eval::RocAuc(s, l);
    f.miss_at_1e2 = eval::MissRateAtFppw(s, l, 1e-2);
    f.miss_at_1e3 = eval::MissRateAtFppw(s, l, 1e-3);
    out.push_back(f);
  }
  return out;
}

std::string FiguresTable(
    const std::vector<std::pair<std::string, std::vector<BandFigures>>>& rows) {
  auto rate = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.3f}", *v) : std::string("-");
  };
  std::string t =
      "| verifier | people | positives / negatives | ROC AUC | miss at 1e-2 FPPW | miss at 1e-3 "
      "FPPW |\n| --- | --- | ---: | ---: | ---: | ---: |\n";
  for (const auto& [label, figures] : rows) {
    for (const BandFigures& f : figures) {
      const std::string auc =
          f.positives > 0 && f.negatives > 0 ? fmt::format("{:.4f}", f.auc) : "-";
      t += fmt::format("| {} | {} | {} / {} | {} | {} | {} |\n", label, f.band.name, f.positives,
                       f.negatives, auc, rate(f.miss_at_1e2), rate(f.miss_at_1e3));
    }
  }
  return t;
}

}  // namespace stereoped::training
