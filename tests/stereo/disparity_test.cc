#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "io/image_file.h"
#include "stereo/disparity_estimator.h"
#include "tests/support/test_data.h"

namespace stereoped::stereo {
namespace {

const char* kAloe = "opencv_samples/aloe/";

TEST(Disparity, AloeAgainstGroundTruth) {
  STEREOPED_REQUIRE_DATA(std::string(kAloe) + "aloeGT.png");
  const std::string dir = stereoped::testing::DataPath(kAloe);
  const cv::Mat left = io::ReadImage(dir + "aloeL.jpg", io::ImageMode::kGray);
  const cv::Mat right = io::ReadImage(dir + "aloeR.jpg", io::ImageMode::kGray);
  const cv::Mat gt8 = io::ReadImage(dir + "aloeGT.png", io::ImageMode::kUnchanged);
  ASSERT_EQ(gt8.size(), left.size());

  DisparityOptions options;
  options.processing_scale = 1.0;
  options.num_disparities_px = 272;
  const DisparityResult result = DisparityEstimator(options).Compute(left, right);
  ASSERT_TRUE(result.success);

  // The 8-bit ground truth's scale: the median ratio estimate / GT over pixels valid in both.
  std::vector<float> ratios;
  for (int v = 0; v < gt8.rows; v += 2) {
    for (int u = 0; u < gt8.cols; u += 2) {
      const float g = gt8.at<uchar>(v, u), d = result.disparity_px.at<float>(v, u);
      if (g > 0 && d > 0) ratios.push_back(d / g);
    }
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  const double scale = ratios[ratios.size() / 2];
  RecordProperty("aloe_gt_scale", std::to_string(scale));
  EXPECT_NEAR(scale, 1.0, 0.05) << "aloeGT.png holds disparity in px at full resolution";

  int gt_count = 0, valid = 0, within2 = 0;
  for (int v = 0; v < gt8.rows; ++v) {
    for (int u = 0; u < gt8.cols; ++u) {
      const float g = gt8.at<uchar>(v, u);
      if (g <= 0) continue;
      ++gt_count;
      const float d = result.disparity_px.at<float>(v, u);
      if (d <= 0) continue;
      ++valid;
      within2 += std::abs(d - g) <= 2.0f;
    }
  }
  const double share = static_cast<double>(within2) / valid;
  const double density = static_cast<double>(valid) / gt_count;
  RecordProperty("aloe_within_2px_of_valid", std::to_string(share));
  RecordProperty("aloe_density", std::to_string(density));
  std::printf("Aloe: %.1f %% of valid pixels within 2 px, density %.1f %%\n", 100 * share,
              100 * density);
  EXPECT_GT(share, 0.95);    // measured 97.1 %
  EXPECT_GT(density, 0.65);  // measured 68.2 %
}

TEST(Disparity, ScaledMatchesFullResolutionRange) {
  // A synthetic pair with a known shift: a textured plane at 20 px disparity.
  cv::Mat left(240, 320, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(left, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(left, left, cv::Size(3, 3), 0.8);
  cv::Mat right = cv::Mat::zeros(left.size(), CV_8UC1);
  left(cv::Rect(20, 0, 300, 240)).copyTo(right(cv::Rect(0, 0, 300, 240)));
  for (double scale : {1.0, 0.5}) {
    DisparityOptions options;
    options.processing_scale = scale;
    options.num_disparities_px = 64;
    const DisparityResult r = DisparityEstimator(options).Compute(left, right);
    ASSERT_EQ(r.disparity_px.size(), left.size());
    ASSERT_EQ(r.disparity_px.type(), CV_32F);
    const cv::Mat centre = r.disparity_px(cv::Rect(100, 60, 150, 120));
    std::vector<float> values(centre.begin<float>(), centre.end<float>());
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    EXPECT_NEAR(values[values.size() / 2], 20.0, scale == 1.0 ? 0.25 : 1.0) << "scale " << scale;
    double min_value = 0;
    cv::minMaxLoc(r.disparity_px, &min_value);
    EXPECT_GE(min_value, 0.0) << "invalid disparities are clamped to 0";
  }
}

TEST(DisparityOptions, CheckRejectsBadValues) {
  DisparityOptions o;
  o.block_size_px = 4;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  EXPECT_THROW(ParseSgbmMode("fast"), std::invalid_argument);
  for (SgbmMode m : {SgbmMode::kSgbm, SgbmMode::kHh, SgbmMode::kSgbm3Way, SgbmMode::kHh4}) {
    EXPECT_EQ(ParseSgbmMode(SgbmModeName(m)), m);
  }
  o = DisparityOptions{};
  o.processing_scale = 0.05;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o.processing_scale = 0.0;  // auto
  EXPECT_NO_THROW(o.Check());
  o.num_disparities_px = 8;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = DisparityOptions{};
  o.min_depth_m = 0.0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = DisparityOptions{};
  o.auto_disparity_at_1m_px = -1.0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::stereo
