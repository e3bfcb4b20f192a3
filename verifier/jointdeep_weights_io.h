#pragma once
// The jointDeep weights file, a versioned text format:
//   stereoped-jointdeep-weights 1
//   input rows 84 / input cols 28 / input context 1.4 / input std_epsilon 1e-05   (one per line)
//   training <key> <value ...>        how it was trained and what it measured (free-form)
//   architecture ...                  the layer shapes (see JointDeepArchitecture)
//   tensor <name> <d0>x<d1>...        followed by the values, row-major
//   end
// Reading checks the version, the architecture, every tensor's name and shape, and that every
// value is a finite number; errors name the file, the line and what is wrong.

#include <string>

#include "verifier/jointdeep_weights.h"

namespace stereoped::verifier {

inline constexpr int kJointDeepWeightsVersion = 1;

std::string JointDeepWeightsText(const JointDeepWeights& weights);
// `source` names the text in errors (the file path). Throws std::invalid_argument.
JointDeepWeights ParseJointDeepWeights(const std::string& text, const std::string& source);
// Throws std::runtime_error when `path` cannot be read, std::invalid_argument when it is bad.
JointDeepWeights ReadJointDeepWeights(const std::string& path);

}  // namespace stereoped::verifier
