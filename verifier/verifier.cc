#include "verifier/verifier.h"

#include <stdexcept>

#include "verifier/hog_verifier.h"
#include "verifier/jointdeep_verifier.h"
#include "verifier/jointdeep_weights.h"

namespace stereoped::verifier {

Verifier::~Verifier() = default;

void VerifierOptions::Check() const {
  if (kind != "jointdeep" && kind != "hog" && kind != "none") {
    throw std::invalid_argument("VerifierOptions::kind = '" + kind +
                                "'. Violated constraint: one of jointdeep, hog, none");
  }
  if (!(th_hard >= 0 && th_hard <= 1)) {
    throw std::invalid_argument("VerifierOptions::th_hard = " + std::to_string(th_hard) +
                                ". Violated constraint: in [0, 1]");
  }
  if (!(th_soft >= th_hard && th_soft <= 1)) {
    throw std::invalid_argument("VerifierOptions::th_soft = " + std::to_string(th_soft) +
                                ". Violated constraint: in [th_hard, 1]");
  }
  candidates.Check();
}

std::unique_ptr<Verifier> MakeVerifier(const VerifierOptions& options,
                                       const std::string& weights_path) {
  options.Check();
  if (options.kind == "none") return nullptr;
  if (options.kind == "hog") return std::make_unique<HogVerifier>(options.candidates);
  if (weights_path.empty()) {
    throw std::invalid_argument("the jointdeep verifier needs a weights file (none given)");
  }
  return std::make_unique<JointDeepVerifier>(ReadJointDeepWeights(weights_path),
                                             options.candidates);
}

}  // namespace stereoped::verifier
