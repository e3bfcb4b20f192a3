#pragma once
// Training of the template kinds from normalised upper-body depth crops.

#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "detector/template_bank.h"

namespace stereoped::training {

struct TemplateTrainingOptions {
  detector::TemplateKind kind = detector::TemplateKind::kWeighted;
  // Weighted: w = 1 / max(sigma, sigma_floor) per pixel. Pixels that are background in every
  // crop have sigma = 0; the floor keeps their weight finite (at most 1 / sigma_floor) while
  // still marking them as the most reliable.
  double sigma_floor = 0.1;
  // Orientation: K in [k_min, k_max] chosen by the mean silhouette score, unless k > 0.
  int k_min = 2;
  int k_max = 6;
  int k = 0;
  int kmeans_attempts = 8;
  std::uint32_t seed = 1;
  // Clustering runs on crops shrunk to this size: orientation shows in the silhouette's shape,
  // not in pixel noise.
  int cluster_feature_size = 30;
  // Distance: one template per range [edges[i], edges[i+1]) m. A range with fewer than
  // min_samples_per_range crops gets the template of all crops instead, and says so.
  std::vector<double> range_edges_m = {0.0, 4.0, 7.0, std::numeric_limits<double>::infinity()};
  int min_samples_per_range = 6;

  void Check() const;
};

struct TrainingSample {
  cv::Mat window;      // CV_32F, template_size^2, normalised depth
  double depth_m = 0;  // the normalising median depth
};

// The closed-form minimiser of the paper's energy 1/N sum_i w (t - x_i)^2 + 1 / w (the data
// term averaged; the paper prints a plain sum but derives w = 1 / sigma, which needs the
// average): t = mean, w = 1 / sigma, sigma floored.
void MeanAndWeight(const std::vector<const cv::Mat*>& windows, double sigma_floor, cv::Mat* mean,
                   cv::Mat* weight);

// Mean silhouette score of a clustering (rows of `features` are samples).
double MeanSilhouette(const cv::Mat& features, const std::vector<int>& labels, int k);

struct TemplateTrainingReport {
  std::vector<std::string> lines;  // human-readable: samples per template and range, scores
};

// Throws std::invalid_argument when there are no samples or the options are bad.
detector::TemplateBank TrainTemplateBank(const std::vector<TrainingSample>& samples,
                                         const TemplateTrainingOptions& options,
                                         TemplateTrainingReport* report);

}  // namespace stereoped::training
