#include "verifier/jointdeep_architecture.h"

#include <stdexcept>

#include "common/options_check.h"

namespace stereoped::verifier {
namespace {

void CheckInputs(const std::vector<std::vector<int>>& inputs, int expected_units, int from_units,
                 const std::string& name) {
  const common::Violation violated("JointDeepArchitecture");
  if (static_cast<int>(inputs.size()) != expected_units) {
    violated(name + ".size()", std::to_string(inputs.size()),
             "one entry per unit of its level (" + std::to_string(expected_units) + ")");
  }
  for (size_t j = 0; j < inputs.size(); ++j) {
    if (inputs[j].empty()) violated(name + "[" + std::to_string(j) + "]", "{}", "not empty");
    for (int i : inputs[j]) {
      if (i < 0 || i >= from_units) {
        violated(name + "[" + std::to_string(j) + "]", std::to_string(i),
                 "in [0, " + std::to_string(from_units) + ")");
      }
    }
  }
}

}  // namespace

int JointDeepArchitecture::PartCount(int level) const {
  int n = 0;
  for (const PartSpec& p : parts) n += p.level == level ? 1 : 0;
  return n;
}

int JointDeepArchitecture::FirstPart(int level) const {
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].level == level) return static_cast<int>(i);
  }
  return static_cast<int>(parts.size());
}

void JointDeepArchitecture::Check() const {
  const common::Violation violated("JointDeepArchitecture");
  if (input_channels < 1) violated("input_channels", std::to_string(input_channels), ">= 1");
  if (kernel < 1) violated("kernel", std::to_string(kernel), ">= 1");
  if (conv_maps < 1) violated("conv_maps", std::to_string(conv_maps), ">= 1");
  if (pool < 1) violated("pool", std::to_string(pool), ">= 1");
  if (input_rows < kernel || conv_rows() % pool != 0) {
    violated("input_rows", std::to_string(input_rows),
             ">= kernel and (input_rows - kernel + 1) divisible by pool");
  }
  if (input_cols < kernel || conv_cols() % pool != 0) {
    violated("input_cols", std::to_string(input_cols),
             ">= kernel and (input_cols - kernel + 1) divisible by pool");
  }
  if (max_displacement < 0) violated("max_displacement", std::to_string(max_displacement), ">= 0");
  int last_level = 1;
  for (size_t i = 0; i < parts.size(); ++i) {
    const PartSpec& p = parts[i];
    const std::string name = "parts[" + std::to_string(i) + "]";
    if (p.level < last_level || p.level > 3) {
      violated(name + ".level", std::to_string(p.level), "in 1..3 and ordered by level");
    }
    last_level = p.level;
    if (p.rows < 1 || p.cols < 1 || p.rows > grid_rows() || p.cols > grid_cols()) {
      violated(name + ".rows x cols", std::to_string(p.rows) + "x" + std::to_string(p.cols),
               "within the pooled grid " + std::to_string(grid_rows()) + "x" +
                   std::to_string(grid_cols()));
    }
    if (p.anchor_row < 0 || p.anchor_col < 0 || p.anchor_row + p.rows > grid_rows() ||
        p.anchor_col + p.cols > grid_cols()) {
      violated(name + ".anchor", std::to_string(p.anchor_row) + "," + std::to_string(p.anchor_col),
               "the filter lies inside the pooled grid at its anchor");
    }
    if (p.zero_rows < 0 || p.zero_cols < 0 || p.zero_row < 0 || p.zero_col < 0 ||
        p.zero_row + p.zero_rows > p.rows || p.zero_col + p.zero_cols > p.cols) {
      violated(name + ".zero rectangle",
               std::to_string(p.zero_rows) + "x" + std::to_string(p.zero_cols),
               "inside the filter");
    }
  }
  for (int level = 1; level <= 3; ++level) {
    if (PartCount(level) < 1) {
      violated("parts", "no level " + std::to_string(level) + " part", ">= 1 part per level");
    }
  }
  CheckInputs(level2_inputs, PartCount(2), PartCount(1), "level2_inputs");
  CheckInputs(level3_inputs, PartCount(3), PartCount(2), "level3_inputs");
}

bool JointDeepArchitecture::operator==(const JointDeepArchitecture& o) const {
  if (input_channels != o.input_channels || input_rows != o.input_rows ||
      input_cols != o.input_cols || conv_maps != o.conv_maps || kernel != o.kernel ||
      pool != o.pool || max_displacement != o.max_displacement || parts.size() != o.parts.size() ||
      level2_inputs != o.level2_inputs || level3_inputs != o.level3_inputs) {
    return false;
  }
  for (size_t i = 0; i < parts.size(); ++i) {
    const PartSpec& a = parts[i];
    const PartSpec& b = o.parts[i];
    if (a.level != b.level || a.rows != b.rows || a.cols != b.cols ||
        a.anchor_row != b.anchor_row || a.anchor_col != b.anchor_col || a.fixed != b.fixed ||
        a.zero_row != b.zero_row || a.zero_col != b.zero_col || a.zero_rows != b.zero_rows ||
        a.zero_cols != b.zero_cols) {
      return false;
    }
  }
  return true;
}

JointDeepArchitecture DefaultJointDeepArchitecture() {
  JointDeepArchitecture a;
  auto part = [](int level, int rows, int cols, int ar, int ac) {
    PartSpec p;
    p.level = level;
    p.rows = rows;
    p.cols = cols;
    p.anchor_row = ar;
    p.anchor_col = ac;
    return p;
  };
  // Level 1 (parts 1-6 of the paper), on the 19x5 grid.
  a.parts.push_back(part(1, 3, 3, 1, 0));   // 1 left head-shoulder
  a.parts.push_back(part(1, 3, 3, 1, 2));   // 2 right head-shoulder
  a.parts.push_back(part(1, 6, 3, 4, 0));   // 3 left torso
  a.parts.push_back(part(1, 6, 3, 4, 2));   // 4 right torso
  a.parts.push_back(part(1, 7, 2, 12, 0));  // 5 left leg
  a.parts.push_back(part(1, 7, 2, 12, 3));  // 6 right leg
  // Level 2 (7-13).
  a.parts.push_back(part(2, 3, 5, 1, 0));   // 7 head-shoulder
  a.parts.push_back(part(2, 9, 2, 1, 0));   // 8 left upper body
  a.parts.push_back(part(2, 9, 2, 1, 3));   // 9 right upper body
  a.parts.push_back(part(2, 6, 5, 4, 0));   // 10 torso
  a.parts.push_back(part(2, 12, 2, 7, 0));  // 11 left lower body
  a.parts.push_back(part(2, 12, 2, 7, 3));  // 12 right lower body
  a.parts.push_back(part(2, 7, 5, 12, 0));  // 13 legs
  // Level 3 (14-20).
  a.parts.push_back(part(3, 3, 5, 0, 0));   // 14 head-shoulder
  a.parts.push_back(part(3, 9, 5, 1, 0));   // 15 upper body
  a.parts.push_back(part(3, 15, 2, 3, 0));  // 16 left half
  a.parts.push_back(part(3, 15, 2, 3, 3));  // 17 right half
  PartSpec root = part(3, 19, 5, 0, 0);     // 18 whole window
  root.fixed = true;
  a.parts.push_back(root);
  PartSpec left = part(3, 15, 5, 2, 0);  // 19 left side visible: lower right corner zero
  left.zero_row = 8;
  left.zero_col = 3;
  left.zero_rows = 7;
  left.zero_cols = 2;
  a.parts.push_back(left);
  PartSpec right = part(3, 15, 5, 2, 0);  // 20 right side visible: lower left corner zero
  right.zero_row = 8;
  right.zero_col = 0;
  right.zero_rows = 7;
  right.zero_cols = 2;
  a.parts.push_back(right);
  // JOINTDEEP.md's connections, 1-based there, 0-based within the level here.
  a.level2_inputs = {{0, 1}, {0, 2}, {1, 3}, {2, 3}, {2, 4}, {3, 5}, {4, 5}};
  a.level3_inputs = {{0},       {0, 1, 2, 3}, {1, 4}, {2, 5}, {0, 1, 2, 3, 4, 5, 6},
                     {0, 1, 4}, {0, 2, 5}};
  return a;
}

}  // namespace stereoped::verifier
