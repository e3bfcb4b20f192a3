#include "reports/bar_plot.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stereoped::reports {

PlotRequest BarPlot(const std::string& png_path, const std::string& title,
                    const std::string& subtitle, const std::string& y_label,
                    const std::vector<Bar>& bars, const std::vector<ReferenceLine>& lines) {
  if (bars.empty()) throw std::invalid_argument("BarPlot: no bars");
  nlohmann::json spec = {{"kind", "bars"},
                         {"png", png_path},
                         {"title", title},
                         {"subtitle", subtitle},
                         {"y_label", y_label},
                         {"bars", nlohmann::json::array()},
                         {"lines", nlohmann::json::array()}};
  for (const Bar& b : bars) {
    spec["bars"].push_back(
        {{"label", b.label},
         {"value", std::isfinite(b.value) ? nlohmann::json(b.value) : nlohmann::json()},
         {"group", b.group}});
  }
  for (const ReferenceLine& l : lines) {
    if (!std::isfinite(l.y)) {
      throw std::invalid_argument("BarPlot: reference line '" + l.label + "' is not finite");
    }
    spec["lines"].push_back({{"label", l.label}, {"y", l.y}});
  }
  return {png_path, spec.dump(1)};
}

}  // namespace stereoped::reports
