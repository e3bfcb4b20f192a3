#pragma once
// A parameter study's plot (the paper's Fig. 6: log-average miss rate and silhouette score
// against the number of templates K): one or more stacked panels sharing the parameter axis,
// each with its own y range and a labelled line per series; drawn by matplotlib
// (reports/matplotlib_plots.h).

#include <string>
#include <vector>

#include "reports/matplotlib_plots.h"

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

// Throws std::invalid_argument when x or panels is empty, a series' length differs from x's,
// or a panel's y range is empty or not finite.
PlotRequest ParameterPlot(const std::string& png_path, const std::string& title,
                          const std::string& subtitle, const std::string& x_label,
                          const std::vector<double>& x, const std::vector<ParameterPanel>& panels);

}  // namespace stereoped::reports
