#include "verifier/axis_aligned_warp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace stereoped::verifier {
namespace {

// OpenCV's warpAffine constants: map terms in 1/1024 px, coordinates in 1/32 px.
constexpr int kAbBits = 10;
constexpr int kInterBits = 5;
constexpr int kTabSize = 1 << kInterBits;
constexpr int kRoundDelta = (1 << kAbBits) / kTabSize / 2;
constexpr int kCoefBits = 15;

// cvRound of a double into int (what saturate_cast<int> does for values within int range;
// beyond it this clamps, where cvRound would give INT_MIN: coordinates that far out only ever
// read the border pixel either way).
int RoundSaturate(double v) {
  if (!(v > std::numeric_limits<int>::min())) return std::numeric_limits<int>::min();
  if (!(v < std::numeric_limits<int>::max())) return std::numeric_limits<int>::max();
  return static_cast<int>(std::lrint(v));
}

// A 1/32 px fixed-point coordinate split into its whole pixel (saturated to short, as OpenCV's
// map is) and its 1/32 fraction.
struct Tap {
  int pixel;
  int fraction;
};

// From the sum of two map terms (1/1024 px, with the rounding delta), in 64 bits so that no
// map can overflow it.
Tap SplitFixed(int64_t sum) {
  const int64_t fixed = sum >> (kAbBits - kInterBits);
  const int64_t whole = fixed >> kInterBits;
  return {static_cast<int>(std::clamp<int64_t>(whole, std::numeric_limits<short>::min(),
                                               std::numeric_limits<short>::max())),
          static_cast<int>(fixed & (kTabSize - 1))};
}

}  // namespace

void WarpAxisAligned(const cv::Mat& src, const cv::Matx23d& m, cv::Size size, cv::Mat* dst) {
  if (src.empty() || src.type() != CV_8UC3) {
    throw std::invalid_argument("WarpAxisAligned: the image must be a non-empty CV_8UC3");
  }
  if (m(0, 1) != 0.0 || m(1, 0) != 0.0) {
    throw std::invalid_argument("WarpAxisAligned: the map has rotation or shear");
  }
  dst->create(size, CV_8UC3);
  if (dst->data == src.data) {
    throw std::invalid_argument("WarpAxisAligned: dst must not share src's pixels");
  }
  constexpr int kAbScale = 1 << kAbBits;
  const int64_t x0 = int64_t{RoundSaturate(m(0, 2) * kAbScale)} + kRoundDelta;
  const int last_col = src.cols - 1, last_row = src.rows - 1;
  // The columns' taps are the same on every row: computed once per chunk of columns.
  constexpr int kChunk = 256;
  int col0[kChunk], col1[kChunk], fx[kChunk];
  for (int u0 = 0; u0 < size.width; u0 += kChunk) {
    const int n = std::min(kChunk, size.width - u0);
    for (int i = 0; i < n; ++i) {
      const Tap tx = SplitFixed(int64_t{x0} + RoundSaturate(m(0, 0) * (u0 + i) * kAbScale));
      col0[i] = 3 * std::clamp(tx.pixel, 0, last_col);
      col1[i] = 3 * std::clamp(tx.pixel + 1, 0, last_col);
      fx[i] = tx.fraction;
    }
    for (int v = 0; v < size.height; ++v) {
      const Tap ty =
          SplitFixed(int64_t{RoundSaturate((m(1, 1) * v + m(1, 2)) * kAbScale)} + kRoundDelta);
      const uchar* row0 = src.ptr<uchar>(std::clamp(ty.pixel, 0, last_row));
      const uchar* row1 = src.ptr<uchar>(std::clamp(ty.pixel + 1, 0, last_row));
      const int fy = ty.fraction;
      uchar* out = dst->ptr<uchar>(v) + 3 * u0;
      for (int i = 0; i < n; ++i, out += 3) {
        const uchar* a = row0 + col0[i];
        const uchar* b = row0 + col1[i];
        const uchar* c = row1 + col0[i];
        const uchar* d = row1 + col1[i];
        const int wx = fx[i];
        for (int k = 0; k < 3; ++k) {
          // OpenCV's weights are 32 (32 - fy)(32 - fx), 32 (32 - fy) fx, 32 fy (32 - fx) and
          // 32 fy fx in units of 2^-15, rounded by adding 2^14: the same sum, factored.
          const int top = a[k] * (kTabSize - wx) + b[k] * wx;
          const int bottom = c[k] * (kTabSize - wx) + d[k] * wx;
          const int sum = (kTabSize - fy) * top + fy * bottom;
          out[k] = static_cast<uchar>((sum + (1 << (kCoefBits - 6))) >> (kCoefBits - 5));
        }
      }
    }
  }
}

}  // namespace stereoped::verifier
