#include "detector/contour.h"

#include <algorithm>
#include <cmath>

namespace stereoped::detector {

std::vector<int> TopContour(const cv::Mat& depth_m, const cv::Rect& region, float min_depth_m,
                            float max_depth_m) {
  std::vector<int> contour;
  TopContour(depth_m, region, min_depth_m, max_depth_m, &contour);
  return contour;
}

void TopContour(const cv::Mat& depth_m, const cv::Rect& region, float min_depth_m,
                float max_depth_m, std::vector<int>* contour_out) {
  const cv::Rect r = region & cv::Rect(0, 0, depth_m.cols, depth_m.rows);
  std::vector<int>& contour = *contour_out;
  contour.assign(std::max(0, region.width), -1);
  for (int v = r.y; v < r.y + r.height; ++v) {
    const float* row = depth_m.ptr<float>(v);
    for (int u = r.x; u < r.x + r.width; ++u) {
      const int c = u - region.x;
      if (contour[c] < 0 && row[u] >= min_depth_m && row[u] <= max_depth_m && row[u] > 0.0f) {
        contour[c] = v;
      }
    }
  }
}

std::vector<ContourMaximum> ContourMaxima(const std::vector<int>& contour, double sigma) {
  ContourScratch scratch;
  std::vector<ContourMaximum> maxima;
  ContourMaxima(contour, sigma, &scratch, &maxima);
  return maxima;
}

void ContourMaxima(const std::vector<int>& contour, double sigma, ContourScratch* scratch,
                   std::vector<ContourMaximum>* maxima_out) {
  const int n = static_cast<int>(contour.size());
  std::vector<ContourMaximum>& maxima = *maxima_out;
  maxima.clear();
  if (n == 0) return;
  // Height profile: larger = higher. Empty columns take the lowest valid row (bridged below
  // the silhouette) so that they never create a peak.
  int lowest = -1;
  for (int v : contour) lowest = std::max(lowest, v);
  if (lowest < 0) return;
  std::vector<double>& height = scratch->height;
  height.resize(n);
  for (int i = 0; i < n; ++i) height[i] = -(contour[i] >= 0 ? contour[i] : lowest);
  // Gaussian smoothing (normalised at the borders).
  std::vector<double>& smooth = scratch->smooth;
  smooth.resize(n);
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  for (int i = 0; i < n; ++i) {
    double sum = 0, weight = 0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;
      const double w = sigma > 0 ? std::exp(-0.5 * k * k / (sigma * sigma)) : (k == 0);
      sum += w * height[j];
      weight += w;
    }
    smooth[i] = sum / weight;
  }
  // Strict rises then falls, with plateaus resolved to their centre.
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && std::abs(smooth[j + 1] - smooth[i]) < 1e-9) ++j;
    const bool rise = i == 0 || smooth[i - 1] < smooth[i];
    const bool fall = j == n - 1 || smooth[j + 1] < smooth[i];
    if (rise && fall && contour[(i + j) / 2] >= 0) maxima.push_back({(i + j) / 2, -smooth[i]});
    i = j + 1;
  }
  std::sort(maxima.begin(), maxima.end(),
            [](const ContourMaximum& a, const ContourMaximum& b) { return a.top_row < b.top_row; });
}

}  // namespace stereoped::detector
