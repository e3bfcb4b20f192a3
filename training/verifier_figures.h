#pragma once
// The figures that say how a verifier does on a labelled set, by the height of the people: ROC
// AUC and the miss rate at 10^-2 and 10^-3 false positives per window. Every band is measured
// against all the set's negatives (a background window has no person's height).

#include <optional>
#include <string>
#include <vector>

namespace stereoped::training {

struct HeightBand {
  std::string name;               // "50-80 px"
  double min_px = 0, max_px = 0;  // [min, max); max 0: no upper bound
};

// >= 50 px (all the evaluation counts), 50-80, 80-150, >= 150.
std::vector<HeightBand> DefaultHeightBands();

struct BandFigures {
  HeightBand band;
  int positives = 0, negatives = 0;
  double auc = 0;
  std::optional<double> miss_at_1e2, miss_at_1e3;  // empty: too few negatives or no positives
};

// heights: each sample's height (positives: the person's). Throws std::invalid_argument when the
// sizes differ.
std::vector<BandFigures> FiguresByHeight(const std::vector<float>& scores,
                                         const std::vector<float>& labels,
                                         const std::vector<double>& heights,
                                         const std::vector<HeightBand>& bands);

// A Markdown table of `rows` (one per band), named by `label` in its first column.
std::string FiguresTable(const std::vector<std::pair<std::string, std::vector<BandFigures>>>& rows);

}  // namespace stereoped::training
