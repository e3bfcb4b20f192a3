// How training samples are shown to jointDeep: the frame loop's crop when nothing changes, a
// person shrunk to the drawn height, the box error as measured on matched candidates, and the
// figures by height band.

#include "training/positive_rendering.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "training/box_jitter.h"
#include "training/verifier_figures.h"
#include "verifier/jointdeep_input.h"

namespace stereoped::training {
namespace {

cv::Mat TestImage() {
  cv::Mat image(240, 320, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(image, image, cv::Size(0, 0), 2.0);
  return image;
}

TEST(PositiveRendering, WithoutChangesItIsTheFrameLoopsCrop) {
  const cv::Mat image = TestImage();
  const verifier::JointDeepInputOptions input;
  const cv::Rect2d box(100.3, 40.7, 30.2, 90.6);
  std::vector<float> rendered(verifier::JointDeepInputSize(input));
  RenderScratch scratch;
  RenderInput(image, box, Rendering{}, input, false, rendered.data(), &scratch);
  EXPECT_EQ(rendered, verifier::MakeJointDeepInput(image, box, input));
  // A camera change alone (no size change) cuts whole pixels: with a neutral camera the input
  // is the same up to the float rounding of the copy.
  Rendering neutral;
  neutral.photometric = true;
  RenderInput(image, box, neutral, input, false, rendered.data(), &scratch);
  const std::vector<float> plain = verifier::MakeJointDeepInput(image, box, input);
  double max_difference = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    max_difference =
        std::max(max_difference, static_cast<double>(std::abs(plain[i] - rendered[i])));
  }
  EXPECT_LT(max_difference, 0.05);
}

TEST(PositiveRendering, ShrinksToTheDrawnHeightNeverEnlarges) {
  const cv::Mat image = TestImage();
  const verifier::JointDeepInputOptions input;
  const cv::Rect2d box(100, 40, 32, 96);
  Rendering r;
  r.target_height_px = 48;
  cv::Mat view;
  cv::Rect2d view_box;
  RenderScratch scratch;
  RenderView(image, box, r, input, &view, &view_box, &scratch);
  EXPECT_NEAR(view_box.height, 48, 0.5);
  EXPECT_NEAR(RenderedHeight(box, r), 48, 1e-9);
  EXPECT_LT(view.rows, 96);  // the region the network reads, at half size
  r.target_height_px = 200;  // larger than the person: the image's own pixels
  EXPECT_DOUBLE_EQ(RenderedHeight(box, r), 96);
  RenderView(image, box, r, input, &view, &view_box, &scratch);
  EXPECT_EQ(view.data, image.data);
}

TEST(PositiveRendering, DrawsWithinTheOptionsAndTheJitter) {
  RenderOptions o;
  BoxJitter j;
  j.mean_dx = 0.01;
  j.sd_dx = 0.02;
  std::mt19937_64 rng(3);
  double sum_dx = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Rendering r = DrawPositiveRendering(o, j, true, &rng);
    EXPECT_GE(r.target_height_px, o.min_height_px - 1e-9);
    EXPECT_LE(r.target_height_px, o.max_height_px + 1e-9);
    EXPECT_LE(std::abs(r.dx - j.mean_dx), 2.5 * j.sd_dx + 1e-12);  // truncated at 2.5 sd
    EXPECT_LE(std::abs(r.brightness), o.brightness_max);
    EXPECT_GE(r.contrast, o.contrast_min);
    EXPECT_LE(r.contrast, o.contrast_max);
    sum_dx += r.dx;
  }
  EXPECT_NEAR(sum_dx / n, j.mean_dx, 0.002);
  RenderOptions bad;
  bad.max_height_px = 10;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
}

// Candidates placed with a known error about their people: the measure finds it.
TEST(BoxJitter, MeasuresTheErrorOfMatchedCandidates) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> dx(0.02, 0.03), ls(-0.04, 0.05);
  std::vector<RunCandidate> candidates;
  for (int i = 0; i < 2000; ++i) {
    RunCandidate c;
    c.label = 1;
    c.person = cv::Rect2d(100, 50, 40, 100);
    const double s = std::exp(ls(rng)), h = 100 * s, w = h / 3;
    const double cx = 120 + dx(rng) * 100, cy = 100;
    c.box = cv::Rect2d(cx - w / 2, cy - h / 2, w, h);
    candidates.push_back(c);
  }
  RunCandidate background;  // ignored
  background.label = 0;
  background.box = cv::Rect2d(0, 0, 10, 30);
  candidates.push_back(background);
  const BoxJitter j = MeasureBoxJitter(candidates, BoxJitter{});
  EXPECT_EQ(j.measured_from, 2000);
  EXPECT_NEAR(j.mean_dx, 0.02, 0.003);
  EXPECT_NEAR(j.sd_dx, 0.03, 0.003);
  EXPECT_NEAR(j.mean_log_scale, -0.04, 0.005);
  EXPECT_NEAR(j.sd_log_scale, 0.05, 0.005);
  EXPECT_NEAR(j.mean_dy, 0.0, 0.003);
  EXPECT_NEAR(j.sd_dy, 0.02, 1e-9);  // the floor: every candidate at the same height
  // Too few matches: the fallback, unchanged.
  BoxJitter fallback;
  fallback.sd_dx = 0.1;
  const std::vector<RunCandidate> few(candidates.begin(), candidates.begin() + 3);
  EXPECT_DOUBLE_EQ(MeasureBoxJitter(few, fallback).sd_dx, 0.1);
}

TEST(VerifierFigures, BandsCountTheirPeopleAgainstEveryNegative) {
  std::vector<float> scores, labels;
  std::vector<double> heights;
  for (int i = 0; i < 200; ++i) {
    scores.push_back(i / 400.0f);  // negatives in [0, 0.5)
    labels.push_back(0);
    heights.push_back(60);
  }
  for (double h : {55.0, 70.0, 120.0, 200.0, 30.0}) {
    scores.push_back(h > 100 ? 0.9f : 0.1f);
    labels.push_back(1);
    heights.push_back(h);
  }
  const std::vector<BandFigures> f = FiguresByHeight(scores, labels, heights, DefaultHeightBands());
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].positives, 4);  // >= 50 px: the 30 px person is left out
  EXPECT_EQ(f[1].positives, 2);  // 50-80
  EXPECT_EQ(f[2].positives, 1);  // 80-150
  EXPECT_EQ(f[3].positives, 1);  // >= 150
  for (const BandFigures& b : f) EXPECT_EQ(b.negatives, 200);
  EXPECT_DOUBLE_EQ(f[3].auc, 1.0);
  EXPECT_DOUBLE_EQ(*f[1].miss_at_1e2, 1.0);
  EXPECT_DOUBLE_EQ(*f[2].miss_at_1e2, 0.0);
  EXPECT_FALSE(f[0].miss_at_1e3.has_value());
  EXPECT_NE(FiguresTable({{"x", f}}).find("| x | 50-80 px | 2 / 200 |"), std::string::npos);
}

}  // namespace
}  // namespace stereoped::training
