#pragma once
// Plots are drawn by matplotlib (Debian's python3-matplotlib) from JSON specs: the commands
// build a PlotRequest per plot (reports/plot.h, reports/study_plot.h), and DrawPlots writes each
// spec beside its PNG and draws them all with one Python process running the project's
// plots/stereoped_plot.py (data/plots/ in the tree, share/stereoped/plots/ installed).

#include <string>
#include <vector>

namespace stereoped::reports {

struct PlotRequest {
  std::string png_path;
  std::string spec_json;  // what plots/stereoped_plot.py reads (its docstring has the format)
};

struct PlotsDrawn {
  int drawn = 0;        // PNGs written
  std::string problem;  // empty when every plot was drawn, else what went wrong
  std::string redraw;   // the command that draws the specs again (by hand, later)
};

// "<dir>/recall_fppi.plot.json" for "<dir>/recall_fppi.png".
std::string PlotSpecPath(const std::string& png_path);

// Writes each spec to PlotSpecPath (atomically), and removes an earlier run's PNG of it: the
// plots' data without drawing them (no Python started). Throws std::runtime_error when a spec
// cannot be written.
void WritePlotSpecs(const std::vector<PlotRequest>& plots);

// Writes each spec as WritePlotSpecs does and draws the PNGs, each written whole or not
// at all. The interpreter is $STEREOPED_PYTHON when set, else /usr/bin/python3, then python3 on the
// PATH. A missing interpreter, missing matplotlib, a failing script or one that runs longer than
// `timeout_s` (killed) is not an exception: `problem` says which (the specs stay for `redraw`).
// Throws std::runtime_error only when a spec cannot be written, or the script cannot be found.
PlotsDrawn DrawPlots(const std::vector<PlotRequest>& plots, double timeout_s = 120.0);

}  // namespace stereoped::reports
