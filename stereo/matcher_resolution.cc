#include "stereo/matcher_resolution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stereoped::stereo {
namespace {

// processing_scale must stay above 0.1 (DisparityOptions::Check).
constexpr int kMaxDecimation = 9;
// SGBM's output holds disparity x 16 in 16 bits; far below that, a range this long means a rig
// given in the wrong units.
constexpr int kMaxScaledRange = 1024;

}  // namespace

DisparityOptions ResolveForRig(const DisparityOptions& options, double f_px, double baseline_m) {
  options.Check();
  if (!(std::isfinite(f_px) && f_px > 0.0 && std::isfinite(baseline_m) && baseline_m > 0.0)) {
    throw std::invalid_argument("ResolveForRig: the rig's focal length (" + std::to_string(f_px) +
                                " px) and baseline (" + std::to_string(baseline_m) +
                                " m) must be positive");
  }
  DisparityOptions resolved = options;
  const double f_b = f_px * baseline_m;  // disparity of a point 1 m away, px at full resolution
  if (resolved.processing_scale == 0.0) {
    const long n =
        std::lround(std::min(f_b / options.auto_disparity_at_1m_px, f_px / options.auto_focal_px));
    resolved.processing_scale = 1.0 / static_cast<double>(std::clamp<long>(n, 1, kMaxDecimation));
  }
  if (resolved.num_disparities_px == 0) {
    const double s = resolved.processing_scale;
    // At the matcher's scale: from min_disparity up to the disparity at min_depth_m.
    const double range = f_b * s / options.min_depth_m - options.min_disparity_px * s;
    const int scaled = std::max(16, static_cast<int>(std::ceil(range / 16.0)) * 16);
    if (scaled > kMaxScaledRange) {
      throw std::invalid_argument(
          "ResolveForRig: reaching min_depth_m = " + std::to_string(options.min_depth_m) +
          " m would take " + std::to_string(scaled) + " disparities at the matcher's scale (f " +
          std::to_string(f_px) + " px x baseline " + std::to_string(baseline_m) +
          " m); more than " + std::to_string(kMaxScaledRange) +
          " is no stereo rig this detector can use (a baseline in millimetres instead of "
          "metres?)");
    }
    // Rounded down: the estimator rounds num * s up to a multiple of 16 again, and a
    // full-resolution range rounded up (107 px at 0.3 for 32) would come back one step longer.
    resolved.num_disparities_px = static_cast<int>(std::floor(scaled / s + 1e-9));
  }
  return resolved;
}

double DisparityAt1mPx(const DisparityOptions& resolved, const RectifiedGeometry& geometry) {
  if (!(resolved.processing_scale > 0.0)) {
    throw std::invalid_argument("DisparityAt1mPx: processing_scale is auto (ResolveForRig first)");
  }
  return resolved.processing_scale * geometry.f_px * geometry.baseline_m;
}

}  // namespace stereoped::stereo
