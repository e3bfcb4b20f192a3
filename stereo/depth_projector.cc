#include "stereo/depth_projector.h"

#include <stdexcept>
#include <string>

namespace stereoped::stereo {

void DepthOptions::Check() const {
  if (!(min_disparity_px > 0.0)) {
    throw std::invalid_argument("DepthOptions::min_disparity_px = " +
                                std::to_string(min_disparity_px) + ". Violated constraint: > 0");
  }
  if (!(max_depth_m > 0.0)) {
    throw std::invalid_argument("DepthOptions::max_depth_m = " + std::to_string(max_depth_m) +
                                ". Violated constraint: > 0");
  }
}

DepthProjector::DepthProjector(const RectifiedGeometry& geometry, const DepthOptions& options)
    : geometry_(geometry), options_(options) {
  options_.Check();
  if (!(geometry_.f_px > 0.0) || !(geometry_.baseline_m > 0.0)) {
    throw std::invalid_argument("DepthProjector: focal length and baseline must be > 0");
  }
}

DepthResult DepthProjector::Project(const cv::Mat& disparity_px) const {
  DepthResult result;
  Project(disparity_px, &result);
  return result;
}

void DepthProjector::Project(const cv::Mat& disparity_px, DepthResult* out) const {
  if (disparity_px.type() != CV_32F) {
    throw std::invalid_argument("DepthProjector: disparity must be CV_32F");
  }
  DepthResult& result = *out;
  result.depth_m.create(disparity_px.size(), CV_32F);
  result.points.create(disparity_px.size(), CV_32FC3);
  const float fb = static_cast<float>(geometry_.f_px * geometry_.baseline_m);
  const float inv_f = static_cast<float>(1.0 / geometry_.f_px);
  const float cx = static_cast<float>(geometry_.cx_px), cy = static_cast<float>(geometry_.cy_px);
  const float min_d = static_cast<float>(options_.min_disparity_px);
  const float max_z = static_cast<float>(options_.max_depth_m);
  int valid = 0;
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* __restrict d = disparity_px.ptr<float>(v);
    float* __restrict z_out = result.depth_m.ptr<float>(v);
    float* __restrict p_out = result.points.ptr<float>(v);
    const float y_ray = (v - cy) * inv_f;
    const int cols = disparity_px.cols;
    // Two passes without branches, so that both vectorise: the depth, then the points from it.
    // Where the point is invalid, z = 0 and x, y are +-0; adding +0 makes them +0 and leaves
    // every other value as it is.
    for (int u = 0; u < cols; ++u) {
      // `!(d >= min)` also rejects NaN.
      const float quotient = fb / d[u];
      const bool ok = (d[u] >= min_d) & (quotient > 0.0f) & (quotient <= max_z);
      z_out[u] = ok ? quotient : 0.0f;
    }
    for (int u = 0; u < cols; ++u) {
      const float z = z_out[u];
      p_out[3 * u] = (static_cast<float>(u) - cx) * inv_f * z + 0.0f;
      p_out[3 * u + 1] = y_ray * z + 0.0f;
      p_out[3 * u + 2] = z;
      valid += z > 0.0f ? 1 : 0;
    }
  }
  result.valid_count = valid;
  result.success = valid > 0;
}

}  // namespace stereoped::stereo
