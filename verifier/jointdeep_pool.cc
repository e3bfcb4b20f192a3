#include "verifier/jointdeep_pool.h"

#include <cstddef>

namespace stereoped::verifier {

void AvgPoolForward(int maps, int rows, int cols, int pool, const float* in, float* out) {
  const int pr = rows / pool, pc = cols / pool;
  const float inv = 1.0f / static_cast<float>(pool * pool);
  for (int m = 0; m < maps; ++m) {
    const float* src = in + static_cast<size_t>(m) * rows * cols;
    float* dst = out + static_cast<size_t>(m) * pr * pc;
    for (int i = 0; i < pr * pc; ++i) dst[i] = 0.f;
    for (int y = 0; y < pr * pool; ++y) {
      float* drow = dst + (y / pool) * pc;
      const float* srow = src + y * cols;
      for (int x = 0; x < pc * pool; ++x) drow[x / pool] += srow[x];
    }
    for (int i = 0; i < pr * pc; ++i) dst[i] *= inv;
  }
}

void AvgPoolBackward(int maps, int rows, int cols, int pool, const float* d_out, float* d_in) {
  const int pr = rows / pool, pc = cols / pool;
  const float inv = 1.0f / static_cast<float>(pool * pool);
  for (int m = 0; m < maps; ++m) {
    const float* src = d_out + static_cast<size_t>(m) * pr * pc;
    float* dst = d_in + static_cast<size_t>(m) * rows * cols;
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        const bool inside = y < pr * pool && x < pc * pool;
        dst[y * cols + x] = inside ? src[(y / pool) * pc + x / pool] * inv : 0.f;
      }
    }
  }
}

}  // namespace stereoped::verifier
