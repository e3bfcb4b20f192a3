#include "detector/contour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace stereoped::detector {
namespace {

// Two people side by side at 5 m: heads (circles) on shoulders (rectangles).
cv::Mat TwoPeople() {
  cv::Mat depth(200, 240, CV_32F, cv::Scalar(0));
  for (int cx : {70, 170}) {
    cv::circle(depth, cv::Point(cx, 40), 14, cv::Scalar(5.0f), cv::FILLED);
    cv::rectangle(depth, cv::Rect(cx - 35, 58, 70, 142), cv::Scalar(5.0f), cv::FILLED);
  }
  cv::rectangle(depth, cv::Rect(0, 150, 240, 50), cv::Scalar(12.0f),
                cv::FILLED);  // background wall
  return depth;
}

TEST(Contour, TopContourFindsTheHighestPixelInTheBand) {
  const cv::Mat depth = TwoPeople();
  const std::vector<int> contour = TopContour(depth, cv::Rect(0, 0, 240, 200), 4.5f, 5.5f);
  ASSERT_EQ(contour.size(), 240u);
  EXPECT_EQ(contour[70], 26);   // head top
  EXPECT_EQ(contour[40], 58);   // shoulder
  EXPECT_EQ(contour[5], -1);    // only the wall, outside the band
  EXPECT_EQ(contour[120], -1);  // between the people
}

TEST(Contour, TwoHeadsGiveTwoMaxima) {
  const cv::Mat depth = TwoPeople();
  const std::vector<int> contour = TopContour(depth, cv::Rect(0, 0, 240, 200), 4.5f, 5.5f);
  const std::vector<ContourMaximum> maxima = ContourMaxima(contour, 3.0);
  ASSERT_EQ(maxima.size(), 2u);
  std::vector<int> columns = {maxima[0].column, maxima[1].column};
  std::sort(columns.begin(), columns.end());
  EXPECT_NEAR(columns[0], 70, 2);
  EXPECT_NEAR(columns[1], 170, 2);
  EXPECT_LT(maxima[0].top_row, 35.0);
}

TEST(Contour, FlatTopGivesOneMaximumAndEmptyGivesNone) {
  std::vector<int> flat(50, 10);
  const auto m = ContourMaxima(flat, 2.0);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].column, 25, 1);
  EXPECT_TRUE(ContourMaxima(std::vector<int>(30, -1), 2.0).empty());
  EXPECT_TRUE(ContourMaxima({}, 2.0).empty());
}

}  // namespace
}  // namespace stereoped::detector
