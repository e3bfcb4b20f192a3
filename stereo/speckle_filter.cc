#include "stereo/speckle_filter.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace stereoped::stereo {
namespace {

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

void Unite(std::vector<int>& parent, int a, int b) {
  a = FindRoot(parent, a);
  b = FindRoot(parent, b);
  if (a < b) {
    parent[b] = a;
  } else if (b < a) {
    parent[a] = b;
  }
}

void SetBit(uint64_t* bits, int u, bool on) { bits[u >> 6] |= uint64_t{on} << (u & 63); }

// Whether any of bits [lo, hi) is set.
bool AnyBit(const uint64_t* bits, int lo, int hi) {
  const int first = lo >> 6, last = (hi - 1) >> 6;
  const uint64_t head = ~uint64_t{0} << (lo & 63);
  const uint64_t tail = ~uint64_t{0} >> (63 - ((hi - 1) & 63));
  if (first == last) return (bits[first] & head & tail) != 0;
  if (bits[first] & head) return true;
  for (int w = first + 1; w < last; ++w) {
    if (bits[w]) return true;
  }
  return (bits[last] & tail) != 0;
}

// Bit u of `close`: |d[u] - other[u]| <= max_diff, for max_diff in [0, 65534] (the caller
// handles the rest). The SSE2 steps take |a - b| as the unsigned 16-bit number it is (both
// offset by 32768, then saturating differences both ways), so no difference is clipped.
void CloseBits(const short* d, const short* other, int cols, int max_diff, uint64_t* close) {
  int u = 0;
#if defined(__SSE2__)
  const __m128i offset = _mm_set1_epi16(static_cast<short>(0x8000));
  const __m128i limit = _mm_set1_epi16(static_cast<short>(static_cast<uint16_t>(max_diff)));
  auto far = [&](const short* a, const short* b) {
    const __m128i x = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a)), offset);
    const __m128i y = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(b)), offset);
    const __m128i diff = _mm_or_si128(_mm_subs_epu16(x, y), _mm_subs_epu16(y, x));
    // diff > limit, unsigned: what is left of diff - limit is not zero.
    return _mm_xor_si128(_mm_cmpeq_epi16(_mm_subs_epu16(diff, limit), _mm_setzero_si128()),
                         _mm_set1_epi16(-1));
  };
  for (; u + 16 <= cols; u += 16) {
    const __m128i is_far = _mm_packs_epi16(far(d + u, other + u), far(d + u + 8, other + u + 8));
    const auto near = static_cast<uint64_t>(~_mm_movemask_epi8(is_far) & 0xffff);
    close[u >> 6] |= near << (u & 63);
  }
#endif
  for (; u < cols; ++u) SetBit(close, u, std::abs(d[u] - other[u]) <= max_diff);
}

// Bit u of `valid`: d[u] != new_value (every pixel, for a new_value no short can hold).
void ValidBits(const short* d, int cols, int new_value, uint64_t* valid) {
  if (new_value < -32768 || new_value > 32767) {
    for (int u = 0; u < cols; ++u) SetBit(valid, u, true);
    return;
  }
  const auto invalid = static_cast<short>(new_value);
  int u = 0;
#if defined(__SSE2__)
  const __m128i bad = _mm_set1_epi16(invalid);
  for (; u + 16 <= cols; u += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(d + u));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(d + u + 8));
    const __m128i is_bad = _mm_packs_epi16(_mm_cmpeq_epi16(a0, bad), _mm_cmpeq_epi16(a1, bad));
    valid[u >> 6] |= static_cast<uint64_t>(~_mm_movemask_epi8(is_bad) & 0xffff) << (u & 63);
  }
#endif
  for (; u < cols; ++u) SetBit(valid, u, d[u] != invalid);
}

// Bit u of `close` for every pixel: max_diff below 0 joins none, from 65535 up all.
bool AllOrNone(int max_diff, int cols, uint64_t* close) {
  if (max_diff >= 0 && max_diff < 65535) return false;
  for (int u = 0; u < cols; ++u) SetBit(close, u, max_diff >= 0);
  return true;
}

}  // namespace

void FilterSpeckles(int new_value, int max_size, int max_diff, cv::Mat* disparity,
                    SpeckleScratch* scratch) {
  if (disparity->type() != CV_16SC1) {
    throw std::invalid_argument("FilterSpeckles: the disparity must be CV_16SC1");
  }
  const int rows = disparity->rows, cols = disparity->cols;
  // What OpenCV writes into a speckle: new_value cast to short.
  const auto cleared = static_cast<short>(new_value);
  SpeckleScratch& s = *scratch;
  s.runs.clear();
  s.parent.clear();
  const int words = (cols + 63) / 64;
  s.valid.resize(static_cast<size_t>(words));
  s.valid_above.resize(static_cast<size_t>(words));
  s.joins_left.resize(static_cast<size_t>(words));
  s.joins_up.resize(static_cast<size_t>(words));
  uint64_t* valid = s.valid.data();
  uint64_t* left = s.joins_left.data();
  uint64_t* up = s.joins_up.data();
  int above_begin = 0, above_end = 0;  // the previous row's runs
  for (int v = 0; v < rows; ++v) {
    const short* d = disparity->ptr<short>(v);
    // Per pixel, as bits: valid, and joined to its left and its upper neighbour (both valid and
    // within max_diff).
    std::fill(valid, valid + words, 0);
    std::fill(left, left + words, 0);
    ValidBits(d, cols, new_value, valid);
    if (cols > 1 && !AllOrNone(max_diff, cols - 1, left)) {
      CloseBits(d + 1, d, cols - 1, max_diff, left);  // bit u - 1: u and u - 1
    }
    uint64_t carry = 0;  // valid[u - 1], shifted in from the word before
    for (int w = 0; w < words; ++w) {
      const uint64_t close_left = (left[w] << 1) | carry;  // now bit u: u joins u - 1
      carry = left[w] >> 63;
      left[w] = close_left & valid[w] & ((valid[w] << 1) | (w > 0 ? valid[w - 1] >> 63 : 0));
    }
    if (v > 0) {
      std::fill(up, up + words, 0);
      if (!AllOrNone(max_diff, cols, up))
        CloseBits(d, disparity->ptr<short>(v - 1), cols, max_diff, up);
      const uint64_t* valid_above = s.valid_above.data();
      for (int w = 0; w < words; ++w) up[w] &= valid[w] & valid_above[w];
    }
    // The row's runs: a run starts at a valid pixel not joined to its left neighbour and ends
    // at one whose right neighbour is not joined to it.
    const int row_begin = static_cast<int>(s.runs.size());
    int open = -1;
    for (int w = 0; w < words; ++w) {
      const uint64_t next_left = w + 1 < words ? left[w + 1] & 1 : 0;
      uint64_t starts = valid[w] & ~left[w];
      uint64_t ends = valid[w] & ~((left[w] >> 1) | (next_left << 63));
      while (starts | ends) {
        if (open < 0) {  // runs do not overlap: after an end comes a start
          if (!starts) break;
          open = 64 * w + __builtin_ctzll(starts);
          starts &= starts - 1;
          continue;
        }
        s.parent.push_back(static_cast<int>(s.runs.size()));
        s.runs.push_back({v, open, 64 * w + __builtin_ctzll(ends) + 1});
        open = -1;
        ends &= ends - 1;
      }
    }
    const int row_end = static_cast<int>(s.runs.size());
    // Each run joins every run above it that it overlaps with a joined pair of pixels.
    if (v > 0) {
      int a = above_begin;
      for (int r = row_begin; r < row_end; ++r) {
        const SpeckleScratch::Run run = s.runs[r];
        while (a < above_end && s.runs[a].end <= run.begin) ++a;
        for (int k = a; k < above_end && s.runs[k].begin < run.end; ++k) {
          if (AnyBit(up, std::max(run.begin, s.runs[k].begin), std::min(run.end, s.runs[k].end))) {
            Unite(s.parent, r, k);
          }
        }
      }
    }
    s.valid.swap(s.valid_above);
    valid = s.valid.data();
    above_begin = row_begin;
    above_end = row_end;
  }
  const int run_count = static_cast<int>(s.runs.size());
  s.size.assign(static_cast<size_t>(run_count), 0);
  for (int i = 0; i < run_count; ++i) {
    s.size[FindRoot(s.parent, i)] += s.runs[i].end - s.runs[i].begin;
  }
  for (int i = 0; i < run_count; ++i) {
    if (s.size[FindRoot(s.parent, i)] > max_size) continue;
    const SpeckleScratch::Run& r = s.runs[i];
    short* row = disparity->ptr<short>(r.row);
    std::fill(row + r.begin, row + r.end, cleared);
  }
}

}  // namespace stereoped::stereo
