// Sanitizer build only (tests/verifier/CMakeLists.txt): there the conv GEMM kernels are not
// instrumented, and ConvTanhGemm / ConvGemmAddABt check their operands' extents instead. A
// buffer one float short, or freed, must still stop the run and name the operand.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "verifier/conv_gemm.h"

namespace stereoped::verifier {
namespace {

constexpr int kM = 4, kN = 6, kK = 5;

TEST(ConvGemmOperands, AShortOperandStopsTheRunNamingIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  std::vector<float> a(kM * kK, 0.5f), bias(kM, 0.0f), t(kM * kN), abs_t(kM * kN);
  std::vector<float> short_b(kK * kN - 1, 0.5f);
  EXPECT_DEATH(
      ConvTanhGemm(kM, kN, kK, a.data(), short_b.data(), bias.data(), t.data(), abs_t.data()),
      "operand B");
  std::vector<float> short_c(kM * kN - 1);
  std::vector<float> b(kN * kK, 0.5f);
  EXPECT_DEATH(ConvGemmAddABt(kM, kN, kK, a.data(), b.data(), short_c.data()), "operand C");
  // The full-size operands pass.
  std::vector<float> full_b(kK * kN, 0.5f);
  ConvTanhGemm(kM, kN, kK, a.data(), full_b.data(), bias.data(), t.data(), abs_t.data());
  EXPECT_NEAR(t[0], std::tanh(kK * 0.25f), 1e-6f);
}

TEST(ConvGemmOperands, AFreedOperandStopsTheRun) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  std::vector<float> b(kK * kN, 0.5f), c(kM * kN);
  auto a = std::make_unique<std::vector<float>>(kM * kK, 0.5f);
  const float* freed = a->data();
  a.reset();
  EXPECT_DEATH(ConvGemmAddABt(kM, kN, kK, freed, b.data(), c.data()), "operand A");
}

// The bfloat16 convolution checks its operands the same way, scratch included. Where the path
// has none (a CPU without AVX512_BF16), calling it stops the run, saying so.
TEST(ConvGemmOperands, TheBf16ConvolutionChecksItsOperands) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const int channels = 2, rows = 7, cols = 6, kernel = 3, maps = 3;
  const int positions = (rows - kernel + 1) * (cols - kernel + 1);
  std::vector<float> input(channels * rows * cols, 0.5f),
      w(maps * channels * kernel * kernel, 0.5f);
  std::vector<float> bias(maps, 0.0f), out(maps * positions);
  const size_t words = ConvBf16ScratchWords(channels, rows, cols, kernel, maps);
  std::vector<uint32_t> scratch(words), short_scratch(words - 1);
  if (!HaveConvBf16()) {
    EXPECT_DEATH(ConvAbsTanhBf16(channels, rows, cols, kernel, maps, input.data(), w.data(),
                                 bias.data(), out.data(), scratch.data()),
                 "no bfloat16 convolution");
    return;
  }
  EXPECT_DEATH(ConvAbsTanhBf16(channels, rows, cols, kernel, maps, input.data(), w.data(),
                               bias.data(), out.data(), short_scratch.data()),
               "operand scratch");
  std::vector<float> short_input(input.size() - 1, 0.5f);
  EXPECT_DEATH(ConvAbsTanhBf16(channels, rows, cols, kernel, maps, short_input.data(), w.data(),
                               bias.data(), out.data(), scratch.data()),
               "operand input");
  ConvAbsTanhBf16(channels, rows, cols, kernel, maps, input.data(), w.data(), bias.data(),
                  out.data(), scratch.data());
  EXPECT_NEAR(out[0], std::tanh(channels * kernel * kernel * 0.25f), 1e-6f);
}

}  // namespace
}  // namespace stereoped::verifier
