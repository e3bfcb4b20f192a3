#include "stereo/speckle_filter.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "io/image_file.h"
#include "tests/stereo/bahnhof_fixture.h"

namespace stereoped::stereo {
namespace {

using stereoped::testing::BahnhofImage;

cv::Mat OpenCvFiltered(const cv::Mat& disparity, int new_value, int max_size, int max_diff) {
  cv::Mat out = disparity.clone(), buffer;
  cv::filterSpeckles(out, new_value, max_size, max_diff, buffer);  // the path SGBM takes
  return out;
}

// Piecewise-constant patches with noise, holes and one-pixel spikes: regions of every size and
// shape (the flood fill's order must not matter), touching the borders.
cv::Mat RandomDisparity(cv::RNG& rng, cv::Size size, int invalid) {
  cv::Mat d(size, CV_16SC1);
  cv::Mat coarse(size.height / 8 + 1, size.width / 8 + 1, CV_16SC1);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 64 * 16);
  cv::resize(coarse, d, size, 0, 0, cv::INTER_NEAREST);
  cv::Mat noise(size, CV_16SC1);
  rng.fill(noise, cv::RNG::UNIFORM, -40, 41);
  d += noise;
  for (int i = 0; i < size.area() / 6; ++i) {
    d.at<short>(rng.uniform(0, size.height), rng.uniform(0, size.width)) =
        static_cast<short>(invalid);
  }
  for (int i = 0; i < size.area() / 50; ++i) {
    d.at<short>(rng.uniform(0, size.height), rng.uniform(0, size.width)) =
        static_cast<short>(rng.uniform(0, 64 * 16));
  }
  return d;
}

TEST(SpeckleFilter, EqualsOpenCvOnRandomMaps) {
  cv::RNG rng(17);
  SpeckleScratch scratch;
  for (const cv::Size size :
       {cv::Size(384, 240), cv::Size(1, 1), cv::Size(7, 1), cv::Size(1, 9), cv::Size(97, 33)}) {
    for (const int max_size : {0, 1, 20, 100, 4000}) {
      for (const int max_diff : {0, 16, 32, 100}) {
        const cv::Mat d = RandomDisparity(rng, size, -16);
        cv::Mat ours = d.clone();
        FilterSpeckles(-16, max_size, max_diff, &ours, &scratch);
        EXPECT_EQ(cv::norm(ours, OpenCvFiltered(d, -16, max_size, max_diff), cv::NORM_INF), 0.0)
            << size << " max_size " << max_size << " max_diff " << max_diff;
      }
    }
  }
}

// The whole range of shorts, differences beyond 32767 among them, and limits and invalid values
// at and beyond the ends of it (a value no short holds: every pixel valid).
TEST(SpeckleFilter, EqualsOpenCvAtTheExtremes) {
  cv::RNG rng(29);
  SpeckleScratch scratch;
  for (int trial = 0; trial < 4; ++trial) {
    cv::Mat d(45, 70, CV_16SC1);
    rng.fill(d, cv::RNG::UNIFORM, -32768, 32768);
    // Patches of one value and of the extremes, so that regions of every size form.
    for (int i = 0; i < 60; ++i) {
      const cv::Rect patch(rng.uniform(0, 66), rng.uniform(0, 41), rng.uniform(1, 5),
                           rng.uniform(1, 5));
      const int pick = rng.uniform(0, 4);
      const short value = pick == 0 ? 32767 : pick == 1 ? -32768 : pick == 2 ? 0 : -16;
      d(patch).setTo(value);
    }
    for (const int new_value : {-16, 32767, -32768, 40000}) {
      for (const int max_diff : {-5, 0, 32766, 32767, 32768, 65534, 65535, 70000}) {
        cv::Mat ours = d.clone();
        FilterSpeckles(new_value, 8, max_diff, &ours, &scratch);
        EXPECT_EQ(cv::norm(ours, OpenCvFiltered(d, new_value, 8, max_diff), cv::NORM_INF), 0.0)
            << "new_value " << new_value << " max_diff " << max_diff;
      }
    }
  }
}

// A comb and a ring: regions that a row-by-row pass sees as many pieces, joined late.
TEST(SpeckleFilter, RegionsThatJoinLateAreOneRegion) {
  cv::Mat comb(40, 40, CV_16SC1, cv::Scalar(-16));
  for (int c = 0; c < 40; c += 2) comb.col(c).rowRange(0, 30).setTo(500);  // 20 teeth of 30 px
  comb.row(30).setTo(500);  // joined at the bottom: 640 px in all
  cv::rectangle(comb, cv::Rect(10, 32, 20, 8), cv::Scalar(200), 1);  // a ring of 52 px
  SpeckleScratch scratch;
  for (const int max_size : {51, 52, 100, 639, 640, 641}) {
    cv::Mat ours = comb.clone();
    FilterSpeckles(-16, max_size, 0, &ours, &scratch);
    EXPECT_EQ(cv::norm(ours, OpenCvFiltered(comb, -16, max_size, 0), cv::NORM_INF), 0.0)
        << max_size;
    EXPECT_EQ(ours.at<short>(0, 38) == -16, max_size >= 640) << max_size;
    EXPECT_EQ(ours.at<short>(32, 10) == -16, max_size >= 52) << max_size;
  }
}

// What the disparity estimator relies on: SGBM with its filter off, then this filter, gives
// what SGBM with its own filter gives, on Bahnhof pairs at the matcher's half scale.
TEST(SpeckleFilter, AfterSgbmEqualsSgbmsOwnFilter) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  const int block = 5;
  auto sgbm = [&](int speckle_window) {
    return cv::StereoSGBM::create(0, 64, block, 8 * block * block, 32 * block * block, 1, 63, 10,
                                  speckle_window, 2, cv::StereoSGBM::MODE_SGBM_3WAY);
  };
  const cv::Ptr<cv::StereoSGBM> with_filter = sgbm(100), without = sgbm(0);
  SpeckleScratch scratch;
  for (const int frame : {0, 3, 5}) {
    cv::Mat half[2];
    for (int camera = 0; camera < 2; ++camera) {
      const cv::Mat gray = io::ReadImage(BahnhofImage(frame, camera), io::ImageMode::kGray);
      cv::resize(gray, half[camera], cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    }
    cv::Mat expected, ours;
    with_filter->compute(half[0], half[1], expected);
    without->compute(half[0], half[1], ours);
    const int cleared_before = cv::countNonZero(ours == -16);
    FilterSpeckles(-16, 100, 32, &ours, &scratch);
    EXPECT_EQ(cv::norm(ours, expected, cv::NORM_INF), 0.0) << "frame " << frame;
    EXPECT_GT(cv::countNonZero(ours == -16), cleared_before + 500) << "frame " << frame;
  }
}

TEST(SpeckleFilter, RefusesOtherTypesAndReusesItsBuffers) {
  SpeckleScratch scratch;
  cv::Mat f(4, 4, CV_32F, cv::Scalar(1));
  EXPECT_THROW(FilterSpeckles(-16, 10, 16, &f, &scratch), std::invalid_argument);
  cv::RNG rng(3);
  const cv::Mat d = RandomDisparity(rng, cv::Size(384, 240), -16);
  cv::Mat first = d.clone();
  FilterSpeckles(-16, 100, 32, &first, &scratch);
  const auto* runs = scratch.runs.data();
  const auto* parent = scratch.parent.data();
  cv::Mat second = d.clone();
  FilterSpeckles(-16, 100, 32, &second, &scratch);
  EXPECT_EQ(scratch.runs.data(), runs) << "the same map again reallocated";
  EXPECT_EQ(scratch.parent.data(), parent);
  EXPECT_EQ(cv::norm(first, second, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace stereoped::stereo
