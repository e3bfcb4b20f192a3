#include "detector/template_bank.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "common/enum_names.h"

namespace stereoped::detector {

constexpr common::EnumName<TemplateKind> kTemplateKinds[] = {
    {TemplateKind::kSingle, "single"},
    {TemplateKind::kWeighted, "weighted"},
    {TemplateKind::kOrientation, "orientation"},
    {TemplateKind::kDistance, "distance"}};

std::string TemplateKindName(TemplateKind kind) { return common::NameOf(kTemplateKinds, kind); }

TemplateKind TemplateKindFromName(const std::string& name) {
  return common::Parse(kTemplateKinds, name, "template kind");
}

double ScoreCalibration::Score(double distance) const {
  const double z = bias + slope * distance;
  return 1.0 / (1.0 + std::exp(-z));
}

std::pair<int, int> TemplateBank::TemplateRangeFor(double median_depth_m) const {
  const int count = static_cast<int>(templates.size());
  if (kind != TemplateKind::kDistance) return {0, count};
  for (size_t i = 0; i + 1 < range_edges_m.size(); ++i) {
    if (median_depth_m < range_edges_m[i + 1])
      return {static_cast<int>(i), static_cast<int>(i) + 1};
  }
  return {count - 1, count};
}

void TemplateBank::Check(const std::string& source) const {
  auto fail = [&source](const std::string& what) {
    throw std::invalid_argument(source + ": template bank " + what);
  };
  if (templates.empty()) fail("has no templates");
  const cv::Size size = templates[0].mean.size();
  if (size.width != size.height || size.width < 8) fail("templates must be square, >= 8 px");
  for (size_t i = 0; i < templates.size(); ++i) {
    const DepthTemplate& t = templates[i];
    const std::string which = "template " + std::to_string(i);
    if (t.mean.type() != CV_32F || t.mean.size() != size)
      fail(which + " is not CV_32F " + std::to_string(size.width) + "x" +
           std::to_string(size.height));
    if (!cv::checkRange(t.mean)) fail(which + " has NaN or Inf values");
    if (!t.weight.empty()) {
      if (t.weight.type() != CV_32F || t.weight.size() != size)
        fail(which + " weight does not match its mean");
      double min_w = 0;
      cv::minMaxLoc(t.weight, &min_w);
      if (!cv::checkRange(t.weight) || min_w < 0)
        fail(which + " weight has negative, NaN or Inf values");
    }
  }
  if ((kind == TemplateKind::kSingle || kind == TemplateKind::kWeighted) && templates.size() != 1) {
    fail("of kind " + TemplateKindName(kind) + " must have exactly one template");
  }
  if (kind == TemplateKind::kWeighted && templates[0].weight.empty())
    fail("of kind weighted has no weight map");
  if (kind == TemplateKind::kDistance) {
    if (range_edges_m.size() != templates.size() + 1)
      fail("of kind distance needs templates + 1 range edges");
    for (size_t i = 0; i + 1 < range_edges_m.size(); ++i) {
      if (!(range_edges_m[i] < range_edges_m[i + 1])) fail("range edges must increase");
    }
  }
  if (!std::isfinite(calibration.bias) || !std::isfinite(calibration.slope))
    fail("calibration is not finite");
  if (!(full_body_aspect > 0.1 && full_body_aspect < 1.5))
    fail("full_body_aspect must be in (0.1, 1.5)");
}

double TemplateDistance(const cv::Mat& window, const cv::Mat& mean, const cv::Mat& weight) {
  double sum = 0.0, weight_sum = 0.0;
  for (int r = 0; r < window.rows; ++r) {
    const float* x = window.ptr<float>(r);
    const float* t = mean.ptr<float>(r);
    if (weight.empty()) {
      for (int c = 0; c < window.cols; ++c) {
        const float e = t[c] - x[c];
        sum += e * e;
      }
      weight_sum += window.cols;
    } else {
      const float* w = weight.ptr<float>(r);
      for (int c = 0; c < window.cols; ++c) {
        if (w[c] <= 0.0f) continue;
        const float e = t[c] - x[c];
        sum += w[c] * e * e;
        weight_sum += w[c];
      }
    }
  }
  return weight_sum > 0 ? sum / weight_sum : 0.0;
}

MatchingTemplates ResizeForMatching(const TemplateBank& bank, int size) {
  MatchingTemplates m;
  m.size = size;
  for (const DepthTemplate& t : bank.templates) {
    cv::Mat mean, weight;
    cv::resize(t.mean, mean, cv::Size(size, size), 0, 0, cv::INTER_AREA);
    if (!t.weight.empty()) cv::resize(t.weight, weight, cv::Size(size, size), 0, 0, cv::INTER_AREA);
    m.mean.push_back(mean);
    m.weight.push_back(weight);
  }
  return m;
}

}  // namespace stereoped::detector
