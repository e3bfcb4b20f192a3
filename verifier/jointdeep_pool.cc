#include "verifier/jointdeep_pool.h"

#include <cstddef>

namespace stereoped::verifier {

void AvgPoolForward(int maps, int rows, int cols, int pool, const float* in, float* out,
                    float* row_sum) {
  const int pr = rows / pool, pc = cols / pool;
  const float inv = 1.0f / static_cast<float>(pool * pool);
  for (int m = 0; m < maps; ++m) {
    const float* src = in + static_cast<size_t>(m) * rows * cols;
    for (int gy = 0; gy < pr; ++gy) {
      // Sum the cell's rows (contiguous, vectorised), then each cell's columns.
      const float* first = src + static_cast<size_t>(gy) * pool * cols;
      for (int x = 0; x < cols; ++x) row_sum[x] = first[x];
      for (int k = 1; k < pool; ++k) {
        const float* r = first + static_cast<size_t>(k) * cols;
        for (int x = 0; x < cols; ++x) row_sum[x] += r[x];
      }
      for (int gx = 0; gx < pc; ++gx) {
        float s = 0;
        for (int k = 0; k < pool; ++k) s += row_sum[gx * pool + k];
        out[(static_cast<size_t>(gy) * pc + gx) * maps + m] = s * inv;
      }
    }
  }
}

void AvgPoolBackward(int maps, int rows, int cols, int pool, const float* d_out, float* d_in) {
  const int pr = rows / pool, pc = cols / pool;
  const float inv = 1.0f / static_cast<float>(pool * pool);
  for (int m = 0; m < maps; ++m) {
    float* dst = d_in + static_cast<size_t>(m) * rows * cols;
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        const bool inside = y < pr * pool && x < pc * pool;
        dst[y * cols + x] =
            inside ? d_out[(static_cast<size_t>(y / pool) * pc + x / pool) * maps + m] * inv : 0.f;
      }
    }
  }
}

}  // namespace stereoped::verifier
