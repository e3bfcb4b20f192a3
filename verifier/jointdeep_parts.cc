#include "verifier/jointdeep_parts.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "verifier/lane_sum.h"

namespace stereoped::verifier {
namespace {

// A dot product in a fixed summation order (verifier/lane_sum.h).
float Dot(const float* a, const float* b, int n) {
  return LaneSum(n, [a, b](int i) { return a[i] * b[i]; });
}

float Response(const PartSpec& s, const PartGrid& g, const float* pooled, const float* w, int r0,
               int c0) {
  // Cell-major layouts: each filter row is one contiguous dot product of cols x maps values.
  const int n = s.cols * g.maps;
  float sum = 0;
  for (int i = 0; i < s.rows; ++i) {
    const float* p = pooled + (static_cast<size_t>(r0 + i) * g.cols + c0) * g.maps;
    const float* q = w + static_cast<size_t>(i) * n;
    sum += Dot(q, p, n);
  }
  return sum;
}

float Cost(const float* d, int dx, int dy) {
  return d[0] * dx * dx + d[1] * dx + d[2] * dy * dy + d[3] * dy;
}

}  // namespace

PartOutput PartForward(const PartSpec& spec, const PartGrid& grid, const float* pooled,
                       const float* w, float b, const float* deform) {
  const int reach = spec.fixed ? 0 : grid.max_displacement;
  const int r_lo = std::max(0, spec.anchor_row - reach);
  const int r_hi = std::min(grid.rows - spec.rows, spec.anchor_row + reach);
  const int c_lo = std::max(0, spec.anchor_col - reach);
  const int c_hi = std::min(grid.cols - spec.cols, spec.anchor_col + reach);
  PartOutput out;
  float best = -std::numeric_limits<float>::infinity();
  for (int r = r_lo; r <= r_hi; ++r) {
    for (int c = c_lo; c <= c_hi; ++c) {
      const float m = Response(spec, grid, pooled, w, r, c);
      const float v = spec.fixed ? m : m - Cost(deform, c - spec.anchor_col, r - spec.anchor_row);
      if (v > best) {
        best = v;
        out.best_row = r;
        out.best_col = c;
        out.response = m;
      }
    }
  }
  out.score = best + b;
  return out;
}

void PartBackward(const PartSpec& spec, const PartGrid& grid, const float* pooled, const float* w,
                  const PartOutput& out, float d_score, float* d_pooled, float* d_w, float* d_b,
                  float* d_deform) {
  *d_b += d_score;
  if (!spec.fixed) {
    const float dx = static_cast<float>(out.best_col - spec.anchor_col);
    const float dy = static_cast<float>(out.best_row - spec.anchor_row);
    d_deform[0] -= d_score * dx * dx;
    d_deform[1] -= d_score * dx;
    d_deform[2] -= d_score * dy * dy;
    d_deform[3] -= d_score * dy;
  }
  for (int i = 0; i < spec.rows; ++i) {
    for (int j = 0; j < spec.cols; ++j) {
      if (spec.IsZeroed(i, j)) continue;
      const size_t p =
          (static_cast<size_t>(out.best_row + i) * grid.cols + out.best_col + j) * grid.maps;
      const size_t q = (static_cast<size_t>(i) * spec.cols + j) * grid.maps;
      for (int m = 0; m < grid.maps; ++m) {
        d_w[q + m] += d_score * pooled[p + m];
        d_pooled[p + m] += d_score * w[q + m];
      }
    }
  }
}

}  // namespace stereoped::verifier
