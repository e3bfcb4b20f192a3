// Input windows, candidate boxes and the verifiers on awkward boxes and images.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "io/image_file.h"
#include "tests/support/test_data.h"
#include "tests/verifier/tiny_network.h"
#include "verifier/candidate_boxes.h"
#include "verifier/conv_gemm.h"
#include "verifier/hog_verifier.h"
#include "verifier/jointdeep_input.h"
#include "verifier/jointdeep_network.h"
#include "verifier/jointdeep_verifier.h"
#include "verifier/window_crop.h"

namespace stereoped::verifier {
namespace {

cv::Mat RandomImage(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(m, m, cv::Size(5, 5), 1.5);  // some structure, not pure noise
  return m;
}

bool AllFinite(const std::vector<float>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

TEST(ForEachCandidateBox, ShiftsAndScalesAtTheWindowAspect) {
  CandidateOptions o;
  o.scales = {1.0, 1.2};
  o.shifts_y = {0.0, -0.1};
  o.shifts_x = {0.0, 0.25};
  const cv::Rect2d box(100, 50, 40, 120);  // centre (120, 110)
  std::vector<cv::Rect2d> c;
  ForEachCandidateBox(box, o, [&c](const cv::Rect2d& b) { c.push_back(b); });
  ASSERT_EQ(c.size(), 8u);
  EXPECT_EQ(o.count(), 8);
  EXPECT_NEAR(c[0].x, 120 - 20, 1e-9);  // height 120 -> width 40 at 3:1
  EXPECT_NEAR(c[0].y, 50, 1e-9);
  EXPECT_NEAR(c[0].width, 40, 1e-9);
  EXPECT_NEAR(c[1].x + c[1].width / 2, 120 + 0.25 * 40, 1e-9);
  EXPECT_NEAR(c[2].y + c[2].height / 2, 110 - 0.1 * 120, 1e-9);
  EXPECT_NEAR(c[4].height, 144, 1e-9);
  for (const cv::Rect2d& b : c) EXPECT_NEAR(b.height / b.width, 3.0, 1e-9);
  o.scales.clear();
  EXPECT_THROW(o.Check(), std::invalid_argument);
  EXPECT_NO_THROW(CandidateOptions{}.Check());
}

TEST(VerifierOptions, Check) {
  VerifierOptions o;
  EXPECT_NO_THROW(o.Check());
  o.candidates.scales.clear();
  EXPECT_THROW(o.Check(), std::invalid_argument);
  EXPECT_EQ(ParseVerifierKind("hog"), VerifierKind::kHog);
  EXPECT_EQ(VerifierKindName(ParseVerifierKind("jointdeep")), "jointdeep");
  EXPECT_THROW(ParseVerifierKind("cnn"), std::invalid_argument);
}

TEST(WindowCrop, IdentityAndBorders) {
  const cv::Mat image = RandomImage(40, 30, CV_8UC3, 1);
  // The whole image at its own size reads every pixel back.
  const cv::Mat same = CropWindow(image, cv::Rect2d(0, 0, 30, 40), cv::Size(30, 40));
  EXPECT_LE(cv::norm(same, image, cv::NORM_INF), 1.0);
  // A 2x shrink of a flat image stays flat; gray and BGRA inputs give BGR.
  const cv::Mat flat(40, 30, CV_8UC1, cv::Scalar(77));
  const cv::Mat half = CropWindow(flat, cv::Rect2d(0, 0, 30, 40), cv::Size(15, 20));
  EXPECT_EQ(half.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(half, cv::Mat(20, 15, CV_8UC3, cv::Scalar::all(77)), cv::NORM_INF), 0.0);
  cv::Mat bgra;
  cv::cvtColor(image, bgra, cv::COLOR_BGR2BGRA);
  EXPECT_EQ(CropWindow(bgra, cv::Rect2d(5, 5, 10, 10), cv::Size(8, 8)).type(), CV_8UC3);
  // Wholly outside: the nearest border pixels, no crash; a huge region shrinks.
  const cv::Mat far = CropWindow(image, cv::Rect2d(-500, -500, 10, 30), cv::Size(8, 24));
  EXPECT_EQ(far.size(), cv::Size(8, 24));
  EXPECT_EQ(CropWindow(image, cv::Rect2d(-300, -300, 900, 2700), cv::Size(28, 84)).size(),
            cv::Size(28, 84));
  EXPECT_THROW(CropWindow(cv::Mat(), cv::Rect2d(0, 0, 1, 1), cv::Size(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(CropWindow(cv::Mat(10, 10, CV_16UC1), cv::Rect2d(0, 0, 1, 1), cv::Size(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(CropWindow(image, cv::Rect2d(NAN, 0, 1, 1), cv::Size(2, 2)), std::invalid_argument);
}

TEST(JointDeepInput, ChannelsAreStandardisedAndMirror) {
  const cv::Mat image = RandomImage(200, 150, CV_8UC3, 2);
  const JointDeepInputOptions o;
  EXPECT_EQ(o.margin_rows(), 16);
  EXPECT_EQ(o.margin_cols(), 6);
  const cv::Rect2d box(40, 30, 30, 90);
  const std::vector<float> in = MakeJointDeepInput(image, box, o);
  ASSERT_EQ(in.size(), 3u * 84 * 28);
  for (int c = 0; c < 3; ++c) {
    const cv::Mat ch(84, 28, CV_32F, const_cast<float*>(in.data()) + c * 84 * 28);
    cv::Scalar mean, stddev;
    cv::meanStdDev(ch, mean, stddev);
    EXPECT_NEAR(mean[0], 0.0, 1e-4) << "channel " << c;
    EXPECT_NEAR(stddev[0], 1.0, 1e-3) << "channel " << c;
  }
  // ch2's lower right quadrant is the constant zero tile.
  const cv::Mat ch2(84, 28, CV_32F, const_cast<float*>(in.data()) + 84 * 28);
  double lo, hi;
  cv::minMaxLoc(ch2(cv::Rect(14, 42, 14, 42)), &lo, &hi);
  EXPECT_EQ(lo, hi);
  // The mirrored window's luma is the window's luma flipped left-right.
  const std::vector<float> mirrored = MakeJointDeepInput(image, box, o, true);
  const cv::Mat ch1(84, 28, CV_32F, const_cast<float*>(in.data()));
  const cv::Mat ch1m(84, 28, CV_32F, const_cast<float*>(mirrored.data()));
  cv::Mat flipped;
  cv::flip(ch1, flipped, 1);
  EXPECT_LT(cv::norm(flipped, ch1m, cv::NORM_INF), 1e-4);
  // Gray input: the luma channel matches the colour image's (up to 8-bit rounding); U and V are
  // flat.
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  const std::vector<float> from_gray = MakeJointDeepInput(gray, box, o);
  EXPECT_TRUE(AllFinite(from_gray));
  const cv::Mat g1(84, 28, CV_32F, const_cast<float*>(from_gray.data()));
  // Both are standardised (mean 0, std 1), so their mean product is their correlation; 8-bit
  // rounding of the gray image costs well under 1 %.
  EXPECT_GT(g1.dot(ch1) / g1.total(), 0.99);
  // Gray is read as the BGR image with three equal planes.
  cv::Mat gray_bgr;
  cv::cvtColor(gray, gray_bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(from_gray, MakeJointDeepInput(gray_bgr, box, o));
}

TEST(JointDeepInput, AwkwardBoxesGiveFiniteInputs) {
  const cv::Mat image = RandomImage(120, 160, CV_8UC3, 3);
  const JointDeepInputOptions o;
  for (const cv::Rect2d& box :
       {cv::Rect2d(-20, -40, 30, 90), cv::Rect2d(150, 100, 30, 90),          // partly outside
        cv::Rect2d(-1000, 5000, 30, 90),                                     // wholly outside
        cv::Rect2d(50, 50, 0.2, 0.6), cv::Rect2d(50, 50, 0, 0),              // tiny, empty
        cv::Rect2d(50, 50, -5, -15), cv::Rect2d(-500, -900, 2000, 6000)}) {  // negative, huge
    const std::vector<float> in = MakeJointDeepInput(image, box, o);
    EXPECT_TRUE(AllFinite(in)) << box;
  }
  EXPECT_THROW(MakeJointDeepInput(image, cv::Rect2d(0, 0, INFINITY, 3), o), std::invalid_argument);
  // A flat image: luma and gradients have zero variance, and standardisation gives zeros, not
  // NaN (the tiled half-size channel is not flat: Y, U, V and the zero tile differ).
  const std::vector<float> flat = MakeJointDeepInput(cv::Mat(60, 60, CV_8UC3, cv::Scalar::all(9)),
                                                     cv::Rect2d(10, 5, 15, 45), o);
  EXPECT_TRUE(AllFinite(flat));
  for (size_t i = 0; i < 84 * 28; ++i) {
    ASSERT_EQ(flat[i], 0.f);                // luma
    ASSERT_EQ(flat[2 * 84 * 28 + i], 0.f);  // gradients
  }
}

TEST(JointDeepVerifier, ScoresAwkwardBoxesInRange) {
  JointDeepWeights w;
  w.params = InitialParams(w.arch, 5);
  const JointDeepVerifier verifier(w, CandidateOptions{});
  const cv::Mat image = RandomImage(240, 320, CV_8UC3, 4);
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  for (const cv::Mat* m : {&image, static_cast<const cv::Mat*>(&gray)}) {
    for (const cv::Rect2d& box : {cv::Rect2d(100, 50, 40, 120), cv::Rect2d(-30, 200, 40, 120),
                                  cv::Rect2d(310, -100, 40, 120), cv::Rect2d(5, 5, 0.5, 1.5)}) {
      const VerifierScore s = verifier.Score(*m, box);
      EXPECT_GE(s.score, 0.0);
      EXPECT_LE(s.score, 1.0);
      EXPECT_EQ(s.candidates, CandidateOptions{}.count());
      // The reported score is the best candidate's.
      EXPECT_NEAR(verifier.ScoreBox(*m, s.best_box), s.score, 1e-6);
    }
  }
  EXPECT_THROW(verifier.Score(cv::Mat(), cv::Rect2d(0, 0, 10, 30)), std::invalid_argument);
}

// jointdeep+hog: jointDeep's score and box, and HOG's score of that box as the second evidence;
// the plain verifiers give none.
TEST(JointDeepHogVerifier, HogScoresTheBoxJointDeepChose) {
  JointDeepWeights w;
  w.params = InitialParams(w.arch, 5);
  VerifierOptions o;
  o.kind = VerifierKind::kJointDeepHog;
  const std::unique_ptr<Verifier> both = MakeVerifier(o, &w);
  ASSERT_NE(both, nullptr);
  EXPECT_EQ(both->name(), "jointdeep+hog");
  const JointDeepVerifier jointdeep(w, o.candidates);
  const HogVerifier hog(o.candidates);
  const cv::Mat image = RandomImage(240, 320, CV_8UC3, 9);
  const cv::Rect2d box(100, 50, 40, 120);
  const VerifierScore s = both->Score(image, box);
  const VerifierScore j = jointdeep.Score(image, box);
  EXPECT_NEAR(s.score, j.score, 1e-9);
  EXPECT_EQ(s.best_box, j.best_box);
  EXPECT_NEAR(s.secondary_score, hog.ScoreBox(image, s.best_box), 1e-9);
  EXPECT_LT(j.secondary_score, 0);
  EXPECT_LT(hog.Score(image, box).secondary_score, 0);
  EXPECT_EQ(ParseVerifierKind("jointdeep+hog"), VerifierKind::kJointDeepHog);
  EXPECT_THROW(MakeVerifier(o, nullptr), std::invalid_argument);  // it needs the weights
}

// The stock HOG detector on an INRIA test image: the annotated person outscores the
// background windows of the same size around it.
TEST(HogVerifier, PersonOutscoresBackground) {
  STEREOPED_REQUIRE_DATA("inria_person_samples/person_009.png");
  const cv::Mat image =
      io::ReadImage(stereoped::testing::DataPath("inria_person_samples/person_009.png"));
  ASSERT_FALSE(image.empty());
  const HogVerifier hog{CandidateOptions{}};
  const cv::Rect2d person(173, 74, 149, 524);  // the annotation, (173, 74) - (322, 598)
  const VerifierScore p = hog.Score(image, person);
  EXPECT_GT(p.score, 0.5);
  for (const cv::Rect2d& bg :
       {cv::Rect2d(0, 0, 60, 180), cv::Rect2d(330, 300, 100, 300), cv::Rect2d(10, 400, 70, 210)}) {
    EXPECT_LT(hog.Score(image, bg).score, p.score) << bg;
  }
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(hog.Score(gray, person).score, 0.5);  // HOG needs no colour
  const VerifierScore tiny = hog.Score(image, cv::Rect2d(-5, -5, 0.1, 0.3));
  EXPECT_GE(tiny.score, 0.0);
  EXPECT_LE(tiny.score, 1.0);
}

// The hot loop picks its instruction set at run time; STEREOPED_CPU forces one (ctest runs this
// suite once more with STEREOPED_CPU=generic, so the portable path is tested on any machine).
TEST(ConvGemm, TheForcedPathIsTakenAndEveryPathComputesTheSameProduct) {
  const char* forced = std::getenv("STEREOPED_CPU");
  if (forced != nullptr && *forced != '\0') {
    if (ConvPathAvailable(forced)) {
      EXPECT_EQ(ConvGemmPath(), forced);
    } else {  // ignored: the best path there is
      EXPECT_NE(ConvGemmPath(), forced);
    }
  }
  const int m = 5, n = 37, k = 11;
  std::vector<float> a(m * k), b(k * n), bias(m), t(m * n), abs_t(m * n), c(m * n, 0.5f);
  for (int i = 0; i < m * k; ++i) a[i] = std::sin(0.3f * i);
  for (int i = 0; i < k * n; ++i) b[i] = std::cos(0.7f * i);
  for (int i = 0; i < m; ++i) bias[i] = 0.1f * i;
  ConvTanhGemm(m, n, k, a.data(), b.data(), bias.data(), t.data(), abs_t.data());
  for (int r = 0; r < m; ++r) {
    for (int col = 0; col < n; ++col) {
      double z = bias[r];
      for (int i = 0; i < k; ++i) z += static_cast<double>(a[r * k + i]) * b[i * n + col];
      EXPECT_NEAR(t[r * n + col], std::tanh(z), 1e-5);
      EXPECT_FLOAT_EQ(abs_t[r * n + col], std::abs(t[r * n + col]));
    }
  }
  // C += A B^T with B (n x k): here B^T is b read as n x k.
  ConvGemmAddABt(m, n, k, a.data(), b.data(), c.data());
  for (int r = 0; r < m; ++r) {
    for (int col = 0; col < n; ++col) {
      double z = 0.5;
      for (int i = 0; i < k; ++i) z += static_cast<double>(a[r * k + i]) * b[col * k + i];
      EXPECT_NEAR(c[r * n + col], z, 1e-4);
    }
  }
}

// Round to nearest even at 8 significant bits, as vcvtneps2bf16 does for normal numbers.
double RoundToBf16(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = (bits + 0x7FFFu + ((bits >> 16) & 1u)) & 0xFFFF0000u;
  float r;
  std::memcpy(&r, &bits, sizeof r);
  return r;
}

struct ConvCase {
  int channels, rows, cols, kernel, maps;
};

// The bfloat16 convolution against a double-precision one of the rounded operands (which it must
// match to float summation), and against the float one (which it must not quite match: the
// products really are rounded). Skipped on a path without it (the suite's generic-CPU and float
// runs, a CPU without AVX512_BF16): JointDeepScore.FollowsForward covers those.
TEST(ConvBf16, MatchesTheRoundedConvolution) {
  EXPECT_EQ(HaveConvBf16(), ConvGemmPath() == "avx512_bf16");
  if (!HaveConvBf16()) {
    GTEST_SKIP() << "the " << ConvGemmPath() << " path has no bfloat16 convolution";
  }
  // The paper's layer (64 maps: six-row blocks and a rest of 4), an odd patch, rows of output
  // wider than one 16-lane block with a tail, a single output position.
  const ConvCase cases[] = {
      {3, 84, 28, 9, 64}, {3, 14, 10, 3, 2}, {2, 13, 21, 5, 7}, {1, 9, 9, 9, 1}};
  for (const ConvCase& cc : cases) {
    const int patch = cc.channels * cc.kernel * cc.kernel;
    const int oy = cc.rows - cc.kernel + 1, ox = cc.cols - cc.kernel + 1;
    const std::vector<float> input =
        testing::RandomVector(static_cast<size_t>(cc.channels) * cc.rows * cc.cols, 5);
    const std::vector<float> w =
        testing::RandomVector(static_cast<size_t>(cc.maps) * patch, 6, 0.1f);
    const std::vector<float> bias = testing::RandomVector(cc.maps, 7, 0.2f);
    std::vector<float> out(static_cast<size_t>(cc.maps) * oy * ox, -1.0f);
    std::vector<uint32_t> scratch(
        ConvBf16ScratchWords(cc.channels, cc.rows, cc.cols, cc.kernel, cc.maps), 0xFFFFFFFFu);
    ConvAbsTanhBf16(cc.channels, cc.rows, cc.cols, cc.kernel, cc.maps, input.data(), w.data(),
                    bias.data(), out.data(), scratch.data());
    double off_float = 0.0;
    for (int m = 0; m < cc.maps; ++m) {
      for (int y = 0; y < oy; ++y) {
        for (int x = 0; x < ox; ++x) {
          double rounded = bias[m], exact = bias[m], magnitude = 0.0;
          for (int c = 0; c < cc.channels; ++c) {
            for (int ky = 0; ky < cc.kernel; ++ky) {
              for (int kx = 0; kx < cc.kernel; ++kx) {
                const float wv =
                    w[(static_cast<size_t>(m) * cc.channels + c) * cc.kernel * cc.kernel +
                      ky * cc.kernel + kx];
                const float xv =
                    input[(static_cast<size_t>(c) * cc.rows + y + ky) * cc.cols + x + kx];
                rounded += RoundToBf16(wv) * RoundToBf16(xv);
                exact += static_cast<double>(wv) * xv;
                magnitude += std::abs(static_cast<double>(wv) * xv);
              }
            }
          }
          const float got = out[(static_cast<size_t>(m) * oy + y) * ox + x];
          ASSERT_NEAR(got, std::abs(std::tanh(rounded)), 1e-6 + 2e-6 * magnitude)
              << cc.channels << "x" << cc.rows << "x" << cc.cols << " k" << cc.kernel << " map "
              << m << " at " << y << "," << x;
          off_float = std::max(off_float, std::abs(got - std::abs(std::tanh(exact))));
        }
      }
    }
    if (patch > 50) {
      EXPECT_GT(off_float, 1e-4) << "products not rounded to bfloat16?";
    }
    EXPECT_LT(off_float, 0.05);
  }
}

// Score equals Forward to bfloat16 rounding where the path has the bfloat16 convolution, exactly on
// the float paths (the suite runs once more on the generic and on the float AVX-512 path).
TEST(JointDeepScore, FollowsForward) {
  const char* forced = std::getenv("STEREOPED_CPU");
  if (forced != nullptr && *forced != '\0' && std::strcmp(forced, "avx512_bf16") != 0) {
    EXPECT_FALSE(HaveConvBf16()) << "STEREOPED_CPU=" << forced;
  }
  const JointDeepArchitecture arch = DefaultJointDeepArchitecture();
  const JointDeepNetwork net(arch, InitialParams(arch, 42));
  JointDeepActivations act;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const std::vector<float> input = testing::RandomVector(3 * 84 * 28, seed);
    const float forward = net.Forward(input.data(), &act);
    const float score = net.Score(input.data(), &act);
    if (HaveConvBf16()) {
      EXPECT_NEAR(score, forward, 0.01);
    } else {
      EXPECT_EQ(score, forward);
    }
    EXPECT_EQ(score, net.Score(input.data(), &act));  // deterministic, buffers reused
  }
}

}  // namespace
}  // namespace stereoped::verifier
