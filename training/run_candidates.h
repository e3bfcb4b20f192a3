#pragma once
// The frame loop's own candidates, read back from runs (stereoped run's detections.jsonl) and
// labelled by annotations: what the verifier has to judge, as training negatives, as the
// measure of the box error the positives are rendered with (box_jitter.h), and as the held-out
// set that says how the verifier does where it counts.
//
// Each candidate is cut as the frame loop cut it: the window its verifier scored (recorded as
// verifier_box), or for a candidate it did not verify, the first window it would score
// (CandidateBox: the verifier's own candidate options for the candidate's source).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "verifier/verifier.h"

namespace stereoped::training {

struct RunCandidateOptions {
  // A candidate is a person when its full-body box overlaps an annotated person by at least
  // positive_iou (the evaluation's match), background when it overlaps every one by less than
  // negative_iou; in between it is neither (a person cut in half is not background).
  double positive_iou = 0.5;
  double negative_iou = 0.3;
  // Only the candidates the frame loop verifies (not rejected on depth before the verifier):
  // the held-out set. Training negatives take every candidate.
  bool verified_only = false;
  verifier::VerifierOptions verifier;  // the boxes the frame loop scores

  void Check() const;
};

struct RunCandidate {
  std::string left_image;  // the image file the run read
  std::string frame;       // the frame's annotation name
  cv::Rect2d box;          // the verifier's window, raw left image px
  cv::Rect2d person;       // the matched annotated person (positives), else empty
  std::string source;      // "template" | "proposal"
  float label = 0;         // 1 person, 0 background
};

// The first window the frame loop's verifier scores for a candidate of `source` whose
// full-body box is `full_body`: ForEachCandidateBox with VerifierOptions::candidates (template
// matches) or proposal_candidates (appearance proposals).
cv::Rect2d CandidateBox(const cv::Rect2d& full_body, const std::string& source,
                        const verifier::VerifierOptions& verifier);

// The labelled candidates of `runs`: annotated by `annotations` (.idl; a frame the file does not
// list is skipped, it may hold people nobody annotated). Throws std::invalid_argument naming a
// bad run folder or annotation file.
std::vector<RunCandidate> ReadAnnotatedCandidates(const std::vector<std::string>& runs,
                                                  const std::string& annotations,
                                                  const RunCandidateOptions& options);
// The candidates of runs on frames without people: all background.
std::vector<RunCandidate> ReadPeopleFreeCandidates(const std::vector<std::string>& runs,
                                                   const RunCandidateOptions& options);
// The frame image files of `runs` (each once, in order), for windows cut at random.
std::vector<std::string> RunImages(const std::vector<std::string>& runs);

}  // namespace stereoped::training
