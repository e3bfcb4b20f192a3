#pragma once
// The baseline verifier: OpenCV's stock HOG people detector (Dalal & Triggs, trained on INRIA)
// on the same candidate boxes. Each candidate (a full-body box) is placed in the detector's
// 64x128 window the way INRIA's training windows hold a person: 96 px tall, centred, with a
// 16 px margin above and below. The linear SVM's margin m (>= 0 is OpenCV's default detection)
// is mapped to [0, 1] by the logistic function, score = 1 / (1 + exp(-m / margin_scale)), so
// m = 0 gives 0.5; only the order of scores matters for ROC curves.

#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "verifier/verifier.h"

namespace stereoped::verifier {

struct HogVerifierOptions {
  // Margin units per unit of logit. The stock SVM's margins on people and background are
  // roughly within [-3, 3]; 1 keeps that range spread over (0.05, 0.95).
  double margin_scale = 1.0;
  void Check() const;
};

class HogVerifier : public Verifier {
 public:
  HogVerifier(const CandidateOptions& candidates, const HogVerifierOptions& options = {});

  std::string name() const override { return "hog"; }
  double ScoreBox(const cv::Mat& image_bgr, const cv::Rect2d& box) const override;
  // The SVM margin of exactly this full-body box.
  double Margin(const cv::Mat& image_bgr, const cv::Rect2d& box) const;

 private:
  HogVerifierOptions options_;
  cv::HOGDescriptor hog_;
  std::vector<float> svm_;  // weights, then the bias
  mutable std::vector<float> descriptor_;
};

}  // namespace stereoped::verifier
