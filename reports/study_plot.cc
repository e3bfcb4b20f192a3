#include "reports/study_plot.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stereoped::reports {

PlotRequest ParameterPlot(const std::string& png_path, const std::string& title,
                          const std::string& subtitle, const std::string& x_label,
                          const std::vector<double>& x, const std::vector<ParameterPanel>& panels) {
  if (x.empty()) throw std::invalid_argument("ParameterPlot: no parameter values");
  if (panels.empty()) throw std::invalid_argument("ParameterPlot: no panels");
  nlohmann::json spec = {{"kind", "parameter"},
                         {"png", png_path},
                         {"title", title},
                         {"subtitle", subtitle},
                         {"x_label", x_label},
                         {"x", x},
                         {"panels", nlohmann::json::array()}};
  for (const ParameterPanel& p : panels) {
    if (!std::isfinite(p.y_min) || !std::isfinite(p.y_max) || !(p.y_max > p.y_min)) {
      throw std::invalid_argument("ParameterPlot: panel '" + p.y_label +
                                  "' needs finite y_min < y_max");
    }
    nlohmann::json panel = {{"y_label", p.y_label},
                            {"y_range", {p.y_min, p.y_max}},
                            {"series", nlohmann::json::array()}};
    for (const ParameterSeries& s : p.series) {
      if (s.y.size() != x.size()) {
        throw std::invalid_argument("ParameterPlot: series '" + s.label + "' has " +
                                    std::to_string(s.y.size()) + " values for " +
                                    std::to_string(x.size()) + " parameter values");
      }
      nlohmann::json y = nlohmann::json::array();
      for (double v : s.y) y.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
      panel["series"].push_back({{"label", s.label}, {"y", y}});
    }
    spec["panels"].push_back(panel);
  }
  return {png_path, spec.dump(1)};
}

}  // namespace stereoped::reports
