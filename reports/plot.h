#pragma once
// Evaluation plots: recall against false positives per image (the seed paper's axes) and miss
// rate against FPPI on log-log axes (the Caltech benchmark's), several runs per plot, each
// labelled with its log-average miss rate. Each is a PlotRequest: its data as JSON, drawn by
// matplotlib (reports/matplotlib_plots.h).

#include <string>
#include <vector>

#include "eval/evaluation.h"
#include "reports/matplotlib_plots.h"

namespace stereoped::reports {

struct PlotSeries {
  std::string label;
  std::vector<eval::CurvePoint> curve;  // as Evaluate() returns it (descending score)
  double log_average_miss_rate = 1.0;
};

// The series of an evaluation, labelled.
PlotSeries MakePlotSeries(const std::string& label, const eval::EvaluationResult& result);

struct PlotOptions {
  // FPPI axis range of both plots (log scale): 10^-2 is where the log-average miss rate starts,
  // 10^1 shows the curve's tail beyond its last reference point (10^0).
  double fppi_min = 0.01;
  double fppi_max = 10.0;
  // Recall plot: FPPI linear from 0 to linear_fppi_max (false, default) or on the log axis above
  // (true). Linear by default: the seed paper's axes, and with few frames (5 frames: FPPI moves
  // in steps of 0.2) a log axis leaves its left half empty and piles FPPI 0 onto the edge; the
  // miss-rate plot gives the log view. 2.5 shows the 2 FPPI point with some tail.
  bool recall_log_fppi = false;
  double linear_fppi_max = 2.5;
  // Miss-rate plot: the lowest miss rate shown (log axis up to 1); 0.05 as in the Caltech plots.
  double miss_rate_min = 0.05;

  // Throws std::invalid_argument("PlotOptions::field = v. Violated constraint: ...").
  void Check() const;
};

// `subtitle` (may be empty) is printed under the title, e.g. the annotation file and matching.
PlotRequest RecallVsFppiPlot(const std::string& png_path, const std::vector<PlotSeries>& series,
                             const std::string& subtitle,
                             const PlotOptions& options = PlotOptions{});
PlotRequest MissRateVsFppiPlot(const std::string& png_path, const std::vector<PlotSeries>& series,
                               const std::string& subtitle,
                               const PlotOptions& options = PlotOptions{});

}  // namespace stereoped::reports
