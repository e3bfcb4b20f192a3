#pragma once
// Depth upper-body templates behind one interface: single (the predecessor's mean), weighted
// (mean t and w = 1/sigma per pixel), orientation (k-means clusters, distance = min over them)
// and distance (one template per depth range, chosen by the window's median depth).

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace stereoped::detector {

enum class TemplateKind { kSingle, kWeighted, kOrientation, kDistance };
std::string TemplateKindName(TemplateKind kind);
// Throws std::invalid_argument for a name other than single|weighted|orientation|distance.
TemplateKind TemplateKindFromName(const std::string& name);

struct DepthTemplate {
  cv::Mat mean;    // CV_32F, template_size^2, normalised depth (0 = background)
  cv::Mat weight;  // CV_32F same size, or empty for uniform weights
  int samples = 0;
  std::string label;  // "all", "cluster 2", "[4, 7) m", ...
};

// score = 1 / (1 + exp(-(bias + slope * distance))), a probability fitted on training windows
// (slope < 0: a smaller distance is more likely a person).
struct ScoreCalibration {
  double bias = 7.0;     // untrained default: 0.5 at distance 0.35, the predecessor's
  double slope = -20.0;  // stereo acceptance threshold, 0.88 at 0.25
  bool fitted = false;
  double Score(double distance) const;
};

struct TemplateBank {
  static constexpr int kFormatVersion = 1;
  TemplateKind kind = TemplateKind::kSingle;
  std::vector<DepthTemplate> templates;
  // Distance kind: templates[i] serves median depths in [range_edges_m[i], range_edges_m[i+1]);
  // the last edge may be +inf. A range trained on too few samples holds a copy of the template
  // trained on all samples, labelled so (see TrainTemplateBank).
  std::vector<double> range_edges_m;
  // Orientation kind: the mean silhouette score of every K tried, and the K chosen.
  std::vector<std::pair<int, double>> silhouette_scores;
  ScoreCalibration calibration;
  // Width / height of the annotated full-body boxes the templates were trained on; the
  // detector draws full-body boxes with it.
  double full_body_aspect = 0.38;
  std::string training_config;  // the command and configuration that trained it

  // Indices [first, last) of the templates to compare a window of this median depth with: all
  // of them, or the distance bank's one for that depth.
  std::pair<int, int> TemplateRangeFor(double median_depth_m) const;
  // Throws std::invalid_argument naming `source` and what is inconsistent.
  void Check(const std::string& source) const;
  int template_size() const { return templates.empty() ? 0 : templates[0].mean.rows; }
};

// Weighted squared distance sum w (t - x)^2 / sum w over the pixels with w > 0 (uniform when
// `weight` is empty). `window`, `mean`, `weight` are CV_32F of one size.
double TemplateDistance(const cv::Mat& window, const cv::Mat& mean, const cv::Mat& weight);

// The bank's templates resized once to the matching resolution.
struct MatchingTemplates {
  std::vector<cv::Mat> mean, weight;
  int size = 0;
};
MatchingTemplates ResizeForMatching(const TemplateBank& bank, int size);

}  // namespace stereoped::detector
