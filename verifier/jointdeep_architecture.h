#pragma once
// The shapes of a jointDeep network (Ouyang & Wang, ICCV 2013; ../shared/reference/JOINTDEEP.md):
// conv -> |tanh| -> average pooling -> 20 part filters with deformation -> three visibility
// levels -> output. The default is the paper's network; tests build tiny ones with the same
// structure.

#include <string>
#include <vector>

namespace stereoped::verifier {

// One part filter on the pooled grid.
struct PartSpec {
  int level = 1;       // 1, 2 or 3: which visibility layer its score feeds
  int rows = 1;        // filter height on the pooled grid, cells
  int cols = 1;        // filter width, cells
  int anchor_row = 0;  // top-left cell of the filter at zero displacement
  int anchor_col = 0;
  bool fixed = false;  // never moves and has no deformation cost (the whole-window root part)
  // A rectangle of filter cells whose weights are kept at zero (occlusion-shaped parts);
  // zero_rows = 0 means none.
  int zero_row = 0, zero_col = 0, zero_rows = 0, zero_cols = 0;

  bool IsZeroed(int r, int c) const {
    return r >= zero_row && r < zero_row + zero_rows && c >= zero_col && c < zero_col + zero_cols;
  }
};

struct JointDeepArchitecture {
  int input_channels = 3;
  int input_rows = 84;  // the window, rows x cols = 3:1 (full body)
  int input_cols = 28;
  int conv_maps = 64;
  int kernel = 9;  // conv kernel side, valid convolution
  int pool = 4;    // average pooling side and stride
  // A part searches +-max_displacement cells around its anchor (clipped to its detection map):
  // 2 cells = 8 px of the 84x28 window, the scale of a limb's movement.
  int max_displacement = 2;
  std::vector<PartSpec> parts;  // ordered by level: all level 1, then 2, then 3
  // For each level-2 unit, the level-1 units it reads (0-based within level 1); likewise level 3.
  std::vector<std::vector<int>> level2_inputs;
  std::vector<std::vector<int>> level3_inputs;

  int conv_rows() const { return input_rows - kernel + 1; }
  int conv_cols() const { return input_cols - kernel + 1; }
  int grid_rows() const { return conv_rows() / pool; }
  int grid_cols() const { return conv_cols() / pool; }
  int conv_inputs() const { return input_channels * kernel * kernel; }
  int PartCount(int level) const;
  int FirstPart(int level) const;  // index of the level's first part in `parts`

  // Throws std::invalid_argument("JointDeepArchitecture::field ... Violated constraint: ...").
  void Check() const;
  bool operator==(const JointDeepArchitecture& o) const;
  bool operator!=(const JointDeepArchitecture& o) const { return !(*this == o); }
};

// The paper's network: 3x84x28 input, 64 maps 9x9, pool 4 -> 19x5 grid, 6 + 7 + 7 parts with
// the sizes and connections of JOINTDEEP.md. Anchors are this project's choice (the reference
// gives none): level 1 left/right head-shoulder, torso halves and legs; level 2 head-shoulder,
// upper-body halves, torso, lower-body halves, legs; level 3 head-shoulder, upper body, body
// halves, the root (19x5, fixed) and two 15x5 parts missing the lower right / lower left 7x2.
JointDeepArchitecture DefaultJointDeepArchitecture();

}  // namespace stereoped::verifier
