#include "stereo/area_halving.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace stereoped::stereo {
namespace {

// Equal to cv::resize's INTER_AREA at 1/2, pixel for pixel, on random images (uniform noise
// and gray levels near the rounding edges), widths that leave SIMD tails, and a view into a
// larger image; a reused output keeps its memory.
TEST(AreaHalving, EqualsCvResizeInterArea) {
  cv::RNG rng(11);
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(2, 2), cv::Size(34, 6),
                              cv::Size(1242, 376), cv::Size(98, 130)}) {
    for (int pattern = 0; pattern < 2; ++pattern) {
      cv::Mat src(size, CV_8UC1);
      if (pattern == 0) {
        rng.fill(src, cv::RNG::UNIFORM, 0, 256);
      } else {
        rng.fill(src, cv::RNG::UNIFORM, 0, 4);  // sums at every remainder mod 4
        src += cv::Scalar(rng.uniform(0, 250));
      }
      cv::Mat want, got;
      cv::resize(src, want, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      ASSERT_TRUE(HalveByArea(src, &got)) << size;
      ASSERT_EQ(got.size(), want.size()) << size;
      EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << size << " pattern " << pattern;
      const uchar* memory = got.data;
      ASSERT_TRUE(HalveByArea(src, &got));
      EXPECT_EQ(got.data, memory) << "reused, not reallocated";
    }
  }
  cv::Mat big(100, 100, CV_8UC1);
  rng.fill(big, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat view = big(cv::Rect(3, 5, 40, 20));
  cv::Mat want, got;
  cv::resize(view, want, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  ASSERT_TRUE(HalveByArea(view, &got));
  EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);
}

// Odd sizes, other types and empty images are left to cv::resize, and the output untouched.
TEST(AreaHalving, RefusesWhatItDoesNotRestate) {
  cv::Mat dst(3, 3, CV_8UC1, cv::Scalar(7));
  const uchar* memory = dst.data;
  for (const cv::Mat& src :
       {cv::Mat(480, 641, CV_8UC1, cv::Scalar(1)), cv::Mat(481, 640, CV_8UC1, cv::Scalar(1)),
        cv::Mat(480, 640, CV_8UC3, cv::Scalar(1)), cv::Mat(480, 640, CV_16UC1, cv::Scalar(1)),
        cv::Mat()}) {
    EXPECT_FALSE(HalveByArea(src, &dst)) << src.size() << " type " << src.type();
  }
  EXPECT_EQ(dst.data, memory);
  EXPECT_EQ(dst.at<uchar>(0, 0), 7);
  cv::Mat same(4, 4, CV_8UC1, cv::Scalar(9));
  EXPECT_FALSE(HalveByArea(same, &same)) << "in place";
  EXPECT_EQ(same.size(), cv::Size(4, 4));
}

// Whole blocks of a crop averaged into the inside of a buffer with a one-block border that
// repeats the edge blocks, gray (k = 2 restated, k = 3 by cv::resize) and colour alike; a reused
// buffer keeps its memory.
TEST(AreaHalving, BlocksWithBorderAreTheCropsAreaMeans) {
  cv::RNG rng(5);
  for (const int type : {CV_8UC1, CV_8UC3}) {
    for (const int k : {2, 3}) {
      cv::Mat raw(61, 83, type);
      rng.fill(raw, cv::RNG::UNIFORM, 0, 256);
      const cv::Rect crop(1, 2, 81 / k * k, 57 / k * k);
      cv::Mat padded;
      AverageBlocksWithBorder(raw, crop, k, &padded);
      const cv::Size shrunk(crop.width / k, crop.height / k);
      ASSERT_EQ(padded.size(), shrunk + cv::Size(2, 2));
      cv::Mat want;
      cv::resize(raw(crop), want, shrunk, 0, 0, cv::INTER_AREA);
      const cv::Mat inside = padded(cv::Rect(1, 1, shrunk.width, shrunk.height));
      EXPECT_EQ(cv::norm(inside, want, cv::NORM_INF), 0.0) << "k " << k << " type " << type;
      EXPECT_EQ(cv::norm(padded.row(0), padded.row(1), cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(padded.row(shrunk.height + 1), padded.row(shrunk.height), cv::NORM_INF),
                0.0);
      EXPECT_EQ(cv::norm(padded.col(0), padded.col(1), cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(padded.col(shrunk.width + 1), padded.col(shrunk.width), cv::NORM_INF),
                0.0);
      const uchar* memory = padded.data;
      AverageBlocksWithBorder(raw, crop, k, &padded);
      EXPECT_EQ(padded.data, memory);
    }
  }
}

}  // namespace
}  // namespace stereoped::stereo
