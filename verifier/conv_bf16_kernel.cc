// jointDeep's convolution layer for scoring, in bfloat16 on CPUs with AVX512_BF16: the input
// and the weights are rounded to bfloat16 (8 significant bits) and multiplied in pairs into
// float accumulators (vdpbf16ps), twice the products per instruction of a float FMA. Compiled
// only with those instruction sets (verifier/CMakeLists.txt); every symbol but the entry point is
// made local, like the float kernels' (conv_gemm_kernel.cc).

// GCC 12's own AVX-512 intrinsics (the undefined operand of the widening conversions) set off
// -Wmaybe-uninitialized; nothing of this file's is uninitialised.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include <Eigen/Core>
#include <cstdint>
#include <cstring>

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kLanes = 16;

inline __mmask16 TailMask(int count) {
  return count >= kLanes ? static_cast<__mmask16>(0xFFFF)
                         : static_cast<__mmask16>((1u << count) - 1u);
}

// 16 floats to 16 bfloat16 (round to nearest even), widened to the low halves of 32-bit lanes.
inline __m512i LowHalves(__m512 v) {
  return _mm512_cvtepu16_epi32(reinterpret_cast<__m256i>(_mm512_cvtneps_pbh(v)));
}

// The im2col matrix in pairs of rows: lane n of pair p holds rows 2p (low half) and 2p + 1 (high
// half) of column n, the operand layout of vdpbf16ps. Rows are (c, ky, kx); column n = y * ox + x
// for the output position (y, x); `stride` >= positions, a multiple of 16, the tail zeroed.
void PackInputPairs(int channels, int rows, int cols, int kernel, const float* input,
                    uint32_t* packed, int stride) {
  const int oy = rows - kernel + 1, ox = cols - kernel + 1;
  const int patch = channels * kernel * kernel, pairs = (patch + 1) / 2;
  for (int p = 0; p < pairs; ++p) {
    // The two rows' taps (c, ky, kx): where their first output row reads the input.
    const float* source[2] = {nullptr, nullptr};
    for (int half = 0; half < 2; ++half) {
      const int k = 2 * p + half;
      if (k >= patch) continue;
      const int c = k / (kernel * kernel), ky = (k / kernel) % kernel, kx = k % kernel;
      source[half] = input + (static_cast<size_t>(c) * rows + ky) * cols + kx;
    }
    uint32_t* dst = packed + static_cast<size_t>(p) * stride;
    for (int y = 0; y < oy; ++y) {
      const float* lo_row = source[0] + static_cast<size_t>(y) * cols;
      const float* hi_row =
          source[1] != nullptr ? source[1] + static_cast<size_t>(y) * cols : nullptr;
      for (int x = 0; x < ox; x += kLanes) {
        const __mmask16 mask = TailMask(ox - x);
        const __m512 lo = _mm512_maskz_loadu_ps(mask, lo_row + x);
        const __m512 hi =
            hi_row != nullptr ? _mm512_maskz_loadu_ps(mask, hi_row + x) : _mm512_setzero_ps();
        const __m512i pair = _mm512_or_si512(LowHalves(lo), _mm512_slli_epi32(LowHalves(hi), 16));
        _mm512_mask_storeu_epi32(dst + y * ox + x, mask, pair);
      }
    }
    const int positions = oy * ox;
    std::memset(dst + positions, 0, sizeof(uint32_t) * (stride - positions));
  }
}

// Weight rows to bfloat16, each padded with a zero to an even length: read as 32-bit words,
// word p of row m holds weights 2p (low half) and 2p + 1, the broadcast operand of vdpbf16ps.
void PackWeightPairs(int maps, int patch, const float* w, uint32_t* packed) {
  const int pairs = (patch + 1) / 2;
  for (int m = 0; m < maps; ++m) {
    uint32_t* words = packed + static_cast<size_t>(m) * pairs;
    words[pairs - 1] = 0;  // an odd patch's last word keeps a zero high half
    uint16_t* dst = reinterpret_cast<uint16_t*>(words);  // written by the (aliasing) intrinsic
    const float* row = w + static_cast<size_t>(m) * patch;
    for (int k = 0; k < patch; k += kLanes) {
      const __mmask16 mask = TailMask(patch - k);
      const __m256bh h = _mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(mask, row + k));
      _mm256_mask_storeu_epi16(dst + k, mask, reinterpret_cast<__m256i>(h));
    }
  }
}

// C rows m0 .. m0 + MB, columns n0 .. n0 + 16 NB (the last block cut at n): MB x NB accumulators
// of 16 lanes, one pair of products per lane and instruction.
template <int MB, int NB>
void Block(const uint32_t* w, const uint32_t* x, int pairs, int stride, int m0, int n0, int n,
           float* c) {
  __m512 acc[MB][NB];
  for (int i = 0; i < MB; ++i) {
    for (int j = 0; j < NB; ++j) acc[i][j] = _mm512_setzero_ps();
  }
  for (int p = 0; p < pairs; ++p) {
    __m512bh xv[NB];
    for (int j = 0; j < NB; ++j) {
      xv[j] = reinterpret_cast<__m512bh>(
          _mm512_loadu_si512(x + static_cast<size_t>(p) * stride + n0 + kLanes * j));
    }
    for (int i = 0; i < MB; ++i) {
      const __m512bh wv = reinterpret_cast<__m512bh>(
          _mm512_set1_epi32(static_cast<int>(w[static_cast<size_t>(m0 + i) * pairs + p])));
      for (int j = 0; j < NB; ++j) acc[i][j] = _mm512_dpbf16_ps(acc[i][j], xv[j], wv);
    }
  }
  for (int i = 0; i < MB; ++i) {
    float* row = c + static_cast<size_t>(m0 + i) * n;
    for (int j = 0; j < NB; ++j) {
      const int col = n0 + kLanes * j;
      _mm512_mask_storeu_ps(row + col, TailMask(n - col), acc[i][j]);
    }
  }
}

template <int NB>
void BlockRows(const uint32_t* w, const uint32_t* x, int maps, int pairs, int stride, int n0, int n,
               float* c) {
  // Six rows by four column blocks: 24 accumulators, four operand and one broadcast registers.
  constexpr int kRows = 6;
  int m0 = 0;
  for (; m0 + kRows <= maps; m0 += kRows) Block<kRows, NB>(w, x, pairs, stride, m0, n0, n, c);
  switch (maps - m0) {
    case 5:
      Block<5, NB>(w, x, pairs, stride, m0, n0, n, c);
      break;
    case 4:
      Block<4, NB>(w, x, pairs, stride, m0, n0, n, c);
      break;
    case 3:
      Block<3, NB>(w, x, pairs, stride, m0, n0, n, c);
      break;
    case 2:
      Block<2, NB>(w, x, pairs, stride, m0, n0, n, c);
      break;
    case 1:
      Block<1, NB>(w, x, pairs, stride, m0, n0, n, c);
      break;
    default:
      break;
  }
}

}  // namespace

// a = |tanh(W * im2col(input) + bias)|, maps x positions, row-major, W being maps x patch
// (channels x kernel x kernel, row-major). `scratch` holds ConvBf16ScratchWords(...) words.
extern "C" __attribute__((visibility("default"))) void stereoped_conv_abs_tanh_bf16(
    int channels, int rows, int cols, int kernel, int maps, const float* input, const float* w,
    const float* bias, float* abs_t, uint32_t* scratch) {
  const int patch = channels * kernel * kernel, pairs = (patch + 1) / 2;
  const int positions = (rows - kernel + 1) * (cols - kernel + 1);
  const int blocks = (positions + kLanes - 1) / kLanes, stride = blocks * kLanes;
  uint32_t* packed_w = scratch;
  uint32_t* packed_x = scratch + static_cast<size_t>(maps) * pairs;
  PackWeightPairs(maps, patch, w, packed_w);
  PackInputPairs(channels, rows, cols, kernel, input, packed_x, stride);
  constexpr int kBlocks = 4;
  int b = 0;
  for (; b + kBlocks <= blocks; b += kBlocks) {
    BlockRows<kBlocks>(packed_w, packed_x, maps, pairs, stride, b * kLanes, positions, abs_t);
  }
  switch (blocks - b) {
    case 3:
      BlockRows<3>(packed_w, packed_x, maps, pairs, stride, b * kLanes, positions, abs_t);
      break;
    case 2:
      BlockRows<2>(packed_w, packed_x, maps, pairs, stride, b * kLanes, positions, abs_t);
      break;
    case 1:
      BlockRows<1>(packed_w, packed_x, maps, pairs, stride, b * kLanes, positions, abs_t);
      break;
    default:
      break;
  }
  // The float kernels' activation (Eigen's tanh), on the bfloat16 products' float sums.
  Eigen::Map<RowMatrix> a(abs_t, maps, positions);
  const Eigen::Map<const Eigen::VectorXf> bv(bias, maps);
  a.colwise() += bv;
  a = a.array().tanh().abs();
}
