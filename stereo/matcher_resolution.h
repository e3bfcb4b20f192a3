#pragma once
// The matcher's resolution and search range for a rig, when DisparityOptions leaves them to
// `auto`: what a camera needs to see people in depth is a metric depth resolution and a nearest
// depth, not a pixel count, so a 1920x1440 camera is matched at the cost of a VGA one.

#include "stereo/disparity_estimator.h"
#include "stereo/rectified_geometry.h"

namespace stereoped::stereo {

// `options` with processing_scale and num_disparities_px resolved for a rectified camera of
// focal length f_px and baseline baseline_m (values already given are kept):
//  - processing_scale = 1/n, n = round(min(f * B / auto_disparity_at_1m_px, f / auto_focal_px)),
//    at least 1 and at most 9: a whole-pixel decimation (INTER_AREA then averages whole camera
//    pixels) that keeps both the depth resolution and the pixels on a person near what the ETH
//    rig has at half scale. ETH (f 504 px, B 0.40 m): min(2.02, 2.01) -> 1/2. The same field of
//    view with twice the pixels: 1/4. KITTI (f 718 px, B 0.54 m): min(3.9, 2.9) -> 1/3.
//  - num_disparities_px: the range, a multiple of 16 at the matcher's scale, that reaches from
//    min_disparity_px down to min_depth_m, given at full resolution. ETH: 63.1 -> 64 at 1/2,
//    128 px.
// Throws std::invalid_argument for a non-positive or non-finite f or baseline.
DisparityOptions ResolveForRig(const DisparityOptions& options, double f_px, double baseline_m);

// The disparity of a point 1 m away at the matcher's scale, f x processing_scale x baseline (px):
// what the matcher's depth noise scales with (k z^2, k = disparity noise / this). `resolved`
// must have processing_scale given (the estimator's options()). ETH at half scale: 100.7 px.
double DisparityAt1mPx(const DisparityOptions& resolved, const RectifiedGeometry& geometry);

}  // namespace stereoped::stereo
