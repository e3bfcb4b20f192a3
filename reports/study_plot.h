#pragma once
// A parameter study's plot (the paper's Fig. 6: log-average miss rate and silhouette score
// against the number of templates K): one or more stacked panels sharing the parameter axis,
// each with its own y range and a labelled line per series, drawn with OpenCV.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stereoped::reports {

struct ParameterSeries {
  std::string label;
  std::vector<double> y;  // one per parameter value; non-finite values are not drawn
};

struct ParameterPanel {
  std::string y_label;
  double y_min = 0.0;
  double y_max = 1.0;
  std::vector<ParameterSeries> series;
};

struct ParameterPlotOptions {
  // 900 px wide as the evaluation plots; 300 px per panel keeps two panels under 700 px.
  int width_px = 900;
  int panel_height_px = 300;
  // Throws std::invalid_argument("ParameterPlotOptions::field = v. Violated constraint: ...").
  void Check() const;
};

// CV_8UC3 BGR. Throws std::invalid_argument when x is empty, a series' length differs from x's,
// or a panel's y range is empty or not finite.
cv::Mat PlotAgainstParameter(const std::string& title, const std::string& subtitle,
                             const std::string& x_label, const std::vector<double>& x,
                             const std::vector<ParameterPanel>& panels,
                             const ParameterPlotOptions& options = ParameterPlotOptions{});

}  // namespace stereoped::reports
