#include "verifier/jointdeep_verifier.h"

#include "verifier/jointdeep_input.h"

namespace stereoped::verifier {

JointDeepVerifier::JointDeepVerifier(const JointDeepWeights& weights,
                                     const CandidateOptions& candidates)
    : Verifier(candidates), network_(weights.arch, weights.params), input_(weights.input) {
  input_.Check();
  input_buffer_.resize(JointDeepInputSize(input_));
  // One pass on zeros sizes every buffer now, so the first verified detection of a run does not
  // pay for allocating and first-touching them.
  network_.Score(input_buffer_.data(), &activations_);
}

double JointDeepVerifier::ScoreBox(const cv::Mat& image_bgr, const cv::Rect2d& box) const {
  MakeJointDeepInput(image_bgr, box, input_, false, input_buffer_.data(), &input_scratch_);
  return network_.Score(input_buffer_.data(), &activations_);
}

}  // namespace stereoped::verifier
