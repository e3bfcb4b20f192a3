#pragma once
// The whole jointDeep network: forward pass for scoring, backward pass for training.

#include <cstdint>
#include <vector>

#include "verifier/jointdeep_architecture.h"
#include "verifier/jointdeep_conv.h"
#include "verifier/jointdeep_params.h"
#include "verifier/jointdeep_parts.h"
#include "verifier/jointdeep_visibility.h"

namespace stereoped::verifier {

// Everything the backward pass needs from one forward pass; reuse one per thread to avoid
// reallocating (the im2col matrix is 1.5 MB for the default network).
struct JointDeepActivations {
  std::vector<float> input;   // channels x rows x cols (a copy, so the caller may reuse theirs)
  std::vector<float> cols;    // im2col matrix
  std::vector<float> conv_t;  // tanh(z + b), maps x positions
  std::vector<float> conv_a;  // |tanh(z + b)|
  std::vector<float> pooled;  // grid rows x grid cols x maps
  std::vector<float> pool_row_sum;  // the pooling's row buffer
  std::vector<PartOutput> parts;
  std::vector<float> scores;  // part scores s
  VisibilityOutput visibility;
  // Score's packed bfloat16 operands (verifier/conv_gemm.h).
  std::vector<uint32_t> bf16_scratch;
  // Backward's gradient buffers, kept to avoid a 0.4 MB allocation per sample.
  mutable std::vector<float> d_conv, d_pooled;
};

class JointDeepNetwork {
 public:
  // Checks the architecture and every tensor's shape (throws std::invalid_argument).
  JointDeepNetwork(JointDeepArchitecture arch, JointDeepParams params);

  const JointDeepArchitecture& architecture() const { return arch_; }
  const JointDeepParams& params() const { return params_; }
  // For the trainer; call ApplyConstraints after changing them.
  JointDeepParams* mutable_params() { return &params_; }
  ConvGeometry conv_geometry() const;
  PartGrid part_grid() const;
  // Multiply-accumulates of one forward pass (conv + parts), for GFLOP/s figures.
  double ForwardMacs() const;

  // input: channels x rows x cols, standardised. Returns the probability of a person.
  float Forward(const float* input, JointDeepActivations* act) const;
  // The same, returning the logit (sigmoid(logit) = probability).
  float ForwardLogit(const float* input, JointDeepActivations* act) const;
  // The probability of a person, for scoring: on CPUs with AVX512_BF16 the convolution's
  // products are in bfloat16 (verifier/conv_gemm.h): the pass 1.7x faster, the probability within
  // 1e-3 of Forward's on the Bahnhof candidates; elsewhere Forward itself. Leaves `act` unfit for
  // Backward. Training and its validation figures use Forward (float).
  float Score(const float* input, JointDeepActivations* act) const;

  // After Forward(input, act): adds the gradient of the cross-entropy against `label` (0 or 1)
  // to `grad` (shaped like params(), e.g. from ZeroParams) and returns the loss. With
  // train_conv = false the conv gradient is skipped (the recipe freezes conv1 at first).
  double Backward(const JointDeepActivations& act, float label, bool train_conv,
                  JointDeepParams* grad) const;

 private:
  // Pooling, parts and visibility on act->conv_a: the logit.
  float HeadLogit(JointDeepActivations* act) const;

  JointDeepArchitecture arch_;
  JointDeepParams params_;
};

}  // namespace stereoped::verifier
