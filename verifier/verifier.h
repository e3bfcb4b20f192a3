#pragma once
// The verify step of the frame loop (the paper's Sec. V): a detection whose depth score lies in
// [th_hard, th_soft) is unreliable; a verifier re-scores it on the colour image over a few
// candidate boxes around the full-body box it implies, and the best candidate's score replaces
// the detection's.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "verifier/candidate_boxes.h"

namespace stereoped::verifier {

struct VerifierOptions {
  // jointdeep (the paper's choice) | hog (OpenCV's people detector, a baseline) | none.
  std::string kind = "jointdeep";
  // Detections scoring >= th_soft are accepted without verification: 0.8, the paper's best.
  double th_soft = 0.8;
  // Detections scoring < th_hard are rejected without verification. The paper gives no value.
  // The depth score is a calibrated probability (detector/score_calibration.h); people it puts
  // at 0.3-0.5 exist (partly occluded, far), so 0.3 lets the verifier decide them. On the
  // Bahnhof frames 1-5 (weighted bank, jointDeep): th_hard 0.5 keeps 13 of 19 people, 0.3 and
  // 0.2 keep 14, both with no false positive; 0.05 lets one background window through.
  double th_hard = 0.3;
  CandidateOptions candidates;

  // Throws std::invalid_argument("VerifierOptions::field = v. Violated constraint: ...").
  void Check() const;
};

struct VerifierScore {
  double score = 0;     // in [0, 1], higher = more likely a person: the best candidate's
  cv::Rect2d best_box;  // the candidate that scored it, image pixels
  int candidates = 0;   // how many candidates were scored
};

// Score() keeps scratch buffers: one verifier per thread.
class Verifier {
 public:
  virtual ~Verifier();
  virtual std::string name() const = 0;
  // image_bgr: the raw left image, 8-bit BGR (gray and BGRA are accepted; gray has no colour
  // information, which the jointDeep channels then miss). full_body_box: in its pixels; it may
  // lie partly or wholly outside the image or be tiny. Throws std::invalid_argument only for an
  // empty image, an unsupported pixel type or a non-finite box.
  virtual VerifierScore Score(const cv::Mat& image_bgr, const cv::Rect2d& full_body_box) const = 0;
};

// The verifier `options.kind` names; nullptr for "none". jointdeep reads `weights_path` (throws
// std::runtime_error / std::invalid_argument naming the file and the problem); hog ignores it.
std::unique_ptr<Verifier> MakeVerifier(const VerifierOptions& options,
                                       const std::string& weights_path);

}  // namespace stereoped::verifier
