#pragma once
// Small jointDeep-shaped networks for fast tests: the paper's structure (three visibility levels
// with its 6/7/7 connections), tiny maps.

#include <random>
#include <vector>

#include "verifier/jointdeep_architecture.h"

namespace stereoped::verifier::testing {

// 3 x 14 x 10 input, 2 maps of 3x3, pool 2 -> a 6x4 grid, 20 parts of 1x1..6x4 including a
// fixed root and two parts with zeroed corners, displacement +-1.
inline JointDeepArchitecture TinyArchitecture() {
  JointDeepArchitecture a = DefaultJointDeepArchitecture();
  a.input_rows = 14;
  a.input_cols = 10;
  a.conv_maps = 2;
  a.kernel = 3;
  a.pool = 2;
  a.max_displacement = 1;
  const int sizes[20][4] = {// rows, cols, anchor row, anchor col
                            {1, 1, 0, 1}, {1, 1, 0, 2}, {2, 1, 1, 0}, {2, 1, 1, 3}, {2, 1, 4, 1},
                            {2, 1, 4, 2}, {1, 2, 0, 1}, {2, 2, 0, 0}, {2, 2, 0, 2}, {2, 4, 1, 0},
                            {3, 1, 2, 1}, {3, 1, 2, 2}, {2, 2, 3, 1}, {1, 4, 0, 0}, {3, 4, 0, 0},
                            {4, 2, 1, 0}, {4, 2, 1, 2}, {6, 4, 0, 0}, {4, 4, 1, 0}, {4, 4, 1, 0}};
  for (int i = 0; i < 20; ++i) {
    PartSpec& p = a.parts[i];
    p.rows = sizes[i][0];
    p.cols = sizes[i][1];
    p.anchor_row = sizes[i][2];
    p.anchor_col = sizes[i][3];
    p.zero_rows = p.zero_cols = p.zero_row = p.zero_col = 0;
  }
  a.parts[18].zero_row = 2;  // lower right 2x2
  a.parts[18].zero_col = 2;
  a.parts[18].zero_rows = 2;
  a.parts[18].zero_cols = 2;
  a.parts[19].zero_row = 2;  // lower left 2x2
  a.parts[19].zero_col = 0;
  a.parts[19].zero_rows = 2;
  a.parts[19].zero_cols = 2;
  return a;
}

inline std::vector<float> RandomVector(size_t n, unsigned seed, float scale = 1.0f) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, scale);
  std::vector<float> v(n);
  for (float& x : v) x = g(rng);
  return v;
}

}  // namespace stereoped::verifier::testing
