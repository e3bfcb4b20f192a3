#include "verifier/sobel3x3.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stereoped::verifier {
namespace {

// cv::Sobel(src, CV_32F, 1, 0, 3) and (0, 1, 3) to rounding, on the sizes the jointDeep input
// uses (58x20 half-size crops), on odd and degenerate sizes, and on values spanning several
// orders of magnitude. Each value is a sum of six terms of at most 2 * spread: a different order
// of the additions moves it by a few units in the last place of 8 * spread, a wrong tap, sign or
// border by the order of spread.
TEST(Sobel3x3, EqualsOpenCvToRounding) {
  cv::RNG rng(11);
  Sobel3x3Scratch scratch;
  cv::Mat gx, gy, want_x, want_y;
  for (const cv::Size size : {cv::Size(20, 58), cv::Size(7, 5), cv::Size(1, 9), cv::Size(9, 1),
                              cv::Size(2, 2), cv::Size(1, 1), cv::Size(333, 17)}) {
    for (const double spread : {1.0, 1e4}) {
      cv::Mat src(size, CV_32F);
      rng.fill(src, cv::RNG::UNIFORM, -spread, spread);
      src.at<float>(0, 0) = 1e-7f;  // a tiny value beside large ones
      Sobel3x3(src, &gx, &gy, &scratch);
      cv::Sobel(src, want_x, CV_32F, 1, 0, 3);
      cv::Sobel(src, want_y, CV_32F, 0, 1, 3);
      ASSERT_EQ(gx.size(), size);
      ASSERT_EQ(gy.size(), size);
      const double tolerance = 4 * FLT_EPSILON * 8 * spread;
      double worst = 0;
      for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x) {
          worst = std::max(
              {worst, static_cast<double>(std::abs(gx.at<float>(y, x) - want_x.at<float>(y, x))),
               static_cast<double>(std::abs(gy.at<float>(y, x) - want_y.at<float>(y, x)))});
        }
      }
      EXPECT_LE(worst, tolerance) << size << " spread " << spread;
    }
  }
}

TEST(Sobel3x3, RejectsOtherTypes) {
  Sobel3x3Scratch scratch;
  cv::Mat gx, gy;
  EXPECT_THROW(Sobel3x3(cv::Mat(), &gx, &gy, &scratch), std::invalid_argument);
  EXPECT_THROW(Sobel3x3(cv::Mat(4, 4, CV_8U), &gx, &gy, &scratch), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::verifier
