#include "verifier/verifier.h"

#include <stdexcept>

#include "common/enum_names.h"
#include "verifier/hog_verifier.h"
#include "verifier/jointdeep_verifier.h"
#include "verifier/jointdeep_weights.h"

namespace stereoped::verifier {

Verifier::Verifier(const CandidateOptions& candidates) : candidates_(candidates) {
  candidates_.Check();
}

Verifier::~Verifier() = default;

VerifierScore Verifier::Score(const cv::Mat& image_bgr, const cv::Rect2d& full_body_box) const {
  return Score(image_bgr, full_body_box, candidates_);
}

VerifierScore Verifier::Score(const cv::Mat& image_bgr, const cv::Rect2d& full_body_box,
                              const CandidateOptions& candidates) const {
  VerifierScore best;
  best.score = -1;
  ForEachCandidateBox(full_body_box, candidates, [&](const cv::Rect2d& box) {
    const double s = ScoreBox(image_bgr, box);
    ++best.candidates;
    if (s > best.score) {
      best.score = s;
      best.best_box = box;
    }
  });
  return best;
}

void VerifierOptions::Check() const {
  candidates.Check();
  proposal_candidates.Check();
}

constexpr common::EnumName<VerifierKind> kVerifierKinds[] = {
    {VerifierKind::kJointDeep, "jointdeep"},
    {VerifierKind::kHog, "hog"},
    {VerifierKind::kNone, "none"}};

std::string VerifierKindName(VerifierKind kind) { return common::NameOf(kVerifierKinds, kind); }

VerifierKind ParseVerifierKind(const std::string& name) {
  return common::Parse(kVerifierKinds, name, "verifier kind");
}

std::unique_ptr<Verifier> MakeVerifier(const VerifierOptions& options,
                                       const JointDeepWeights* weights) {
  options.Check();
  if (options.kind == VerifierKind::kNone) return nullptr;
  if (options.kind == VerifierKind::kHog) return std::make_unique<HogVerifier>(options.candidates);
  if (weights == nullptr) {
    throw std::invalid_argument("the jointdeep verifier needs a weights file (none given)");
  }
  return std::make_unique<JointDeepVerifier>(*weights, options.candidates);
}

}  // namespace stereoped::verifier
