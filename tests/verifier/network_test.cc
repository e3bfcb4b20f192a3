// jointDeep layers and network: gradients against central differences, known answers on a
// hand-set network, determinism.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "tests/verifier/tiny_network.h"
#include "verifier/jointdeep_conv.h"
#include "verifier/jointdeep_network.h"
#include "verifier/jointdeep_parts.h"
#include "verifier/jointdeep_pool.h"
#include "verifier/jointdeep_visibility.h"

namespace stereoped::verifier {
namespace {
using testing::RandomVector;
using testing::TinyArchitecture;

constexpr float kEps = 1e-3f;

// Compares `analytic` with central differences of `loss` over the entries of `x` (all, or every
// `stride`-th), perturbing x in place.
void ExpectGradient(const std::function<double()>& loss, float* x, size_t n, const float* analytic,
                    const std::string& what, size_t stride = 1) {
  int checked = 0;
  for (size_t i = 0; i < n; i += stride) {
    const float saved = x[i];
    x[i] = saved + kEps;
    const double up = loss();
    x[i] = saved - kEps;
    const double down = loss();
    x[i] = saved;
    const double numeric = (up - down) / (2.0 * kEps);
    EXPECT_NEAR(analytic[i], numeric, 2e-3 + 2e-2 * std::abs(numeric)) << what << "[" << i << "]";
    ++checked;
  }
  EXPECT_GT(checked, 0) << what;
}

TEST(JointDeepLayers, ConvTanhGradient) {
  ConvGeometry g;
  g.channels = 3;
  g.rows = 7;
  g.cols = 6;
  g.kernel = 3;
  g.maps = 2;
  std::vector<float> input = RandomVector(3 * 7 * 6, 1);
  std::vector<float> w = RandomVector(g.maps * g.patch(), 2, 0.3f);
  std::vector<float> b = RandomVector(g.maps, 3, 0.3f);
  const std::vector<float> r = RandomVector(g.maps * g.positions(), 4);
  std::vector<float> cols(g.patch() * g.positions()), t(r.size()), a(r.size());
  auto loss = [&] {
    Im2Col(g, input.data(), cols.data());
    ConvTanhForward(g, cols.data(), w.data(), b.data(), t.data(), a.data());
    double sum = 0;
    for (size_t i = 0; i < a.size(); ++i) sum += static_cast<double>(r[i]) * a[i];
    return sum;
  };
  loss();
  std::vector<float> d_a = r, d_w(w.size(), 0.f), d_b(b.size(), 0.f);
  ConvTanhBackward(g, cols.data(), t.data(), d_a.data(), d_w.data(), d_b.data());
  ExpectGradient(loss, w.data(), w.size(), d_w.data(), "conv_w");
  ExpectGradient(loss, b.data(), b.size(), d_b.data(), "conv_b");
}

TEST(JointDeepLayers, Im2ColMatchesDirectConvolution) {
  ConvGeometry g;
  g.channels = 2;
  g.rows = 6;
  g.cols = 5;
  g.kernel = 3;
  g.maps = 3;
  const std::vector<float> input = RandomVector(2 * 6 * 5, 5);
  const std::vector<float> w = RandomVector(g.maps * g.patch(), 6, 0.3f);
  const std::vector<float> b = RandomVector(g.maps, 7, 0.3f);
  std::vector<float> cols(g.patch() * g.positions()), t(g.maps * g.positions()), a(t.size());
  Im2Col(g, input.data(), cols.data());
  ConvTanhForward(g, cols.data(), w.data(), b.data(), t.data(), a.data());
  for (int m = 0; m < g.maps; ++m) {
    for (int y = 0; y < g.out_rows(); ++y) {
      for (int x = 0; x < g.out_cols(); ++x) {
        double z = b[m];
        for (int c = 0; c < g.channels; ++c) {
          for (int ky = 0; ky < g.kernel; ++ky) {
            for (int kx = 0; kx < g.kernel; ++kx) {
              z += w[((m * g.channels + c) * g.kernel + ky) * g.kernel + kx] *
                   input[(c * g.rows + y + ky) * g.cols + x + kx];
            }
          }
        }
        const int i = m * g.positions() + y * g.out_cols() + x;
        EXPECT_NEAR(t[i], std::tanh(z), 1e-5);
        EXPECT_NEAR(a[i], std::abs(std::tanh(z)), 1e-5);
      }
    }
  }
}

TEST(JointDeepLayers, AvgPoolGradient) {
  const int maps = 2, rows = 6, cols = 4, pool = 2;
  std::vector<float> in = RandomVector(maps * rows * cols, 8);
  const std::vector<float> r = RandomVector(maps * 3 * 2, 9);
  std::vector<float> out(r.size()), row_sum(cols);
  auto loss = [&] {
    AvgPoolForward(maps, rows, cols, pool, in.data(), out.data(), row_sum.data());
    double s = 0;
    for (size_t i = 0; i < out.size(); ++i) s += static_cast<double>(r[i]) * out[i];
    return s;
  };
  std::vector<float> d_in(in.size());
  AvgPoolBackward(maps, rows, cols, pool, r.data(), d_in.data());
  ExpectGradient(loss, in.data(), in.size(), d_in.data(), "pool input");
  // Known answer: the mean of each 2x2 cell.
  AvgPoolForward(maps, rows, cols, pool, in.data(), out.data(), row_sum.data());
  EXPECT_NEAR(out[0], (in[0] + in[1] + in[4] + in[5]) / 4, 1e-6);
}

// Checks one part's gradients (filter, bias, deformation, pooled input).
void CheckPartGradient(const PartSpec& spec, unsigned seed) {
  PartGrid grid;
  grid.maps = 2;
  grid.rows = 6;
  grid.cols = 4;
  grid.max_displacement = 1;
  std::vector<float> pooled = RandomVector(grid.maps * grid.rows * grid.cols, seed);
  std::vector<float> w = RandomVector(grid.maps * spec.rows * spec.cols, seed + 1, 0.5f);
  for (int m = 0; m < grid.maps; ++m) {
    for (int i = 0; i < spec.rows; ++i) {
      for (int j = 0; j < spec.cols; ++j) {
        if (spec.IsZeroed(i, j)) w[(i * spec.cols + j) * grid.maps + m] = 0;
      }
    }
  }
  std::vector<float> b = {0.3f};
  std::vector<float> deform = {0.2f, 0.1f, 0.15f, -0.05f};
  const float r = 1.7f;
  auto loss = [&] {
    return static_cast<double>(r) *
           PartForward(spec, grid, pooled.data(), w.data(), b[0], deform.data()).score;
  };
  const PartOutput out = PartForward(spec, grid, pooled.data(), w.data(), b[0], deform.data());
  std::vector<float> d_pooled(pooled.size(), 0.f), d_w(w.size(), 0.f), d_b(1, 0.f),
      d_deform(4, 0.f);
  PartBackward(spec, grid, pooled.data(), w.data(), out, r, d_pooled.data(), d_w.data(), d_b.data(),
               d_deform.data());
  ExpectGradient(loss, pooled.data(), pooled.size(), d_pooled.data(), "part pooled");
  ExpectGradient(loss, b.data(), 1, d_b.data(), "part b");
  ExpectGradient(loss, deform.data(), 4, d_deform.data(), "part deform");
  // Zeroed cells have no gradient (they stay 0); the others match central differences.
  for (int m = 0; m < grid.maps; ++m) {
    for (int i = 0; i < spec.rows; ++i) {
      for (int j = 0; j < spec.cols; ++j) {
        const int k = (i * spec.cols + j) * grid.maps + m;
        if (spec.IsZeroed(i, j)) {
          EXPECT_EQ(d_w[k], 0.f);
        } else {
          ExpectGradient(loss, &w[k], 1, &d_w[k], "part w");
        }
      }
    }
  }
}

TEST(JointDeepLayers, PartGradient) {
  PartSpec movable;
  movable.rows = 2;
  movable.cols = 2;
  movable.anchor_row = 2;
  movable.anchor_col = 1;
  CheckPartGradient(movable, 10);
  PartSpec zeroed = movable;
  zeroed.rows = 3;
  zeroed.cols = 3;
  zeroed.anchor_row = 1;
  zeroed.zero_row = 1;
  zeroed.zero_col = 2;
  zeroed.zero_rows = 2;
  zeroed.zero_cols = 1;
  CheckPartGradient(zeroed, 20);
  PartSpec root;
  root.rows = 6;
  root.cols = 4;
  root.fixed = true;
  CheckPartGradient(root, 30);
}

TEST(JointDeepLayers, DeformationKnownAnswer) {
  // One map, 3x3 grid, a 1x1 part anchored at the centre: the corner's 3.0 minus the cost
  // 1 dx^2 + 1 dy^2 = 2 beats the centre's 0.5.
  PartGrid grid;
  grid.maps = 1;
  grid.rows = 3;
  grid.cols = 3;
  grid.max_displacement = 1;
  PartSpec spec;
  spec.anchor_row = 1;
  spec.anchor_col = 1;
  const std::vector<float> pooled = {3.0f, 0, 0, 0, 0.5f, 0, 0, 0, 0};
  const float w = 1.0f, deform[4] = {1.0f, 0.0f, 1.0f, 0.0f};
  PartOutput out = PartForward(spec, grid, pooled.data(), &w, 0.25f, deform);
  EXPECT_EQ(out.best_row, 0);
  EXPECT_EQ(out.best_col, 0);
  EXPECT_FLOAT_EQ(out.score, 3.0f - 2.0f + 0.25f);
  // With a displacement limit of 0 the part stays at its anchor.
  grid.max_displacement = 0;
  out = PartForward(spec, grid, pooled.data(), &w, 0.25f, deform);
  EXPECT_EQ(out.best_row, 1);
  EXPECT_FLOAT_EQ(out.score, 0.75f);
  // A linear term moves it: -1 dx makes the left column cheaper... but still not below 0.5.
  grid.max_displacement = 1;
  const float linear[4] = {1.0f, 10.0f, 1.0f, 0.0f};
  out = PartForward(spec, grid, pooled.data(), &w, 0.0f, linear);
  EXPECT_EQ(out.best_col, 0);  // dx = -1: cost 1 - 10 + 1 = -8 -> 3 + 8 = 11
  EXPECT_FLOAT_EQ(out.score, 11.0f);
}

TEST(JointDeepLayers, VisibilityGradient) {
  const JointDeepArchitecture arch = DefaultJointDeepArchitecture();
  JointDeepParams p = InitialParams(arch, 3);
  for (float& x : p.cls_w) x *= 5;  // larger output weights give gradients well above noise
  std::vector<float> s = RandomVector(arch.parts.size(), 11);
  for (float label : {0.0f, 1.0f}) {
    JointDeepParams grad = ZeroParams(arch);
    VisibilityOutput out;
    VisibilityForward(arch, p, s.data(), &out);
    std::vector<float> d_s(s.size());
    VisibilityBackward(arch, p, out, out.y - label, d_s.data(), &grad);
    auto loss = [&] {
      VisibilityOutput o;
      VisibilityForward(arch, p, s.data(), &o);
      return CrossEntropyFromLogit(o.logit, label);
    };
    ExpectGradient(loss, s.data(), s.size(), d_s.data(), "scores");
    ExpectGradient(loss, p.vis2_w.data(), p.vis2_w.size(), grad.vis2_w.data(), "vis2_w");
    ExpectGradient(loss, p.vis2_b.data(), p.vis2_b.size(), grad.vis2_b.data(), "vis2_b");
    ExpectGradient(loss, p.vis3_w.data(), p.vis3_w.size(), grad.vis3_w.data(), "vis3_w");
    ExpectGradient(loss, p.vis3_b.data(), p.vis3_b.size(), grad.vis3_b.data(), "vis3_b");
    ExpectGradient(loss, p.cls_w.data(), p.cls_w.size(), grad.cls_w.data(), "cls_w");
    ExpectGradient(loss, &p.cls_b, 1, &grad.cls_b, "cls_b");
  }
}

TEST(JointDeepNetwork, FullGradient) {
  const JointDeepArchitecture arch = TinyArchitecture();
  JointDeepParams params = InitialParams(arch, 5);
  // Larger weights than the initialisation so that every layer's gradient is well above the
  // float noise of the central differences.
  for (std::vector<float>& w : params.part_w) {
    for (float& x : w) x *= 2;
  }
  for (float& x : params.vis2_w) x *= 4;
  for (float& x : params.vis3_w) x *= 4;
  for (float& x : params.cls_w) x *= 8;
  ApplyConstraints(arch, &params);
  const std::vector<float> input =
      RandomVector(arch.input_channels * arch.input_rows * arch.input_cols, 12);
  for (float label : {1.0f, 0.0f}) {
    JointDeepNetwork net(arch, params);
    JointDeepActivations act;
    net.Forward(input.data(), &act);
    JointDeepParams grad = ZeroParams(arch);
    const double loss0 = net.Backward(act, label, true, &grad);

    EXPECT_NEAR(loss0, CrossEntropyFromLogit(act.visibility.logit, label), 1e-9);
    // Every layer's gradient is far above the differences' noise (2e-3), so the check has teeth.
    std::vector<const std::vector<float>*> layers = {&grad.conv_w, &grad.deform_w, &grad.vis2_w,
                                                     &grad.vis3_w};
    std::vector<float> all_parts;
    for (const std::vector<float>& w : grad.part_w)
      all_parts.insert(all_parts.end(), w.begin(), w.end());
    layers.push_back(&all_parts);
    for (const std::vector<float>* v : layers) {
      float largest = 0;
      for (float x : *v) largest = std::max(largest, std::abs(x));
      EXPECT_GT(largest, 0.02f);
    }
    JointDeepParams probe = params;
    auto loss = [&] {
      JointDeepNetwork n(arch, probe);
      JointDeepActivations a;
      return CrossEntropyFromLogit(n.ForwardLogit(input.data(), &a), label);
    };
    std::vector<ParamTensor> p = NamedTensors(arch, &probe);
    std::vector<ParamTensor> g = NamedTensors(arch, &grad);
    for (size_t t = 0; t < p.size(); ++t) {
      if (p[t].name.rfind("part_w.", 0) == 0) {
        // Zeroed cells are constrained to 0 and get no gradient; check the others.
        const PartSpec& s = arch.parts[std::stoi(p[t].name.substr(7))];
        for (size_t k = 0; k < p[t].size; ++k) {
          const int cell = static_cast<int>(k) / arch.conv_maps;  // rows x cols x maps
          if (s.IsZeroed(cell / s.cols, cell % s.cols)) {
            EXPECT_EQ(g[t].data[k], 0.f);
          } else if (k % 3 == 0) {
            ExpectGradient(loss, p[t].data + k, 1, g[t].data + k, p[t].name);
          }
        }
        continue;
      }
      ExpectGradient(loss, p[t].data, p[t].size, g[t].data, p[t].name, p[t].size > 40 ? 7 : 1);
    }
    // Frozen conv: no conv gradient, the rest unchanged.
    JointDeepParams frozen = ZeroParams(arch);
    net.Backward(act, label, false, &frozen);
    for (float x : frozen.conv_w) EXPECT_EQ(x, 0.f);
    EXPECT_EQ(frozen.cls_w, grad.cls_w);
  }
}

// A hand-set network: 1 channel 4x4 input, one 3x3 map, pool 2 -> a 1x1 grid, one part per
// level. Expected values computed by hand (python, double precision).
TEST(JointDeepNetwork, KnownAnswerForward) {
  JointDeepArchitecture a;
  a.input_channels = 1;
  a.input_rows = 4;
  a.input_cols = 4;
  a.conv_maps = 1;
  a.kernel = 3;
  a.pool = 2;
  a.max_displacement = 1;
  PartSpec p1, p2, p3;
  p1.level = 1;
  p2.level = 2;
  p3.level = 3;
  p3.fixed = true;
  a.parts = {p1, p2, p3};
  a.level2_inputs = {{0}};
  a.level3_inputs = {{0}};
  JointDeepParams w = ZeroParams(a);
  for (int k = 0; k < 9; ++k) w.conv_w[k] = 0.01f * (k + 1);
  w.conv_b = {-0.2f};
  w.part_w = {{2.0f}, {1.0f}, {-1.0f}};
  w.part_b = {-1.0f, 0.0f, 0.5f};
  w.vis2_w = {0.5f};
  w.vis2_b = {-0.2f};
  w.vis3_w = {1.0f};
  w.vis3_b = {-0.1f};
  w.cls_w = {2.0f};
  w.cls_b = -0.5f;
  std::vector<float> input(16);
  for (int i = 0; i < 16; ++i) input[i] = 0.1f * i;
  JointDeepNetwork net(a, w);
  JointDeepActivations act;
  const float y = net.Forward(input.data(), &act);
  // conv z = 0.103, 0.148, 0.283, 0.328; pooled = mean |tanh z|.
  EXPECT_NEAR(act.pooled[0], 0.21049199951103298, 1e-6);
  EXPECT_NEAR(act.scores[0], -0.579016000977934, 1e-6);
  EXPECT_NEAR(act.scores[1], 0.21049199951103298, 1e-6);
  EXPECT_NEAR(act.scores[2], 0.289508000488967, 1e-6);
  EXPECT_NEAR(act.visibility.h1[0], 0.3591590432424775, 1e-6);
  EXPECT_NEAR(act.visibility.h2[0], 0.5473753379625415, 1e-6);
  EXPECT_NEAR(act.visibility.h3[0], 0.6763139525585381, 1e-6);
  EXPECT_NEAR(act.visibility.logit, 0.8526279051170762, 1e-6);
  EXPECT_NEAR(y, 0.7011181148257888, 1e-6);
}

TEST(JointDeepNetwork, ForwardIsDeterministic) {
  const JointDeepArchitecture arch = DefaultJointDeepArchitecture();
  const JointDeepParams params = InitialParams(arch, 42);
  EXPECT_EQ(params.conv_w, InitialParams(arch, 42).conv_w);  // seeded initialisation
  EXPECT_NE(params.conv_w, InitialParams(arch, 43).conv_w);
  const std::vector<float> input = RandomVector(3 * 84 * 28, 13);
  const JointDeepNetwork a(arch, params), b(arch, params);
  JointDeepActivations act_a, act_b;
  const float logit = a.ForwardLogit(input.data(), &act_a);
  EXPECT_EQ(logit, a.ForwardLogit(input.data(), &act_a));  // same buffers, again
  EXPECT_EQ(logit, b.ForwardLogit(input.data(), &act_b));  // another network and buffers
  EXPECT_TRUE(std::isfinite(logit));
  // The paper's network: 64 x 243 x 1520 conv multiply-accumulates dominate.
  EXPECT_NEAR(a.ForwardMacs(), 64.0 * 243 * 1520, 0.05 * 64.0 * 243 * 1520);
}

TEST(JointDeepArchitecture, ChecksShapes) {
  EXPECT_NO_THROW(DefaultJointDeepArchitecture().Check());
  EXPECT_NO_THROW(TinyArchitecture().Check());
  JointDeepArchitecture a = DefaultJointDeepArchitecture();
  a.input_rows = 85;  // 77 conv rows, not a multiple of 4
  EXPECT_THROW(a.Check(), std::invalid_argument);
  a = DefaultJointDeepArchitecture();
  a.parts[0].anchor_row = 17;  // a 3-row part from row 17 leaves the 19-row grid
  EXPECT_THROW(a.Check(), std::invalid_argument);
  a = DefaultJointDeepArchitecture();
  a.level2_inputs[0] = {6};  // level 1 has 6 units
  EXPECT_THROW(a.Check(), std::invalid_argument);
  JointDeepParams p = ZeroParams(DefaultJointDeepArchitecture());
  p.part_w[3].pop_back();
  EXPECT_THROW(JointDeepNetwork(DefaultJointDeepArchitecture(), p), std::invalid_argument);
}

TEST(JointDeepParams, ConstraintsHold) {
  const JointDeepArchitecture arch = DefaultJointDeepArchitecture();
  JointDeepParams p = InitialParams(arch, 1);
  for (float& x : p.vis2_w) x = -1;
  for (float& x : p.vis3_b) x = 1;
  for (float& x : p.deform_w) x = -1;
  for (std::vector<float>& w : p.part_w) std::fill(w.begin(), w.end(), 1.f);
  ApplyConstraints(arch, &p);
  const int n1 = arch.PartCount(1);
  for (int j = 0; j < arch.PartCount(2); ++j) {
    for (int i = 0; i < n1; ++i) {
      const bool linked = std::count(arch.level2_inputs[j].begin(), arch.level2_inputs[j].end(), i);
      EXPECT_EQ(p.vis2_w[j * n1 + i], linked ? 0.01f : 0.f);
    }
  }
  for (float b : p.vis3_b) EXPECT_EQ(b, -0.1f);
  EXPECT_EQ(p.deform_w[0], 0.01f);
  EXPECT_EQ(p.deform_w[1], -1.f);
  const int root = 17;  // fixed
  EXPECT_EQ(p.deform_w[4 * root], 0.f);
  // Part 19 (index 18): its lower right 7x2 corner is zero, the rest kept.
  const PartSpec& s = arch.parts[18];
  EXPECT_EQ(p.part_w[18][(14 * s.cols + 4) * arch.conv_maps], 0.f);
  EXPECT_EQ(p.part_w[18][(14 * s.cols + 0) * arch.conv_maps], 1.f);
}

}  // namespace
}  // namespace stereoped::verifier
