#pragma once
// The trainable tensors of a jointDeep network, as plain float vectors (row-major, no Eigen in
// the interface so that callers built with other SIMD flags share no Eigen layout). A gradient
// is a JointDeepParams of the same shapes.

#include <cstdint>
#include <string>
#include <vector>

#include "verifier/jointdeep_architecture.h"

namespace stereoped::verifier {

struct JointDeepParams {
  std::vector<float> conv_w;               // conv_maps x (channels x kernel x kernel)
  std::vector<float> conv_b;               // conv_maps
  std::vector<std::vector<float>> part_w;  // per part: rows x cols x conv_maps
  std::vector<float> part_b;               // per part
  std::vector<float> deform_w;             // per part 4: cost w0 dx^2 + w1 dx + w2 dy^2 + w3 dy
  std::vector<float> vis2_w;               // level-2 units x level-1 units, 0 where unconnected
  std::vector<float> vis2_b;               // level-2 units
  std::vector<float> vis3_w;               // level-3 units x level-2 units, 0 where unconnected
  std::vector<float> vis3_b;               // level-3 units
  std::vector<float> cls_w;                // level-3 units
  float cls_b = 0;
};

// A named view of one tensor, for files, optimisers and gradient checks.
struct ParamTensor {
  std::string name;  // "conv_w", "part_w.3", ...
  std::vector<int> shape;
  float* data = nullptr;
  size_t size = 0;
};

// All tensors of `params` in file order; the shapes are those `arch` requires (the vectors of
// `params` must already have them, see CheckParamShapes).
std::vector<ParamTensor> NamedTensors(const JointDeepArchitecture& arch, JointDeepParams* params);
// The shape each tensor must have, in the same order and with the same names.
std::vector<ParamTensor> ExpectedTensorShapes(const JointDeepArchitecture& arch);

JointDeepParams ZeroParams(const JointDeepArchitecture& arch);
// Random initial weights (seeded): uniform Glorot for conv and parts, deformation
// [0.05 0 0.05 0], visibility weights in [0.05, 0.3] on connections, biases -0.1.
JointDeepParams InitialParams(const JointDeepArchitecture& arch, uint64_t seed);
// Throws std::invalid_argument naming the tensor and both shapes when a size is wrong.
void CheckParamShapes(const JointDeepArchitecture& arch, const JointDeepParams& params);
// The reference's constraints after each update: zeroed part cells and unconnected visibility
// weights stay 0, visibility weights >= 0.01, visibility biases <= -0.1, quadratic deformation
// weights >= 0.01, the fixed part's deformation 0.
void ApplyConstraints(const JointDeepArchitecture& arch, JointDeepParams* params);
// params += alpha * delta (same shapes).
void AddScaled(const JointDeepParams& delta, float alpha, JointDeepParams* params);
size_t ParamCount(const JointDeepArchitecture& arch);

}  // namespace stereoped::verifier
