#include "reports/plot.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "common/options_check.h"

namespace stereoped::reports {
using namespace stereoped::eval;  // NOLINT(google-build-using-namespace)
namespace {

// "label (LAMR xx.x %)": the legend says which run is better without reading the curves.
std::string LegendLabel(const PlotSeries& s) {
  char lamr[48];
  std::snprintf(lamr, sizeof(lamr), " (LAMR %.1f %%)", 100.0 * s.log_average_miss_rate);
  return s.label + lamr;
}

PlotRequest CurvePlot(const std::string& png_path, nlohmann::json spec,
                      const std::vector<PlotSeries>& series, bool miss_rate) {
  spec["kind"] = "curves";
  spec["png"] = png_path;
  spec["series"] = nlohmann::json::array();
  for (const PlotSeries& s : series) {
    nlohmann::json x = nlohmann::json::array(), y = nlohmann::json::array();
    for (const CurvePoint& p : s.curve) {
      x.push_back(p.fppi);
      y.push_back(miss_rate ? 1.0 - p.recall : p.recall);
    }
    spec["series"].push_back({{"label", LegendLabel(s)}, {"x", x}, {"y", y}});
  }
  return {png_path, spec.dump(1)};
}

}  // namespace

void PlotOptions::Check() const {
  const common::Violation violated("PlotOptions");
  if (!(fppi_min > 0)) violated("fppi_min", fppi_min, "> 0");
  if (!(fppi_max > fppi_min)) violated("fppi_max", fppi_max, "> fppi_min");
  if (!(linear_fppi_max > 0)) violated("linear_fppi_max", linear_fppi_max, "> 0");
  if (!(miss_rate_min > 0 && miss_rate_min < 1))
    violated("miss_rate_min", miss_rate_min, "in (0, 1)");
}

PlotSeries MakePlotSeries(const std::string& label, const EvaluationResult& result) {
  return {label, result.curve, result.log_average_miss_rate};
}

PlotRequest RecallVsFppiPlot(const std::string& png_path, const std::vector<PlotSeries>& series,
                             const std::string& subtitle, const PlotOptions& options) {
  options.Check();
  nlohmann::json spec = {
      {"title", "Recall vs. false positives per image"},
      {"subtitle", subtitle},
      {"x_label", options.recall_log_fppi ? "false positives per image (log scale)"
                                          : "false positives per image"},
      {"y_label", "recall"},
      {"x_log", options.recall_log_fppi},
      {"x_range", options.recall_log_fppi ? nlohmann::json{options.fppi_min, options.fppi_max}
                                          : nlohmann::json{0.0, options.linear_fppi_max}},
      {"y_range", {0.0, 1.0}}};
  return CurvePlot(png_path, spec, series, false);
}

PlotRequest MissRateVsFppiPlot(const std::string& png_path, const std::vector<PlotSeries>& series,
                               const std::string& subtitle, const PlotOptions& options) {
  options.Check();
  // The Caltech plots' miss-rate ticks, those inside the range.
  nlohmann::json ticks = {options.miss_rate_min};
  for (double v : {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.64, 0.8, 1.0}) {
    if (v > options.miss_rate_min * (1 + 1e-9)) ticks.push_back(v);
  }
  nlohmann::json spec = {{"title", "Miss rate vs. false positives per image"},
                         {"subtitle", subtitle},
                         {"x_label", "false positives per image (log scale)"},
                         {"y_label", "miss rate (log scale)"},
                         {"x_log", true},
                         {"y_log", true},
                         {"x_range", {options.fppi_min, options.fppi_max}},
                         {"y_range", {options.miss_rate_min, 1.0}},
                         {"y_ticks", ticks}};
  return CurvePlot(png_path, spec, series, true);
}

}  // namespace stereoped::reports
