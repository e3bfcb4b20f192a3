#pragma once
// jointDeep's visibility reasoning and output:
//   h1 = sigmoid(s_L1);  h2 = sigmoid(W2 h1 + b2 + s_L2);  h3 = sigmoid(W3 h2 + b3 + s_L3);
//   y = sigmoid(w_cls . h3 + b_cls), trained with cross-entropy on the logit.
// W2 and W3 are dense with zeros where the architecture has no connection.

#include <vector>

#include "verifier/jointdeep_architecture.h"
#include "verifier/jointdeep_params.h"

namespace stereoped::verifier {

struct VisibilityOutput {
  std::vector<float> h1, h2, h3;
  float logit = 0;
  float y = 0.5f;
};

float Sigmoid(float x);
// -(t log y + (1 - t) log(1 - y)) with y = sigmoid(logit), computed without overflow.
double CrossEntropyFromLogit(float logit, float label);

// scores: one per part (arch.parts order).
void VisibilityForward(const JointDeepArchitecture& arch, const JointDeepParams& params,
                       const float* scores, VisibilityOutput* out);

// d_logit = dL/dlogit. Writes dL/ds to d_scores (one per part); adds the visibility and output
// gradients to `grad` (only on connections).
void VisibilityBackward(const JointDeepArchitecture& arch, const JointDeepParams& params,
                        const VisibilityOutput& out, float d_logit, float* d_scores,
                        JointDeepParams* grad);

}  // namespace stereoped::verifier
