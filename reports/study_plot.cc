#include "reports/study_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "reports/plot.h"

namespace stereoped::reports {
using namespace stereoped::io;    // NOLINT(google-build-using-namespace)
using namespace stereoped::eval;  // NOLINT(google-build-using-namespace)
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string Number(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.3g", v);
  return s;
}

void Text(cv::Mat* img, const std::string& text, cv::Point at, double scale, int thickness = 1,
          const cv::Scalar& colour = kBlack) {
  cv::putText(*img, text, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

int TextWidth(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline).width;
}

}  // namespace

void ParameterPlotOptions::Check() const {
  if (width_px < 300) {
    throw std::invalid_argument("ParameterPlotOptions::width_px = " + std::to_string(width_px) +
                                ". Violated constraint: >= 300");
  }
  if (panel_height_px < 150) {
    throw std::invalid_argument("ParameterPlotOptions::panel_height_px = " +
                                std::to_string(panel_height_px) + ". Violated constraint: >= 150");
  }
}

cv::Mat PlotAgainstParameter(const std::string& title, const std::string& subtitle,
                             const std::string& x_label, const std::vector<double>& x,
                             const std::vector<ParameterPanel>& panels,
                             const ParameterPlotOptions& options) {
  options.Check();
  if (x.empty()) throw std::invalid_argument("PlotAgainstParameter: no parameter values");
  for (const ParameterPanel& p : panels) {
    if (!std::isfinite(p.y_min) || !std::isfinite(p.y_max) || !(p.y_max > p.y_min)) {
      throw std::invalid_argument("PlotAgainstParameter: panel '" + p.y_label +
                                  "' needs finite y_min < y_max");
    }
    for (const ParameterSeries& s : p.series) {
      if (s.y.size() != x.size()) {
        throw std::invalid_argument("PlotAgainstParameter: series '" + s.label + "' has " +
                                    std::to_string(s.y.size()) + " values for " +
                                    std::to_string(x.size()) + " parameter values");
      }
    }
  }
  const int header = 70, footer = 55, left = 90, right = 30, gap = 25;
  const int n = static_cast<int>(panels.size());
  const int height = header + footer + n * options.panel_height_px + std::max(0, n - 1) * gap;
  cv::Mat img(height, options.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(&img, title, {(options.width_px - TextWidth(title, 0.8, 2)) / 2, 30}, 0.8, 2);
  Text(&img, subtitle, {(options.width_px - TextWidth(subtitle, 0.5)) / 2, 55}, 0.5);

  const double x_lo = *std::min_element(x.begin(), x.end());
  const double x_hi = *std::max_element(x.begin(), x.end());
  const double x_pad = x_hi > x_lo ? 0.05 * (x_hi - x_lo) : 0.5;
  const int plot_w = options.width_px - left - right;
  auto px = [&](double v) {
    return left +
           static_cast<int>(std::lround((v - (x_lo - x_pad)) / (x_hi - x_lo + 2 * x_pad) * plot_w));
  };
  for (int p = 0; p < n; ++p) {
    const ParameterPanel& panel = panels[p];
    const int top = header + p * (options.panel_height_px + gap);
    const int bottom = top + options.panel_height_px;
    auto py = [&](double v) {
      const double t = (v - panel.y_min) / (panel.y_max - panel.y_min);
      return bottom - static_cast<int>(std::lround(t * options.panel_height_px));
    };
    for (int i = 0; i <= 5; ++i) {
      const double v = panel.y_min + i * (panel.y_max - panel.y_min) / 5;
      cv::line(img, {left, py(v)}, {left + plot_w, py(v)}, kGrid, 1);
      const std::string label = Number(v);
      Text(&img, label, {left - 8 - TextWidth(label, 0.45), py(v) + 5}, 0.45);
    }
    for (double v : x) {
      cv::line(img, {px(v), top}, {px(v), bottom}, kGrid, 1);
      if (p == n - 1)
        Text(&img, Number(v), {px(v) - TextWidth(Number(v), 0.5) / 2, bottom + 20}, 0.5);
    }
    cv::rectangle(img, {left, top}, {left + plot_w, bottom}, kBlack, 1);
    // The y label, rotated: drawn on its own strip and turned by 90 degrees.
    const int tw = TextWidth(panel.y_label, 0.55) + 4;
    cv::Mat strip(24, tw, CV_8UC3, cv::Scalar(255, 255, 255));
    Text(&strip, panel.y_label, {2, 17}, 0.55);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int ry = std::max(0, (top + bottom - rotated.rows) / 2);
    if (ry + rotated.rows <= img.rows)
      rotated.copyTo(img(cv::Rect(8, ry, rotated.cols, rotated.rows)));

    int legend_y = top + 22;
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const ParameterSeries& series = panel.series[s];
      const cv::Scalar colour = SeriesColor(s);
      std::vector<cv::Point> points;
      for (size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(series.y[i])) continue;
        const double v = std::clamp(series.y[i], panel.y_min, panel.y_max);
        points.push_back({px(x[i]), py(v)});
        Text(&img, Number(series.y[i]), {points.back().x + 6, points.back().y - 8}, 0.45, 1,
             colour);
      }
      if (points.size() > 1) cv::polylines(img, points, false, colour, 2, cv::LINE_AA);
      for (const cv::Point& pt : points) cv::circle(img, pt, 5, colour, cv::FILLED, cv::LINE_AA);
      const int lx = left + plot_w - 12 - TextWidth(series.label, 0.5) - 30;
      cv::line(img, {lx, legend_y - 5}, {lx + 22, legend_y - 5}, colour, 3);
      Text(&img, series.label, {lx + 28, legend_y}, 0.5);
      legend_y += 22;
    }
  }
  Text(&img, x_label, {left + (plot_w - TextWidth(x_label, 0.6)) / 2, height - 12}, 0.6);
  return img;
}

}  // namespace stereoped::reports
