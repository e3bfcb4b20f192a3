#include "stereo/remap_halving.h"

#include <opencv2/imgproc.hpp>

#include "common/cpu_paths.h"
#include "stereo/area_halving.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define STEREOPED_REMAP_AVX512 1
#endif

namespace stereoped::stereo {
namespace {

// OpenCV's bilinear remap of 8-bit images: the map's 1/32 px fraction (fy << 5 | fx) weighs the
// four taps by 32 (32 - fx)(32 - fy) ... in units of 2^-15 and rounds by adding 2^14; that sum,
// factored, is (32 - fy) top + fy bottom with top = (32 - fx) v00 + fx v01, rounded by 2^9 and
// shifted by 10. (Its table's weight for fx = fy = 0 is 32767, not 32768, plus 1 on v11: the
// same result, v00.) Taps outside the image read the border value 0.
int RemapPixel(const cv::Mat& src, int sx, int sy, int fraction) {
  const int fx = fraction & 31, fy = (fraction >> 5) & 31;
  auto at = [&src](int x, int y) {
    return x >= 0 && y >= 0 && x < src.cols && y < src.rows ? int{src.ptr<uchar>(y)[x]} : 0;
  };
  const int top = at(sx, sy) * (32 - fx) + at(sx + 1, sy) * fx;
  const int bottom = at(sx, sy + 1) * (32 - fx) + at(sx + 1, sy + 1) * fx;
  return ((32 - fy) * top + fy * bottom + 512) >> 10;
}

// Output pixels [begin, end) of half row `v`, one remapped pixel at a time.
void HalveRowScalar(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2, int v, int begin,
                    int end, uchar* out) {
  for (int u = begin; u < end; ++u) {
    int sum = 0;
    for (int dy = 0; dy < 2; ++dy) {
      const short* xy = map1.ptr<short>(2 * v + dy);
      const ushort* fraction = map2.ptr<ushort>(2 * v + dy);
      for (int dx = 0; dx < 2; ++dx) {
        const int x = 2 * u + dx;
        sum += RemapPixel(src, xy[2 * x], xy[2 * x + 1], fraction[x]);
      }
    }
    out[u] = static_cast<uchar>((sum + 2) >> 2);
  }
}

#if defined(STEREOPED_REMAP_AVX512)
#define STEREOPED_AVX512 __attribute__((target("avx512f,avx512bw")))
// GCC 12's own AVX-512 intrinsics (the undefined operand of their shifts and conversions) set off
// -Wmaybe-uninitialized; nothing of this file's is uninitialised.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// Whether all 16 pixels' four taps, read as two 4-byte words from (x, y) and (x, y + 1), lie in
// the image: x < cols - 3 (the word's last byte is x + 3), y < rows - 1.
STEREOPED_AVX512 inline __mmask16 TapsInside(__m512i xy, __m512i x_limit, __m512i y_limit) {
  const __m512i x = _mm512_srai_epi32(_mm512_slli_epi32(xy, 16), 16);
  const __m512i y = _mm512_srai_epi32(xy, 16);
  return _mm512_cmplt_epu32_mask(x, x_limit) & _mm512_cmplt_epu32_mask(y, y_limit);
}

// The low two bytes of each 32-bit lane as two 16-bit lanes.
STEREOPED_AVX512 inline __m512i BytePairs(__m512i words) {
  return _mm512_or_si512(_mm512_and_si512(words, _mm512_set1_epi32(0xff)),
                         _mm512_slli_epi32(_mm512_and_si512(words, _mm512_set1_epi32(0xff00)), 8));
}

// 16 remapped pixels of one row, in 32-bit lanes (all taps inside).
STEREOPED_AVX512 inline __m512i Remap16(const uchar* src, int step, const short* xy,
                                        const ushort* fraction) {
  const __m512i map = _mm512_loadu_si512(xy);
  const __m512i x = _mm512_srai_epi32(_mm512_slli_epi32(map, 16), 16);
  const __m512i y = _mm512_srai_epi32(map, 16);
  const __m512i offset = _mm512_add_epi32(_mm512_mullo_epi32(y, _mm512_set1_epi32(step)), x);
  const __m512i upper = _mm512_i32gather_epi32(offset, src, 1);
  const __m512i lower =
      _mm512_i32gather_epi32(_mm512_add_epi32(offset, _mm512_set1_epi32(step)), src, 1);
  const __m512i f = _mm512_and_si512(
      _mm512_cvtepu16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(fraction))),
      _mm512_set1_epi32(1023));
  const __m512i fx = _mm512_and_si512(f, _mm512_set1_epi32(31));
  const __m512i fy = _mm512_srli_epi32(f, 5);
  const __m512i thirty_two = _mm512_set1_epi32(32);
  // (32 - f, f) as 16-bit pairs: vpmaddwd takes the weighted sums of the tap pairs.
  const __m512i wx = _mm512_or_si512(_mm512_sub_epi32(thirty_two, fx), _mm512_slli_epi32(fx, 16));
  const __m512i wy = _mm512_or_si512(_mm512_sub_epi32(thirty_two, fy), _mm512_slli_epi32(fy, 16));
  const __m512i top = _mm512_madd_epi16(BytePairs(upper), wx);
  const __m512i bottom = _mm512_madd_epi16(BytePairs(lower), wx);
  const __m512i sum = _mm512_madd_epi16(_mm512_or_si512(top, _mm512_slli_epi32(bottom, 16)), wy);
  return _mm512_srli_epi32(_mm512_add_epi32(sum, _mm512_set1_epi32(512)), 10);
}

STEREOPED_AVX512 void RemapAndHalveAvx512(const cv::Mat& src, const cv::Mat& map1,
                                          const cv::Mat& map2, cv::Mat* dst) {
  const int step = static_cast<int>(src.step);
  const __m512i x_limit = _mm512_set1_epi32(src.cols - 3);
  const __m512i y_limit = _mm512_set1_epi32(src.rows - 1);
  for (int v = 0; v < dst->rows; ++v) {
    const short* xy[2] = {map1.ptr<short>(2 * v), map1.ptr<short>(2 * v + 1)};
    const ushort* fraction[2] = {map2.ptr<ushort>(2 * v), map2.ptr<ushort>(2 * v + 1)};
    uchar* out = dst->ptr<uchar>(v);
    int u = 0;
    for (; u + 8 <= dst->cols; u += 8) {
      const int x = 2 * u;  // 16 full-size pixels, 8 output ones
      const __mmask16 inside = TapsInside(_mm512_loadu_si512(xy[0] + 2 * x), x_limit, y_limit) &
                               TapsInside(_mm512_loadu_si512(xy[1] + 2 * x), x_limit, y_limit);
      if (inside != 0xFFFF) {  // near the border: the taps one by one
        HalveRowScalar(src, map1, map2, v, u, u + 8, out);
        continue;
      }
      const __m512i two_rows =
          _mm512_add_epi32(Remap16(src.data, step, xy[0] + 2 * x, fraction[0] + x),
                           Remap16(src.data, step, xy[1] + 2 * x, fraction[1] + x));
      // Neighbouring lanes summed into each 64-bit lane's low half, rounded, halved twice.
      const __m512i blocks = _mm512_add_epi64(two_rows, _mm512_srli_epi64(two_rows, 32));
      const __m512i means = _mm512_srli_epi64(
          _mm512_add_epi64(_mm512_and_si512(blocks, _mm512_set1_epi64(0xffffffff)),
                           _mm512_set1_epi64(2)),
          2);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(out + u), _mm512_cvtepi64_epi8(means));
    }
    HalveRowScalar(src, map1, map2, v, u, dst->cols, out);
  }
  // The callers' SSE code (OpenCV's SGBM next) runs at a fraction of its speed with the vector
  // registers' upper halves left dirty (measured: the matcher 10 -> 27 ms); GCC's own vzeroupper
  // does not cover every way out of this loop.
  _mm256_zeroupper();
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

bool UseAvx512() {
  static const bool use = [] {
    if (!common::CpuPathAllowed("avx512")) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
  }();
  return use;
}
#else
bool UseAvx512() { return false; }
#endif

}  // namespace

std::string RemapAndHalvePath() { return UseAvx512() ? "avx512" : "generic"; }

void RemapAndHalvePerPixel(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2,
                           cv::Mat* dst) {
  CV_Assert(src.type() == CV_8UC1 && map1.type() == CV_16SC2 && map2.type() == CV_16UC1 &&
            map1.size() == map2.size() && map1.cols % 2 == 0 && map1.rows % 2 == 0 &&
            dst->data != src.data);
  dst->create(map1.rows / 2, map1.cols / 2, CV_8UC1);
  for (int v = 0; v < dst->rows; ++v) HalveRowScalar(src, map1, map2, v, 0, dst->cols, dst->ptr(v));
}

bool RemapAndHalve(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2, cv::Mat* scratch,
                   cv::Mat* dst) {
  if (src.type() != CV_8UC1 || src.empty() || map1.type() != CV_16SC2 || map2.type() != CV_16UC1 ||
      map1.size() != map2.size() || map1.empty() || map1.cols % 2 != 0 || map1.rows % 2 != 0 ||
      dst->data == src.data) {
    return false;
  }
#if defined(STEREOPED_REMAP_AVX512)
  if (UseAvx512() && src.cols >= 4 && src.rows >= 2) {
    dst->create(map1.rows / 2, map1.cols / 2, CV_8UC1);
    RemapAndHalveAvx512(src, map1, map2, dst);
    return true;
  }
#endif
  cv::remap(src, *scratch, map1, map2, cv::INTER_LINEAR);
  return HalveByArea(*scratch, dst);
}

}  // namespace stereoped::stereo
