#pragma once
// A bar chart of one value per item (e.g. calibrate's RMS reprojection error per pair), the bars
// coloured by group (used, stands out, ...), with labelled horizontal reference lines (the
// median, a threshold); drawn by matplotlib (reports/matplotlib_plots.h).

#include <string>
#include <vector>

#include "reports/matplotlib_plots.h"

namespace stereoped::reports {

struct Bar {
  std::string label;   // under the bar
  double value = 0.0;  // not finite: no bar, the item is marked "no value" (e.g. skipped)
  std::string group;   // the legend entry; groups get their colours in order of first use
};

struct ReferenceLine {
  std::string label;  // in the legend, e.g. "median 0.19 px"
  double y = 0.0;
};

// Throws std::invalid_argument when there are no bars or a reference line is not finite.
PlotRequest BarPlot(const std::string& png_path, const std::string& title,
                    const std::string& subtitle, const std::string& y_label,
                    const std::vector<Bar>& bars, const std::vector<ReferenceLine>& lines);

}  // namespace stereoped::reports
