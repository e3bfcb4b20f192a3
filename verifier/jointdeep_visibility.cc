#include "verifier/jointdeep_visibility.h"

#include <cmath>

namespace stereoped::verifier {

float Sigmoid(float x) {
  if (x >= 0) return 1.0f / (1.0f + std::exp(-x));
  const float e = std::exp(x);
  return e / (1.0f + e);
}

double CrossEntropyFromLogit(float logit, float label) {
  const double z = logit;
  const double softplus = z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z));
  return softplus - label * z;
}

void VisibilityForward(const JointDeepArchitecture& a, const JointDeepParams& p,
                       const float* scores, VisibilityOutput* out) {
  const int n1 = a.PartCount(1), n2 = a.PartCount(2), n3 = a.PartCount(3);
  const float* s1 = scores + a.FirstPart(1);
  const float* s2 = scores + a.FirstPart(2);
  const float* s3 = scores + a.FirstPart(3);
  out->h1.resize(n1);
  out->h2.resize(n2);
  out->h3.resize(n3);
  for (int i = 0; i < n1; ++i) out->h1[i] = Sigmoid(s1[i]);
  for (int j = 0; j < n2; ++j) {
    float z = p.vis2_b[j] + s2[j];
    for (int i : a.level2_inputs[j]) z += p.vis2_w[j * n1 + i] * out->h1[i];
    out->h2[j] = Sigmoid(z);
  }
  for (int k = 0; k < n3; ++k) {
    float z = p.vis3_b[k] + s3[k];
    for (int j : a.level3_inputs[k]) z += p.vis3_w[k * n2 + j] * out->h2[j];
    out->h3[k] = Sigmoid(z);
  }
  float z = p.cls_b;
  for (int k = 0; k < n3; ++k) z += p.cls_w[k] * out->h3[k];
  out->logit = z;
  out->y = Sigmoid(z);
}

void VisibilityBackward(const JointDeepArchitecture& a, const JointDeepParams& p,
                        const VisibilityOutput& out, float d_logit, float* d_scores,
                        JointDeepParams* g) {
  const int n1 = a.PartCount(1), n2 = a.PartCount(2), n3 = a.PartCount(3);
  float* ds1 = d_scores + a.FirstPart(1);
  float* ds2 = d_scores + a.FirstPart(2);
  float* ds3 = d_scores + a.FirstPart(3);
  g->cls_b += d_logit;
  std::vector<float> dz3(n3), dh2(n2, 0.f), dz2(n2), dh1(n1, 0.f);
  for (int k = 0; k < n3; ++k) {
    g->cls_w[k] += d_logit * out.h3[k];
    dz3[k] = d_logit * p.cls_w[k] * out.h3[k] * (1 - out.h3[k]);
    ds3[k] = dz3[k];
    g->vis3_b[k] += dz3[k];
    for (int j : a.level3_inputs[k]) {
      g->vis3_w[k * n2 + j] += dz3[k] * out.h2[j];
      dh2[j] += dz3[k] * p.vis3_w[k * n2 + j];
    }
  }
  for (int j = 0; j < n2; ++j) {
    dz2[j] = dh2[j] * out.h2[j] * (1 - out.h2[j]);
    ds2[j] = dz2[j];
    g->vis2_b[j] += dz2[j];
    for (int i : a.level2_inputs[j]) {
      g->vis2_w[j * n1 + i] += dz2[j] * out.h1[i];
      dh1[i] += dz2[j] * p.vis2_w[j * n1 + i];
    }
  }
  for (int i = 0; i < n1; ++i) ds1[i] = dh1[i] * out.h1[i] * (1 - out.h1[i]);
}

}  // namespace stereoped::verifier
