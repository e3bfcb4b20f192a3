#include "verifier/jointdeep_params.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace stereoped::verifier {
namespace {

std::string ShapeText(const std::vector<int>& shape) {
  std::string s;
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "x" : "") + std::to_string(shape[i]);
  return s;
}

size_t Product(const std::vector<int>& shape) {
  size_t n = 1;
  for (int d : shape) n *= static_cast<size_t>(d);
  return n;
}

// Names and shapes; data pointers filled when `params` is given.
std::vector<ParamTensor> Tensors(const JointDeepArchitecture& a, JointDeepParams* p) {
  const int n1 = a.PartCount(1), n2 = a.PartCount(2), n3 = a.PartCount(3);
  const int np = static_cast<int>(a.parts.size());
  std::vector<ParamTensor> t;
  auto add = [&](const std::string& name, std::vector<int> shape, std::vector<float>* v) {
    ParamTensor x;
    x.name = name;
    x.shape = std::move(shape);
    x.size = Product(x.shape);
    if (v) x.data = v->data();
    t.push_back(x);
  };
  add("conv_w", {a.conv_maps, a.input_channels, a.kernel, a.kernel}, p ? &p->conv_w : nullptr);
  add("conv_b", {a.conv_maps}, p ? &p->conv_b : nullptr);
  for (int i = 0; i < np; ++i) {
    const bool have = p && static_cast<int>(p->part_w.size()) == np;
    add("part_w." + std::to_string(i), {a.parts[i].rows, a.parts[i].cols, a.conv_maps},
        have ? &p->part_w[i] : nullptr);
  }
  add("part_b", {np}, p ? &p->part_b : nullptr);
  add("deform_w", {np, 4}, p ? &p->deform_w : nullptr);
  add("vis2_w", {n2, n1}, p ? &p->vis2_w : nullptr);
  add("vis2_b", {n2}, p ? &p->vis2_b : nullptr);
  add("vis3_w", {n3, n2}, p ? &p->vis3_w : nullptr);
  add("vis3_b", {n3}, p ? &p->vis3_b : nullptr);
  add("cls_w", {n3}, p ? &p->cls_w : nullptr);
  ParamTensor b;
  b.name = "cls_b";
  b.shape = {1};
  b.size = 1;
  b.data = p ? &p->cls_b : nullptr;
  t.push_back(b);
  return t;
}

size_t ActualSize(const JointDeepParams& p, const std::string& name) {
  if (name == "conv_w") return p.conv_w.size();
  if (name == "conv_b") return p.conv_b.size();
  if (name == "part_b") return p.part_b.size();
  if (name == "deform_w") return p.deform_w.size();
  if (name == "vis2_w") return p.vis2_w.size();
  if (name == "vis2_b") return p.vis2_b.size();
  if (name == "vis3_w") return p.vis3_w.size();
  if (name == "vis3_b") return p.vis3_b.size();
  if (name == "cls_w") return p.cls_w.size();
  if (name == "cls_b") return 1;
  const size_t i = std::stoul(name.substr(name.find('.') + 1));
  return i < p.part_w.size() ? p.part_w[i].size() : 0;
}

}  // namespace

std::vector<ParamTensor> ExpectedTensorShapes(const JointDeepArchitecture& arch) {
  return Tensors(arch, nullptr);
}

std::vector<ParamTensor> NamedTensors(const JointDeepArchitecture& arch, JointDeepParams* params) {
  CheckParamShapes(arch, *params);
  return Tensors(arch, params);
}

void CheckParamShapes(const JointDeepArchitecture& arch, const JointDeepParams& params) {
  if (params.part_w.size() != arch.parts.size()) {
    throw std::invalid_argument("JointDeepParams::part_w has " +
                                std::to_string(params.part_w.size()) + " parts, the architecture " +
                                std::to_string(arch.parts.size()));
  }
  for (const ParamTensor& t : Tensors(arch, nullptr)) {
    const size_t have = ActualSize(params, t.name);
    if (have != t.size) {
      throw std::invalid_argument("JointDeepParams::" + t.name + " has " + std::to_string(have) +
                                  " values, expected " + ShapeText(t.shape) + " = " +
                                  std::to_string(t.size));
    }
  }
}

JointDeepParams ZeroParams(const JointDeepArchitecture& a) {
  JointDeepParams p;
  const int n1 = a.PartCount(1), n2 = a.PartCount(2), n3 = a.PartCount(3);
  p.conv_w.assign(static_cast<size_t>(a.conv_maps) * a.conv_inputs(), 0.f);
  p.conv_b.assign(a.conv_maps, 0.f);
  for (const PartSpec& s : a.parts) {
    p.part_w.emplace_back(static_cast<size_t>(a.conv_maps) * s.rows * s.cols, 0.f);
  }
  p.part_b.assign(a.parts.size(), 0.f);
  p.deform_w.assign(a.parts.size() * 4, 0.f);
  p.vis2_w.assign(static_cast<size_t>(n2) * n1, 0.f);
  p.vis2_b.assign(n2, 0.f);
  p.vis3_w.assign(static_cast<size_t>(n3) * n2, 0.f);
  p.vis3_b.assign(n3, 0.f);
  p.cls_w.assign(n3, 0.f);
  p.cls_b = 0;
  return p;
}

JointDeepParams InitialParams(const JointDeepArchitecture& a, uint64_t seed) {
  a.Check();
  JointDeepParams p = ZeroParams(a);
  std::mt19937_64 rng(seed);
  auto fill = [&rng](std::vector<float>* v, double limit) {
    std::uniform_real_distribution<double> u(-limit, limit);
    for (float& x : *v) x = static_cast<float>(u(rng));
  };
  const double k2 = a.kernel * a.kernel;
  fill(&p.conv_w, std::sqrt(6.0 / (a.input_channels * k2 + a.conv_maps * k2)));
  for (size_t i = 0; i < a.parts.size(); ++i) {
    const double fan_in = static_cast<double>(a.conv_maps) * a.parts[i].rows * a.parts[i].cols;
    fill(&p.part_w[i], std::sqrt(6.0 / (fan_in + 1.0)));
  }
  for (size_t i = 0; i < a.parts.size(); ++i) {
    p.deform_w[4 * i + 0] = 0.05f;
    p.deform_w[4 * i + 2] = 0.05f;
  }
  std::uniform_real_distribution<double> vis(0.05, 0.3);
  const int n1 = a.PartCount(1), n2 = a.PartCount(2);
  for (int j = 0; j < n2; ++j) {
    for (int i : a.level2_inputs[j]) p.vis2_w[j * n1 + i] = static_cast<float>(vis(rng));
  }
  for (int k = 0; k < a.PartCount(3); ++k) {
    for (int j : a.level3_inputs[k]) p.vis3_w[k * n2 + j] = static_cast<float>(vis(rng));
  }
  std::fill(p.vis2_b.begin(), p.vis2_b.end(), -0.1f);
  std::fill(p.vis3_b.begin(), p.vis3_b.end(), -0.1f);
  fill(&p.cls_w, 0.3);
  ApplyConstraints(a, &p);
  return p;
}

void ApplyConstraints(const JointDeepArchitecture& a, JointDeepParams* p) {
  for (size_t i = 0; i < a.parts.size(); ++i) {
    const PartSpec& s = a.parts[i];
    if (s.zero_rows > 0) {
      for (int r = 0; r < s.rows; ++r) {
        for (int c = 0; c < s.cols; ++c) {
          if (!s.IsZeroed(r, c)) continue;
          float* cell = &p->part_w[i][static_cast<size_t>(r * s.cols + c) * a.conv_maps];
          std::fill(cell, cell + a.conv_maps, 0.f);
        }
      }
    }
    float* d = &p->deform_w[4 * i];
    if (s.fixed) {
      std::fill(d, d + 4, 0.f);
    } else {
      d[0] = std::max(d[0], 0.01f);
      d[2] = std::max(d[2], 0.01f);
    }
  }
  auto constrain = [](const std::vector<std::vector<int>>& inputs, int n_from,
                      std::vector<float>* w, std::vector<float>* b) {
    for (size_t j = 0; j < inputs.size(); ++j) {
      std::vector<bool> connected(n_from, false);
      for (int i : inputs[j]) connected[i] = true;
      for (int i = 0; i < n_from; ++i) {
        float& x = (*w)[j * n_from + i];
        x = connected[i] ? std::max(x, 0.01f) : 0.f;
      }
      (*b)[j] = std::min((*b)[j], -0.1f);
    }
  };
  constrain(a.level2_inputs, a.PartCount(1), &p->vis2_w, &p->vis2_b);
  constrain(a.level3_inputs, a.PartCount(2), &p->vis3_w, &p->vis3_b);
}

void AddScaled(const JointDeepParams& delta, float alpha, JointDeepParams* params) {
  auto axpy = [alpha](const std::vector<float>& x, std::vector<float>* y) {
    if (x.size() != y->size()) throw std::invalid_argument("AddScaled: tensor sizes differ");
    for (size_t i = 0; i < x.size(); ++i) (*y)[i] += alpha * x[i];
  };
  axpy(delta.conv_w, &params->conv_w);
  axpy(delta.conv_b, &params->conv_b);
  if (delta.part_w.size() != params->part_w.size()) {
    throw std::invalid_argument("AddScaled: part counts differ");
  }
  for (size_t i = 0; i < delta.part_w.size(); ++i) axpy(delta.part_w[i], &params->part_w[i]);
  axpy(delta.part_b, &params->part_b);
  axpy(delta.deform_w, &params->deform_w);
  axpy(delta.vis2_w, &params->vis2_w);
  axpy(delta.vis2_b, &params->vis2_b);
  axpy(delta.vis3_w, &params->vis3_w);
  axpy(delta.vis3_b, &params->vis3_b);
  axpy(delta.cls_w, &params->cls_w);
  params->cls_b += alpha * delta.cls_b;
}

size_t ParamCount(const JointDeepArchitecture& arch) {
  size_t n = 0;
  for (const ParamTensor& t : Tensors(arch, nullptr)) n += t.size;
  return n;
}

}  // namespace stereoped::verifier
