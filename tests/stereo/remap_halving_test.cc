#include "stereo/remap_halving.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "io/image_file.h"
#include "stereo/area_halving.h"
#include "tests/stereo/bahnhof_fixture.h"

namespace stereoped::stereo {
namespace {

using stereoped::testing::BahnhofImage;

cv::Mat Expected(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2) {
  cv::Mat full, half;
  cv::remap(src, full, map1, map2, cv::INTER_LINEAR);
  EXPECT_TRUE(HalveByArea(full, &half));
  return half;
}

cv::Mat Ours(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2) {
  cv::Mat scratch, half;
  EXPECT_TRUE(RemapAndHalve(src, map1, map2, &scratch, &half));
  return half;
}

// A lens map as a rectification makes one: strong barrel distortion and a small rotation, so that
// the taps wander over fractions and off the image at the corners.
void LensMaps(cv::Size size, cv::Mat* map1, cv::Mat* map2) {
  const cv::Matx33d K(0.77 * size.width, 0, 0.49 * size.width, 0, 0.77 * size.width,
                      0.51 * size.height, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.35, 0.15, 0.001, -0.001, 0.0);
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), R);
  const cv::Matx33d P(0.79 * size.width, 0, 0.5 * size.width, 0, 0.79 * size.width,
                      0.5 * size.height, 0, 0, 1);
  cv::initUndistortRectifyMap(K, D, R, P, size, CV_16SC2, *map1, *map2);
}

// On the path this machine takes (recorded), pixel for pixel: a Bahnhof image through a lens map,
// at sizes that leave vector tails.
TEST(RemapAndHalve, EqualsRemapThenHalveOnALensMap) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  RecordProperty("path", RemapAndHalvePath());
  const cv::Mat image = io::ReadImage(BahnhofImage(3, 0), io::ImageMode::kGray);
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(46, 30), cv::Size(34, 18)}) {
    cv::Mat src;
    cv::resize(image, src, size, 0, 0, cv::INTER_AREA);
    cv::Mat map1, map2;
    LensMaps(size, &map1, &map2);
    EXPECT_EQ(cv::norm(Ours(src, map1, map2), Expected(src, map1, map2), cv::NORM_INF), 0.0)
        << size;
  }
}

// Taps anywhere: in the image, on its last rows and columns, partly and wholly outside (the
// border reads 0), with every fraction and the map2 bits above the fraction set; a source larger
// or smaller than the output. Every other pair of rows keeps its taps inside, so that both the
// vector steps and the pixel-by-pixel ones near the border are tested.
TEST(RemapAndHalve, EqualsRemapThenHalveForAnyTaps) {
  cv::RNG rng(23);
  for (const cv::Size src_size : {cv::Size(97, 61), cv::Size(640, 480), cv::Size(5, 3)}) {
    cv::Mat src(src_size, CV_8UC1);
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    for (const cv::Size size : {cv::Size(64, 40), cv::Size(50, 18)}) {
      cv::Mat map1(size, CV_16SC2), map2(size, CV_16UC1);
      for (int v = 0; v < size.height; ++v) {
        for (int u = 0; u < size.width; ++u) {
          const int kind = (v / 2) % 2 == 0 ? 0 : rng.uniform(0, 4);
          int x = rng.uniform(0, std::max(1, src_size.width - 3));
          int y = rng.uniform(0, std::max(1, src_size.height - 1));
          if (kind == 1) {  // the last column or row, or just beyond
            x = src_size.width - rng.uniform(-1, 4);
            y = src_size.height - rng.uniform(-1, 3);
          } else if (kind == 2) {  // anywhere, far outside too
            x = rng.uniform(-40, src_size.width + 40);
            y = rng.uniform(-40, src_size.height + 40);
          }
          map1.at<cv::Vec2s>(v, u) = cv::Vec2s(static_cast<short>(x), static_cast<short>(y));
          map2.at<ushort>(v, u) = static_cast<ushort>(rng.uniform(0, 65536));
        }
      }
      const cv::Mat expected = Expected(src, map1, map2);
      EXPECT_EQ(cv::norm(Ours(src, map1, map2), expected, cv::NORM_INF), 0.0)
          << src_size << " -> " << size;
      // The per-pixel arithmetic, which the vector path falls back to, on any CPU.
      cv::Mat per_pixel;
      RemapAndHalvePerPixel(src, map1, map2, &per_pixel);
      EXPECT_EQ(cv::norm(per_pixel, expected, cv::NORM_INF), 0.0) << src_size << " -> " << size;
    }
  }
}

// A source that is a view ending at its buffer's last byte: the vector path's 4-byte reads stay
// inside the rows they read (taps up to the last column and row).
TEST(RemapAndHalve, ReadsNoFurtherThanTheImage) {
  cv::RNG rng(31);
  cv::Mat buffer(64, 64, CV_8UC1);
  rng.fill(buffer, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat src = buffer(cv::Rect(24, 32, 40, 32));  // its last pixel is the buffer's last byte
  ASSERT_EQ(src.ptr(31) + 40, buffer.data + buffer.total());
  cv::Mat map1(32, 48, CV_16SC2), map2(32, 48, CV_16UC1);
  for (int v = 0; v < 32; ++v) {
    for (int u = 0; u < 48; ++u) {
      // Every other pair of rows: taps the vector steps take, whose 4-byte reads of the last row
      // end at its last byte (x + 3 = 39); the others: the last column and row themselves.
      const bool vector_rows = (v / 2) % 2 == 0;
      const int x = vector_rows ? 36 - u % 3 : 39 - u % 5;
      const int y = vector_rows ? 30 : 31 - v % 2;
      map1.at<cv::Vec2s>(v, u) = cv::Vec2s(static_cast<short>(x), static_cast<short>(y));
      map2.at<ushort>(v, u) = static_cast<ushort>(rng.uniform(0, 1024));
    }
  }
  EXPECT_EQ(cv::norm(Ours(src, map1, map2), Expected(src, map1, map2), cv::NORM_INF), 0.0);
}

TEST(RemapAndHalve, RefusesWhatItDoesNotRestate) {
  cv::Mat map1(4, 4, CV_16SC2, cv::Scalar(0, 0)), map2(4, 4, CV_16UC1, cv::Scalar(0));
  cv::Mat scratch, dst(3, 3, CV_8UC1, cv::Scalar(7));
  const cv::Mat gray(8, 8, CV_8UC1, cv::Scalar(1)), colour(8, 8, CV_8UC3, cv::Scalar(1));
  EXPECT_FALSE(RemapAndHalve(colour, map1, map2, &scratch, &dst));
  cv::Mat odd1(3, 4, CV_16SC2, cv::Scalar(0, 0)), odd2(3, 4, CV_16UC1, cv::Scalar(0));
  EXPECT_FALSE(RemapAndHalve(gray, odd1, odd2, &scratch, &dst));
  cv::Mat float_map(4, 4, CV_32FC2, cv::Scalar(0, 0));
  EXPECT_FALSE(RemapAndHalve(gray, float_map, map2, &scratch, &dst));
  EXPECT_EQ(dst.size(), cv::Size(3, 3));
  EXPECT_EQ(dst.at<uchar>(0, 0), 7);
  cv::Mat ok;
  EXPECT_TRUE(RemapAndHalve(gray, map1, map2, &scratch, &ok));
  const uchar* memory = ok.data;
  EXPECT_TRUE(RemapAndHalve(gray, map1, map2, &scratch, &ok));
  EXPECT_EQ(ok.data, memory) << "a reused output keeps its memory";
}

}  // namespace
}  // namespace stereoped::stereo
