#include "reports/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace stereoped::reports {
using namespace stereoped::io;    // NOLINT(google-build-using-namespace)
using namespace stereoped::eval;  // NOLINT(google-build-using-namespace)
namespace {

void Violated(const std::string& field, double value, const std::string& constraint) {
  std::ostringstream v;
  v << value;
  throw std::invalid_argument("PlotOptions::" + field + " = " + v.str() +
                              ". Violated constraint: " + constraint);
}

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kMinorGrid(242, 242, 242);
const cv::Scalar kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// One axis: a value range mapped linearly or logarithmically onto a pixel range.
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;
  double p_lo = 0, p_hi = 1;  // pixels of lo and hi (p_hi < p_lo for a vertical axis)

  double Fraction(double v) const {
    if (log) {
      // Values <= 0 (FPPI 0) sit on the lower edge: "below the range".
      const double lv = v > 0 ? std::log10(v) : std::log10(lo);
      return (lv - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    }
    return (v - lo) / (hi - lo);
  }
  double ToPixel(double v) const { return p_lo + Fraction(v) * (p_hi - p_lo); }
};

struct Tick {
  double value;
  std::string label;  // empty: a minor tick (grid line only)
};

std::string Format(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%g", v);
  return s;
}

std::vector<Tick> LogTicks(double lo, double hi) {
  std::vector<Tick> ticks;
  for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= std::ceil(std::log10(hi)); ++e) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      ticks.push_back({v, m == 1 ? Format(v) : std::string()});
    }
  }
  return ticks;
}

std::vector<Tick> LinearTicks(double lo, double hi, double step) {
  std::vector<Tick> ticks;
  for (int i = 0;; ++i) {
    const double v = lo + i * step;
    if (v > hi + 1e-9 * step) break;
    char s[32];
    std::snprintf(s, sizeof(s), step < 1 ? "%.1f" : "%g", v);
    ticks.push_back({v, s});
  }
  return ticks;
}

void PutText(cv::Mat* img, const std::string& text, cv::Point org, double scale, int thickness,
             const cv::Scalar& color = kBlack) {
  cv::putText(*img, text, org, kFont, scale, color, thickness, cv::LINE_AA);
}

cv::Size TextSize(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

// Text centred horizontally on `center_x` with its baseline at `y`.
void PutCentred(cv::Mat* img, const std::string& text, int center_x, int y, double scale,
                int thickness) {
  PutText(img, text, {center_x - TextSize(text, scale, thickness).width / 2, y}, scale, thickness);
}

// Text rotated 90 degrees counter-clockwise, centred on `center`.
void PutVertical(cv::Mat* img, const std::string& text, cv::Point center, double scale,
                 int thickness) {
  const cv::Size size = TextSize(text, scale, thickness);
  cv::Mat strip(size.height + 10, size.width + 4, CV_8UC3, kWhite);
  PutText(&strip, text, {2, size.height + 4}, scale, thickness);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect roi(center.x - rotated.cols / 2, center.y - rotated.rows / 2, rotated.cols,
                     rotated.rows);
  if ((roi & cv::Rect(0, 0, img->cols, img->rows)) == roi) rotated.copyTo((*img)(roi));
}

enum class LegendCorner { kTopLeft, kBottomLeft, kTopRight, kBottomRight };

struct Chart {
  std::string title;
  std::string subtitle;
  std::string x_label;
  std::string y_label;
  Axis x, y;
  std::vector<Tick> x_ticks, y_ticks;
  LegendCorner legend = LegendCorner::kTopLeft;  // preferred; another if curves lie under it
};

cv::Point2d ToPixel(const Chart& c, double xv, double yv) {
  return {c.x.ToPixel(xv), c.y.ToPixel(yv)};
}

// The staircase through the curve's points (a new threshold first moves right by its false
// positives, then up by its true positives), clipped to the plot area.
void DrawCurve(cv::Mat* img, const Chart& chart, const cv::Rect& area,
               const std::vector<cv::Point2d>& points, const cv::Scalar& color, int thickness) {
  if (points.empty()) return;  // a zero curve: nothing to draw (the legend still names it)
  std::vector<cv::Point2d> stairs;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) stairs.push_back({points[i].x, points[i - 1].y});
    stairs.push_back(points[i]);
  }
  constexpr int kShift = 4;  // sub-pixel precision of cv::line
  const auto fixed = [&](const cv::Point2d& p) {
    const cv::Point2d px = ToPixel(chart, p.x, p.y);
    const auto clampi = [](double v) { return static_cast<int>(std::clamp(v, -1e6, 1e6) * 16); };
    return cv::Point(clampi(px.x), clampi(px.y));
  };
  const cv::Rect area16(area.x * 16, area.y * 16, area.width * 16 + 1, area.height * 16 + 1);
  if (stairs.size() == 1) {
    cv::Point p = fixed(stairs[0]);
    if (area16.contains(p)) cv::circle(*img, p, 3 * 16, color, cv::FILLED, cv::LINE_AA, kShift);
    return;
  }
  // Clipped segments that join are drawn as one polyline: separate anti-aliased segments would
  // leave darker dots at every joint.
  std::vector<std::vector<cv::Point>> runs;
  for (size_t i = 1; i < stairs.size(); ++i) {
    cv::Point a = fixed(stairs[i - 1]);
    cv::Point b = fixed(stairs[i]);
    if (!cv::clipLine(area16, a, b)) continue;
    if (runs.empty() || runs.back().back() != a) runs.push_back({a});
    if (b == a) continue;
    std::vector<cv::Point>& run = runs.back();
    // A joint in the middle of a straight stretch would show as a dot: extend the stretch.
    const size_t n = run.size();
    if (n >= 2 && ((run[n - 2].x == run[n - 1].x && run[n - 1].x == b.x) ||
                   (run[n - 2].y == run[n - 1].y && run[n - 1].y == b.y))) {
      run[n - 1] = b;
    } else {
      run.push_back(b);
    }
  }
  cv::polylines(*img, runs, false, color, thickness, cv::LINE_AA, kShift);
  // The curve's last point (every detection kept) is marked: where the run ends.
  cv::Point end = fixed(stairs.back());
  if (area16.contains(end)) cv::circle(*img, end, 4 * 16, color, cv::FILLED, cv::LINE_AA, kShift);
}

cv::Mat Render(const Chart& base, const std::vector<PlotSeries>& series,
               const std::vector<std::vector<cv::Point2d>>& points, const PlotOptions& o) {
  cv::Mat img(o.height_px, o.width_px, CV_8UC3, kWhite);
  const int left = 90, right = 30, top = base.subtitle.empty() ? 55 : 75, bottom = 70;
  const cv::Rect area(left, top, o.width_px - left - right, o.height_px - top - bottom);
  Chart c = base;
  c.x.p_lo = area.x;
  c.x.p_hi = area.x + area.width;
  c.y.p_lo = area.y + area.height;
  c.y.p_hi = area.y;

  // Grid (minor ticks lighter), then the frame and tick labels.
  for (const Tick& t : c.x_ticks) {
    const int px = static_cast<int>(std::lround(c.x.ToPixel(t.value)));
    cv::line(img, {px, area.y}, {px, area.y + area.height}, t.label.empty() ? kMinorGrid : kGrid,
             1);
  }
  for (const Tick& t : c.y_ticks) {
    const int py = static_cast<int>(std::lround(c.y.ToPixel(t.value)));
    cv::line(img, {area.x, py}, {area.x + area.width, py}, t.label.empty() ? kMinorGrid : kGrid, 1);
  }
  for (const Tick& t : c.x_ticks) {
    const int px = static_cast<int>(std::lround(c.x.ToPixel(t.value)));
    const int len = t.label.empty() ? 4 : 7;
    cv::line(img, {px, area.y + area.height}, {px, area.y + area.height + len}, kBlack, 1);
    if (!t.label.empty()) PutCentred(&img, t.label, px, area.y + area.height + 24, 0.5, 1);
  }
  for (const Tick& t : c.y_ticks) {
    const int py = static_cast<int>(std::lround(c.y.ToPixel(t.value)));
    const int len = t.label.empty() ? 4 : 7;
    cv::line(img, {area.x - len, py}, {area.x, py}, kBlack, 1);
    if (!t.label.empty()) {
      const cv::Size s = TextSize(t.label, 0.5, 1);
      PutText(&img, t.label, {area.x - 10 - s.width, py + s.height / 2}, 0.5, 1);
    }
  }
  cv::rectangle(img, area, kBlack, 1);
  PutCentred(&img, c.x_label, area.x + area.width / 2, o.height_px - 18, 0.6, 1);
  PutVertical(&img, c.y_label, {22, area.y + area.height / 2}, 0.6, 1);
  PutCentred(&img, c.title, o.width_px / 2, 30, 0.75, 2);
  if (!c.subtitle.empty()) PutCentred(&img, c.subtitle, o.width_px / 2, 55, 0.5, 1);

  // The curves are also drawn into a mask, so that the legend can go where it hides least.
  cv::Mat curve_mask(img.size(), CV_8UC3, cv::Scalar::all(0));
  for (size_t i = 0; i < series.size(); ++i) {
    DrawCurve(&img, c, area, points[i], SeriesColor(i), o.line_thickness_px);
    DrawCurve(&curve_mask, c, area, points[i], kWhite, o.line_thickness_px);
  }
  cv::cvtColor(curve_mask, curve_mask, cv::COLOR_BGR2GRAY);

  // Legend: one line per run, "label (LAMR xx.x %)", in a boxed corner of the plot area.
  if (!series.empty()) {
    std::vector<std::string> lines;
    int text_w = 0;
    for (const PlotSeries& s : series) {
      char lamr[48];
      std::snprintf(lamr, sizeof(lamr), "  (LAMR %.1f %%)", 100.0 * s.log_average_miss_rate);
      lines.push_back(s.label + lamr);
      text_w = std::max(text_w, TextSize(lines.back(), 0.5, 1).width);
    }
    const int row_h = 22, swatch = 28, pad = 10;
    const cv::Size box(pad + swatch + 8 + text_w + pad,
                       pad + row_h * static_cast<int>(lines.size()) + 2);
    const auto corner_origin = [&](LegendCorner corner) {
      const bool left_side =
          corner == LegendCorner::kTopLeft || corner == LegendCorner::kBottomLeft;
      const bool top_side = corner == LegendCorner::kTopLeft || corner == LegendCorner::kTopRight;
      return cv::Point(left_side ? area.x + 12 : area.x + area.width - 12 - box.width,
                       top_side ? area.y + 12 : area.y + area.height - 12 - box.height);
    };
    const cv::Rect inside(0, 0, img.cols, img.rows);
    const auto hidden = [&](LegendCorner corner) {
      return cv::countNonZero(curve_mask(cv::Rect(corner_origin(corner), box) & inside));
    };
    LegendCorner best = c.legend;
    for (LegendCorner corner : {LegendCorner::kTopLeft, LegendCorner::kBottomLeft,
                                LegendCorner::kTopRight, LegendCorner::kBottomRight}) {
      if (hidden(corner) < hidden(best)) best = corner;
    }
    const cv::Point origin = corner_origin(best);
    const cv::Rect legend(origin, box);
    cv::Mat roi = img(legend & cv::Rect(0, 0, img.cols, img.rows));
    cv::addWeighted(roi, 0.15, cv::Mat(roi.size(), roi.type(), kWhite), 0.85, 0.0, roi);
    cv::rectangle(img, legend, cv::Scalar(150, 150, 150), 1);
    for (size_t i = 0; i < lines.size(); ++i) {
      const int y = origin.y + pad + row_h * static_cast<int>(i) + row_h / 2;
      cv::line(img, {origin.x + pad, y}, {origin.x + pad + swatch, y}, SeriesColor(i),
               o.line_thickness_px + 1, cv::LINE_AA);
      PutText(&img, lines[i], {origin.x + pad + swatch + 8, y + 5}, 0.5, 1);
    }
  }
  return img;
}

}  // namespace

void PlotOptions::Check() const {
  if (width_px < 300 || width_px > 8000) Violated("width_px", width_px, "in [300, 8000]");
  if (height_px < 250 || height_px > 8000) Violated("height_px", height_px, "in [250, 8000]");
  if (!(fppi_min > 0)) Violated("fppi_min", fppi_min, "> 0");
  if (!(fppi_max > fppi_min)) Violated("fppi_max", fppi_max, "> fppi_min");
  if (!(linear_fppi_max > 0)) Violated("linear_fppi_max", linear_fppi_max, "> 0");
  if (!(miss_rate_min > 0 && miss_rate_min < 1))
    Violated("miss_rate_min", miss_rate_min, "in (0, 1)");
  if (line_thickness_px < 1 || line_thickness_px > 10) {
    Violated("line_thickness_px", line_thickness_px, "in [1, 10]");
  }
}

cv::Scalar SeriesColor(size_t index) {
  // Matplotlib's "tab10" palette (BGR): distinct, and readable on white.
  static const cv::Scalar kPalette[] = {
      {180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  return kPalette[index % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

PlotSeries MakePlotSeries(const std::string& label, const EvaluationResult& result) {
  return {label, result.curve, result.log_average_miss_rate};
}

cv::Mat PlotRecallVsFppi(const std::vector<PlotSeries>& series, const std::string& subtitle,
                         const PlotOptions& options) {
  options.Check();
  Chart c;
  c.title = "Recall vs. false positives per image";
  c.subtitle = subtitle;
  c.x_label = options.recall_log_fppi ? "false positives per image (log scale)"
                                      : "false positives per image";
  c.y_label = "recall";
  if (options.recall_log_fppi) {
    c.x = {true, options.fppi_min, options.fppi_max};
    c.x_ticks = LogTicks(options.fppi_min, options.fppi_max);
  } else {
    c.x = {false, 0.0, options.linear_fppi_max};
    c.x_ticks = LinearTicks(0.0, options.linear_fppi_max, options.linear_fppi_max > 3 ? 1.0 : 0.5);
  }
  c.y = {false, 0.0, 1.0};
  c.y_ticks = LinearTicks(0.0, 1.0, 0.1);
  c.legend = LegendCorner::kTopLeft;
  std::vector<std::vector<cv::Point2d>> points;
  for (const PlotSeries& s : series) {
    points.emplace_back();
    for (const CurvePoint& p : s.curve) points.back().push_back({p.fppi, p.recall});
  }
  return Render(c, series, points, options);
}

cv::Mat PlotMissRateVsFppi(const std::vector<PlotSeries>& series, const std::string& subtitle,
                           const PlotOptions& options) {
  options.Check();
  Chart c;
  c.title = "Miss rate vs. false positives per image";
  c.subtitle = subtitle;
  c.x_label = "false positives per image (log scale)";
  c.y_label = "miss rate (log scale)";
  c.x = {true, options.fppi_min, options.fppi_max};
  c.x_ticks = LogTicks(options.fppi_min, options.fppi_max);
  c.y = {true, options.miss_rate_min, 1.0};
  // The Caltech plots' miss-rate ticks, those inside the range.
  for (double v : {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.64, 0.8, 1.0}) {
    if (v >= options.miss_rate_min * (1 - 1e-9)) c.y_ticks.push_back({v, Format(v)});
  }
  if (c.y_ticks.empty() || c.y_ticks.front().value > options.miss_rate_min * (1 + 1e-9)) {
    c.y_ticks.insert(c.y_ticks.begin(), {options.miss_rate_min, Format(options.miss_rate_min)});
  }
  c.legend = LegendCorner::kBottomLeft;
  std::vector<std::vector<cv::Point2d>> points;
  for (const PlotSeries& s : series) {
    points.emplace_back();
    for (const CurvePoint& p : s.curve) points.back().push_back({p.fppi, 1.0 - p.recall});
  }
  return Render(c, series, points, options);
}

}  // namespace stereoped::reports
