#pragma once
// The jointDeep verifier: the best network probability over the candidate boxes.

#include <string>
#include <vector>

#include "verifier/jointdeep_input.h"
#include "verifier/jointdeep_network.h"
#include "verifier/jointdeep_weights.h"
#include "verifier/verifier.h"

namespace stereoped::verifier {

class JointDeepVerifier : public Verifier {
 public:
  JointDeepVerifier(const JointDeepWeights& weights, const CandidateOptions& candidates);

  std::string name() const override { return "jointdeep"; }
  // The network's probability for exactly this box (its own aspect, no candidates).
  double ScoreBox(const cv::Mat& image_bgr, const cv::Rect2d& box) const override;

  const JointDeepNetwork& network() const { return network_; }
  const JointDeepInputOptions& input_options() const { return input_; }

 private:
  JointDeepNetwork network_;
  JointDeepInputOptions input_;
  mutable std::vector<float> input_buffer_;
  mutable JointDeepInputScratch input_scratch_;
  mutable JointDeepActivations activations_;
};

}  // namespace stereoped::verifier
