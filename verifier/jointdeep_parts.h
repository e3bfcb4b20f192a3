#pragma once
// jointDeep's part detection and deformation layers: a part filter over all pooled maps gives a
// detection map; the part's score is the best map value minus a quadratic displacement cost,
//   s = max_d M(anchor + d) - (w0 dx^2 + w1 dx + w2 dy^2 + w3 dy) + b,
// searched within +-max_displacement cells. The gradient flows through the arg max only.

#include "verifier/jointdeep_architecture.h"

namespace stereoped::verifier {

struct PartGrid {
  int maps = 64;  // pooled maps
  int rows = 19;  // pooled grid
  int cols = 5;
  int max_displacement = 2;
};

struct PartOutput {
  float score = 0;
  int best_row = 0;  // top-left cell of the filter at the arg max
  int best_col = 0;
  float response = 0;  // M at the arg max
};

// pooled: rows x cols x maps (cell-major); w: spec.rows x spec.cols x maps; deform: 4 values.
// Ties go to the first position in row-major order (deterministic).
PartOutput PartForward(const PartSpec& spec, const PartGrid& grid, const float* pooled,
                       const float* w, float b, const float* deform);

// Adds dL/dpooled, dL/dw, dL/db and dL/ddeform for dL/ds = d_score. Zeroed filter cells get no
// gradient; a fixed part's deformation gets none.
void PartBackward(const PartSpec& spec, const PartGrid& grid, const float* pooled, const float* w,
                  const PartOutput& out, float d_score, float* d_pooled, float* d_w, float* d_b,
                  float* d_deform);

}  // namespace stereoped::verifier
