#pragma once
// Fitting the fused decision rule (pipeline/decision_rule.h): logistic regression of "is a person"
// on logit(depth score) and logit(appearance score), by Newton's method, with a Gaussian prior
// that the verifier is calibrated (bias 0, appearance weight 1, depth weight 0). The verifier
// separates people from the detector's false positives almost perfectly, and on separable data
// an unregularised (or zero-centred) fit only says where in the wide gap the boundary may lie:
// the prior keeps it where the verifier's own validation put it and moves it only as far as the
// candidates demand.

#include <string>
#include <vector>

#include "pipeline/decision_rule.h"

namespace stereoped::training {

struct DecisionSample {
  double depth_score = 0;  // a proposal's is the rule's proposal_depth_score
  double appearance_score = 0;
  bool person = false;
  double hog_score = -1;  // verifier jointdeep+hog: HOG's probability; < 0 = none
};

struct DecisionFitOptions {
  // Strength of the prior (squared distance of (bias, w_a, w_d) from (0, 1, 0)), in units of
  // the summed log-loss.
  double l2 = 1.0;
  int max_iterations = 50;
  void Check() const;
};

struct DecisionFitResult {
  double bias = 0, depth_weight = 0, appearance_weight = 0;
  double hog_weight = 0;  // fitted when every sample has a HOG score (prior 0), else 0
  int samples = 0, positives = 0;
  double mean_log_loss = 0;           // of the fitted rule on the samples
  bool depth_weight_clamped = false;  // the fit wanted a negative depth weight; 0 was used
  bool hog_weight_clamped = false;    // the same for the HOG weight
  int iterations = 0;
};

// Throws std::invalid_argument when there are no positives or no negatives.
DecisionFitResult FitDecision(const std::vector<DecisionSample>& samples,
                              const DecisionFitOptions& options);

// `base` with the fit's weights (rule fused).
pipeline::DecisionOptions ApplyFit(const pipeline::DecisionOptions& base,
                                   const DecisionFitResult& fit);

}  // namespace stereoped::training
