#include "detector/score_calibration.h"

#include <gtest/gtest.h>

namespace stereoped::detector {
namespace {

TEST(ScoreCalibration, FitsAMonotonicProbability) {
  cv::RNG rng(3);
  std::vector<double> d;
  std::vector<bool> y;
  for (int i = 0; i < 400; ++i) {
    const bool person = i % 2 == 0;
    d.push_back(person ? rng.gaussian(0.05) + 0.15 : rng.gaussian(0.08) + 0.4);
    y.push_back(person);
  }
  const ScoreCalibration c = FitScoreCalibration(d, y);
  ASSERT_TRUE(c.fitted);
  EXPECT_LT(c.slope, 0);
  EXPECT_GT(c.Score(0.1), 0.95);
  EXPECT_LT(c.Score(0.5), 0.05);
  EXPECT_GT(c.Score(0.25), c.Score(0.3));
}

TEST(ScoreCalibration, SeparableDataStaysFinite) {
  const ScoreCalibration c =
      FitScoreCalibration({0.1, 0.12, 0.3, 0.35}, {true, true, false, false});
  ASSERT_TRUE(c.fitted);
  EXPECT_TRUE(std::isfinite(c.bias) && std::isfinite(c.slope));
  EXPECT_GT(c.Score(0.1), 0.5);
  EXPECT_LT(c.Score(0.35), 0.5);
  EXPECT_LT(c.Score(0.1), 0.9) << "Platt's targets: four windows never give certainty";
}

TEST(ScoreCalibration, OneClassKeepsTheDefault) {
  EXPECT_FALSE(FitScoreCalibration({0.1, 0.2}, {true, true}).fitted);
  EXPECT_NEAR(ScoreCalibration{}.Score(0.35), 0.5, 1e-9);
}

}  // namespace
}  // namespace stereoped::detector
