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
    const float* d = disparity_px.ptr<float>(v);
    float* z_out = result.depth_m.ptr<float>(v);
    cv::Vec3f* p_out = result.points.ptr<cv::Vec3f>(v);
    const float y_ray = (v - cy) * inv_f;
    for (int u = 0; u < disparity_px.cols; ++u) {
      // `!(d >= min)` also rejects NaN.
      const float z = d[u] >= min_d ? fb / d[u] : 0.0f;
      if (z > 0.0f && z <= max_z) {
        z_out[u] = z;
        p_out[u] = cv::Vec3f((u - cx) * inv_f * z, y_ray * z, z);
        ++valid;
      } else {
        z_out[u] = 0.0f;
        p_out[u] = cv::Vec3f(0, 0, 0);
      }
    }
  }
  result.valid_count = valid;
  result.success = valid > 0;
}

}  // namespace stereoped::stereo
