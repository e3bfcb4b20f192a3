#pragma once
// Disparity to metric depth and an organised point cloud in the rectified left camera frame
// (x right, y down, z forward, metres).

#include <opencv2/core.hpp>

#include "stereo/rectifier.h"

namespace stereoped::stereo {

struct DepthOptions {
  // Disparities below this are treated as invalid: sub-pixel disparities are mostly noise and
  // would put points tens of metres away.
  double min_disparity_px = 1.0;
  // Points beyond this depth are dropped (the detector's useful range is ~15 m on this rig).
  double max_depth_m = 30.0;

  void Check() const;
};

struct DepthResult {
  cv::Mat depth_m;  // CV_32F, 0 = invalid, never NaN
  cv::Mat points;   // CV_32FC3, (0,0,0) where depth is invalid
  int valid_count = 0;
  bool success = false;  // false when no pixel has valid depth
};

class DepthProjector {
 public:
  DepthProjector(const RectifiedGeometry& geometry, const DepthOptions& options);
  DepthResult Project(const cv::Mat& disparity_px) const;
  // The same into `out`, reusing its buffers across frames.
  void Project(const cv::Mat& disparity_px, DepthResult* out) const;

 private:
  RectifiedGeometry geometry_;
  DepthOptions options_;
};

}  // namespace stereoped::stereo
