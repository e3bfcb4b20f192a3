#pragma once
// The top contour of a person-shaped depth region and its local maxima (head candidates).

#include <opencv2/core.hpp>
#include <vector>

namespace stereoped::detector {

// For each column of `region` (in `depth_m`, CV_32F), the row of the highest pixel whose depth
// lies in [min_depth_m, max_depth_m]; -1 where the column has none.
std::vector<int> TopContour(const cv::Mat& depth_m, const cv::Rect& region, float min_depth_m,
                            float max_depth_m);
// The same into `contour`, reusing its buffer.
void TopContour(const cv::Mat& depth_m, const cv::Rect& region, float min_depth_m,
                float max_depth_m, std::vector<int>* contour_out);

struct ContourMaximum {
  int column;      // index into the contour
  double top_row;  // smoothed row of the contour there (image rows, smaller = higher)
};

// Local maxima (highest points: smallest rows) of the contour after Gaussian smoothing with
// `sigma` columns; empty columns are bridged, not treated as peaks. Plateaus give one maximum
// at their centre. Sorted from the highest.
std::vector<ContourMaximum> ContourMaxima(const std::vector<int>& contour, double sigma);

// The profiles ContourMaxima works on, kept between calls.
struct ContourScratch {
  std::vector<double> height, smooth;
};
// The same into `maxima`, reusing its and the scratch's buffers.
void ContourMaxima(const std::vector<int>& contour, double sigma, ContourScratch* scratch,
                   std::vector<ContourMaximum>* maxima_out);

}  // namespace stereoped::detector
