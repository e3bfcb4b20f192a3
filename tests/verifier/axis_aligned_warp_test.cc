#include "verifier/axis_aligned_warp.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stereoped::verifier {
namespace {

// Pixel for pixel cv::warpAffine(..., INTER_LINEAR | WARP_INVERSE_MAP, BORDER_REPLICATE): windows
// that shrink, enlarge and shift, inside the image, across its borders and wholly outside it,
// on image sizes down to one pixel.
TEST(WarpAxisAligned, EqualsOpenCvPixelForPixel) {
  cv::RNG rng(7);
  cv::Mat got, want;
  int cases = 0;
  for (const cv::Size image_size :
       {cv::Size(64, 48), cv::Size(13, 7), cv::Size(1, 1), cv::Size(1, 9), cv::Size(200, 3)}) {
    cv::Mat src(image_size, CV_8UC3);
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    for (int trial = 0; trial < 60; ++trial) {
      const double sx = rng.uniform(0.05, 3.0), sy = rng.uniform(0.05, 3.0);
      const double tx = rng.uniform(-1.5 * image_size.width, 1.5 * image_size.width);
      const double ty = rng.uniform(-1.5 * image_size.height, 1.5 * image_size.height);
      const cv::Matx23d m(sx, 0, tx, 0, sy, ty);
      // Widths past the 256-column chunk too.
      const cv::Size size(trial % 10 == 0 ? rng.uniform(257, 600) : rng.uniform(1, 50),
                          rng.uniform(1, 130));
      WarpAxisAligned(src, m, size, &got);
      cv::warpAffine(src, want, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                     cv::BORDER_REPLICATE);
      ASSERT_EQ(got.size(), size);
      ASSERT_EQ(got.type(), CV_8UC3);
      EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0)
          << image_size << " m " << m << " size " << size;
      ++cases;
    }
  }
  EXPECT_EQ(cases, 300);
  // A map far outside any image (a box millions of pixels away) reads the border pixel, without
  // overflowing the fixed-point sums.
  const cv::Mat src(8, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  WarpAxisAligned(src, cv::Matx23d(1e3, 0, -1e9, 0, 1e3, 1e9), cv::Size(5, 5), &got);
  EXPECT_EQ(cv::norm(got, cv::Mat(5, 5, CV_8UC3, cv::Scalar(10, 20, 30)), cv::NORM_INF), 0.0);
}

TEST(WarpAxisAligned, RejectsOtherImagesAndMaps) {
  cv::Mat out;
  const cv::Matx23d identity(1, 0, 0, 0, 1, 0);
  EXPECT_THROW(WarpAxisAligned(cv::Mat(), identity, cv::Size(4, 4), &out), std::invalid_argument);
  EXPECT_THROW(WarpAxisAligned(cv::Mat(4, 4, CV_8UC1), identity, cv::Size(4, 4), &out),
               std::invalid_argument);
  EXPECT_THROW(WarpAxisAligned(cv::Mat(4, 4, CV_8UC3), cv::Matx23d(1, 0.1, 0, 0, 1, 0),
                               cv::Size(4, 4), &out),
               std::invalid_argument);
  cv::Mat same(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THROW(WarpAxisAligned(same, identity, cv::Size(4, 4), &same), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::verifier
