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

// Per pixel of a row, as bits: `valid` (not `invalid`) and `close` (within max_diff of
// `other`'s pixel at the same column; `other` may be the row itself shifted by one).
// |a - b| saturates at 32767, which keeps the comparison exact for max_diff in [-1, 32767].
void CloseBits(const short* d, const short* other, int cols, int max_diff, uint64_t* close) {
  int u = 0;
#if defined(__SSE2__)
  const __m128i limit = _mm_set1_epi16(static_cast<short>(max_diff));
  for (; u + 16 <= cols; u += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(d + u));
    const __m128i a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(d + u + 8));
    const __m128i b0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(other + u));
    const __m128i b1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(other + u + 8));
    const __m128i diff0 = _mm_max_epi16(_mm_subs_epi16(a0, b0), _mm_subs_epi16(b0, a0));
    const __m128i diff1 = _mm_max_epi16(_mm_subs_epi16(a1, b1), _mm_subs_epi16(b1, a1));
    const __m128i far =
        _mm_packs_epi16(_mm_cmpgt_epi16(diff0, limit), _mm_cmpgt_epi16(diff1, limit));
    const auto near = static_cast<uint64_t>(~_mm_movemask_epi8(far) & 0xffff);
    close[u >> 6] |= near << (u & 63);
  }
#endif
  for (; u < cols; ++u) SetBit(close, u, std::abs(d[u] - other[u]) <= max_diff);
}

void ValidBits(const short* d, int cols, short invalid, uint64_t* valid) {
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

}  // namespace

void FilterSpeckles(int new_value, int max_size, int max_diff, cv::Mat* disparity,
                    SpeckleScratch* scratch) {
  if (disparity->type() != CV_16SC1) {
    throw std::invalid_argument("FilterSpeckles: the disparity must be CV_16SC1");
  }
  const int rows = disparity->rows, cols = disparity->cols;
  max_diff = std::clamp(max_diff, -1, 32767);
  const short invalid = static_cast<short>(std::clamp(new_value, -32768, 32767));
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
    ValidBits(d, cols, invalid, valid);
    if (cols > 1) CloseBits(d + 1, d, cols - 1, max_diff, left);  // bit u - 1: u and u - 1
    uint64_t carry = 0;  // valid[u - 1], shifted in from the word before
    for (int w = 0; w < words; ++w) {
      const uint64_t close_left = (left[w] << 1) | carry;  // now bit u: u joins u - 1
      carry = left[w] >> 63;
      left[w] = close_left & valid[w] & ((valid[w] << 1) | (w > 0 ? valid[w - 1] >> 63 : 0));
    }
    if (v > 0) {
      std::fill(up, up + words, 0);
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
    std::fill(row + r.begin, row + r.end, invalid);
  }
}

}  // namespace stereoped::stereo
