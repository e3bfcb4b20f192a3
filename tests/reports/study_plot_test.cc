#include "reports/study_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "reports/plot.h"

namespace stereoped::reports {
using namespace stereoped::io;    // NOLINT(google-build-using-namespace)
using namespace stereoped::eval;  // NOLINT(google-build-using-namespace)
namespace {

int CountColour(const cv::Mat& img, const cv::Scalar& bgr) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      n += p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2];
    }
  }
  return n;
}

TEST(StudyPlot, DrawsEveryPanelAndSeries) {
  const std::vector<double> k = {1, 2, 3};
  ParameterPanel a{"LAMR (%)", 0, 100, {{"min 50", {40, 30, 35}}, {"min 100", {10, 5, 8}}}};
  ParameterPanel b{"silhouette", 0, 0.5, {{"score", {std::nan(""), 0.3, 0.25}}}};
  const cv::Mat img = PlotAgainstParameter("t", "s", "K", k, {a, b});
  const cv::Mat one = PlotAgainstParameter("t", "s", "K", k, {a});
  EXPECT_EQ(img.cols, ParameterPlotOptions{}.width_px);
  // The second panel adds one panel's height below the first.
  EXPECT_GE(img.rows - one.rows, ParameterPlotOptions{}.panel_height_px);
  // Both series colours of the first panel appear; the second panel reuses the first colour.
  EXPECT_GT(CountColour(img, SeriesColor(0)), 200);
  EXPECT_GT(CountColour(img, SeriesColor(1)), 100);
  // Larger values are drawn higher: in the one-panel plot "min 50" (30-40 of 0-100) lies above
  // "min 100" (5-10), by about a quarter of the panel.
  auto mean_row = [&](const cv::Scalar& bgr) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < one.rows; ++y) {
      for (int x = 0; x < one.cols; ++x) {
        const cv::Vec3b& p = one.at<cv::Vec3b>(y, x);
        if (p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2]) sum += y, ++n;
      }
    }
    return n > 0 ? sum / n : 0.0;
  };
  EXPECT_GT(mean_row(SeriesColor(1)) - mean_row(SeriesColor(0)),
            0.15 * ParameterPlotOptions{}.panel_height_px);
}

TEST(StudyPlot, RejectsMismatchedOrEmptyInput) {
  const std::vector<double> k = {1, 2, 3};
  EXPECT_THROW(PlotAgainstParameter("t", "s", "K", {}, {}), std::invalid_argument);
  EXPECT_THROW(PlotAgainstParameter("t", "s", "K", k, {{"y", 0, 1, {{"short", {1, 2}}}}}),
               std::invalid_argument);
  EXPECT_THROW(PlotAgainstParameter("t", "s", "K", k, {{"y", 1, 1, {}}}), std::invalid_argument);
  EXPECT_THROW(PlotAgainstParameter("t", "s", "K", k,
                                    {{"y", 0, std::numeric_limits<double>::infinity(), {}}}),
               std::invalid_argument);
  ParameterPlotOptions small;
  small.width_px = 100;
  EXPECT_THROW(PlotAgainstParameter("t", "s", "K", k, {}, small), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::reports
