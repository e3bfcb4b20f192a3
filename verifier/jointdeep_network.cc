#include "verifier/jointdeep_network.h"

#include <algorithm>

#include "verifier/conv_gemm.h"
#include "verifier/jointdeep_pool.h"

namespace stereoped::verifier {

JointDeepNetwork::JointDeepNetwork(JointDeepArchitecture arch, JointDeepParams params)
    : arch_(std::move(arch)), params_(std::move(params)) {
  arch_.Check();
  CheckParamShapes(arch_, params_);
}

ConvGeometry JointDeepNetwork::conv_geometry() const {
  ConvGeometry g;
  g.channels = arch_.input_channels;
  g.rows = arch_.input_rows;
  g.cols = arch_.input_cols;
  g.kernel = arch_.kernel;
  g.maps = arch_.conv_maps;
  return g;
}

PartGrid JointDeepNetwork::part_grid() const {
  PartGrid g;
  g.maps = arch_.conv_maps;
  g.rows = arch_.grid_rows();
  g.cols = arch_.grid_cols();
  g.max_displacement = arch_.max_displacement;
  return g;
}

double JointDeepNetwork::ForwardMacs() const {
  const ConvGeometry g = conv_geometry();
  double macs = static_cast<double>(g.maps) * g.patch() * g.positions();
  for (const PartSpec& s : arch_.parts) {
    const int reach = s.fixed ? 0 : arch_.max_displacement;
    const int nr = std::min(arch_.grid_rows() - s.rows, s.anchor_row + reach) -
                   std::max(0, s.anchor_row - reach) + 1;
    const int nc = std::min(arch_.grid_cols() - s.cols, s.anchor_col + reach) -
                   std::max(0, s.anchor_col - reach) + 1;
    macs += static_cast<double>(nr) * nc * g.maps * s.rows * s.cols;
  }
  return macs;
}

float JointDeepNetwork::Forward(const float* input, JointDeepActivations* act) const {
  return Sigmoid(ForwardLogit(input, act));
}

float JointDeepNetwork::ForwardLogit(const float* input, JointDeepActivations* act) const {
  const ConvGeometry g = conv_geometry();
  const size_t in_size = static_cast<size_t>(g.channels) * g.rows * g.cols;
  const size_t out_size = static_cast<size_t>(g.maps) * g.positions();
  act->input.assign(input, input + in_size);
  act->cols.resize(static_cast<size_t>(g.patch()) * g.positions());
  act->conv_t.resize(out_size);
  act->conv_a.resize(out_size);
  Im2Col(g, act->input.data(), act->cols.data());
  ConvTanhForward(g, act->cols.data(), params_.conv_w.data(), params_.conv_b.data(),
                  act->conv_t.data(), act->conv_a.data());
  return HeadLogit(act);
}

float JointDeepNetwork::Score(const float* input, JointDeepActivations* act) const {
  if (!HaveConvBf16()) return Forward(input, act);
  const ConvGeometry g = conv_geometry();
  act->conv_a.resize(static_cast<size_t>(g.maps) * g.positions());
  act->bf16_scratch.resize(ConvBf16ScratchWords(g.channels, g.rows, g.cols, g.kernel, g.maps));
  ConvAbsTanhBf16(g.channels, g.rows, g.cols, g.kernel, g.maps, input, params_.conv_w.data(),
                  params_.conv_b.data(), act->conv_a.data(), act->bf16_scratch.data());
  return Sigmoid(HeadLogit(act));
}

float JointDeepNetwork::HeadLogit(JointDeepActivations* act) const {
  const ConvGeometry g = conv_geometry();
  const PartGrid grid = part_grid();
  act->pooled.resize(static_cast<size_t>(grid.maps) * grid.rows * grid.cols);
  act->pool_row_sum.resize(g.out_cols());
  AvgPoolForward(g.maps, g.out_rows(), g.out_cols(), arch_.pool, act->conv_a.data(),
                 act->pooled.data(), act->pool_row_sum.data());
  const size_t np = arch_.parts.size();
  act->parts.resize(np);
  act->scores.resize(np);
  for (size_t i = 0; i < np; ++i) {
    act->parts[i] = PartForward(arch_.parts[i], grid, act->pooled.data(), params_.part_w[i].data(),
                                params_.part_b[i], &params_.deform_w[4 * i]);
    act->scores[i] = act->parts[i].score;
  }
  VisibilityForward(arch_, params_, act->scores.data(), &act->visibility);
  return act->visibility.logit;
}

double JointDeepNetwork::Backward(const JointDeepActivations& act, float label, bool train_conv,
                                  JointDeepParams* grad) const {
  const ConvGeometry g = conv_geometry();
  const PartGrid grid = part_grid();
  const double loss = CrossEntropyFromLogit(act.visibility.logit, label);
  const float d_logit = act.visibility.y - label;
  const size_t np = arch_.parts.size();
  std::vector<float> d_scores(np, 0.f);
  VisibilityBackward(arch_, params_, act.visibility, d_logit, d_scores.data(), grad);
  std::vector<float>& d_pooled = act.d_pooled;
  d_pooled.assign(act.pooled.size(), 0.f);
  for (size_t i = 0; i < np; ++i) {
    PartBackward(arch_.parts[i], grid, act.pooled.data(), params_.part_w[i].data(), act.parts[i],
                 d_scores[i], d_pooled.data(), grad->part_w[i].data(), &grad->part_b[i],
                 &grad->deform_w[4 * i]);
  }
  if (train_conv) {
    std::vector<float>& d_a = act.d_conv;
    d_a.resize(act.conv_a.size());
    AvgPoolBackward(g.maps, g.out_rows(), g.out_cols(), arch_.pool, d_pooled.data(), d_a.data());
    ConvTanhBackward(g, act.cols.data(), act.conv_t.data(), d_a.data(), grad->conv_w.data(),
                     grad->conv_b.data());
  }
  return loss;
}

}  // namespace stereoped::verifier
