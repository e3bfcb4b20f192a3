#include "stereo/depth_projector.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace stereoped::stereo {
namespace {

// `value` where `keep`, else +0: an AND of the bits, which vectorises where a select of floats
// may not.
inline float MaskedFloat(float value, bool keep) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  bits &= 0u - static_cast<std::uint32_t>(keep);
  std::memcpy(&value, &bits, sizeof(bits));
  return value;
}

}  // namespace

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
  if (!(geometry_.f_px > 0.0) || !(geometry_.baseline_m > 0.0) ||
      !std::isfinite(geometry_.f_px * geometry_.baseline_m) ||
      !std::isfinite(static_cast<float>(1.0 / geometry_.f_px)) || !std::isfinite(geometry_.cx_px) ||
      !std::isfinite(geometry_.cy_px)) {
    throw std::invalid_argument(
        "DepthProjector: focal length and baseline must be > 0 and finite, the principal point "
        "finite");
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
    float* z_out = result.depth_m.ptr<float>(v);  // may be d itself: read before written
    float* p_out = result.points.ptr<float>(v);
    const float y_ray = (v - cy) * inv_f;
    const int cols = disparity_px.cols;
    // Two passes without branches, so that both vectorise: the depth, then the points from it.
    // An invalid pixel divides by min_disparity (> 0), not by its own zero, negative or NaN
    // disparity, and its values are masked to +0 bit for bit (a product with 0 could be -0).
    for (int u = 0; u < cols; ++u) {
      // `!(d >= min)` also rejects NaN; max(min_d, NaN) is min_d.
      const float quotient = fb / std::max(min_d, d[u]);
      const bool ok = (d[u] >= min_d) & (quotient > 0.0f) & (quotient <= max_z);
      z_out[u] = MaskedFloat(quotient, ok);
    }
    for (int u = 0; u < cols; ++u) {
      const float z = z_out[u];
      const bool ok = z > 0.0f;
      p_out[3 * u] = MaskedFloat((static_cast<float>(u) - cx) * inv_f * z, ok);
      p_out[3 * u + 1] = MaskedFloat(y_ray * z, ok);
      p_out[3 * u + 2] = z;
      valid += static_cast<int>(ok);
    }
  }
  result.valid_count = valid;
  result.success = valid > 0;
}

}  // namespace stereoped::stereo
