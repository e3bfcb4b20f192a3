#include "verifier/hog_verifier.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "verifier/window_crop.h"

namespace stereoped::verifier {

void HogVerifierOptions::Check() const {
  if (!(margin_scale > 0 && margin_scale < 100)) {
    throw std::invalid_argument(
        "HogVerifierOptions::margin_scale = " + std::to_string(margin_scale) +
        ". Violated constraint: in (0, 100)");
  }
}

HogVerifier::HogVerifier(const CandidateOptions& candidates, const HogVerifierOptions& options)
    : Verifier(candidates), options_(options) {
  options_.Check();
  svm_ = cv::HOGDescriptor::getDefaultPeopleDetector();
  if (svm_.size() != hog_.getDescriptorSize() + 1) {
    throw std::runtime_error("HogVerifier: OpenCV's people detector has an unexpected size");
  }
}

double HogVerifier::Margin(const cv::Mat& image_bgr, const cv::Rect2d& box) const {
  // INRIA windows: the person is 96 of 128 rows; the window is half as wide as tall.
  const double h = std::max(box.height, 1.0) * 128.0 / 96.0, w = h / 2.0;
  const cv::Rect2d window(box.x + box.width / 2 - w / 2, box.y + box.height / 2 - h / 2, w, h);
  const cv::Mat crop = CropWindow(image_bgr, window, hog_.winSize);
  hog_.compute(crop, descriptor_, hog_.blockStride, cv::Size(0, 0));
  double m = svm_.back();
  for (size_t i = 0; i < descriptor_.size(); ++i)
    m += static_cast<double>(svm_[i]) * descriptor_[i];
  return m;
}

double HogVerifier::ScoreBox(const cv::Mat& image_bgr, const cv::Rect2d& box) const {
  return 1.0 / (1.0 + std::exp(-Margin(image_bgr, box) / options_.margin_scale));
}

}  // namespace stereoped::verifier
