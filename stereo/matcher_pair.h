#pragma once
// The pair the disparity matcher works on: the rectified pair reduced to the matcher's scale.
// DisparityEstimator::Compute reduces a rectified pair itself; the frame loop has it made
// straight from the raw images (RectifyForMatcher), in one pass on the ETH rig (issue 17), and
// gets the same pixels.

#include <opencv2/core.hpp>

#include "stereo/rectifier.h"

namespace stereoped::stereo {

// `full` (8-bit gray) reduced by `scale` in (0, 1] into `reduced`: HalveByArea at exactly 1/2 of
// an even size, else cv::resize INTER_AREA by the factor (at 1, a copy).
void ReduceForMatcher(const cv::Mat& full, double scale, cv::Mat* reduced);

// A raw gray pair rectified and reduced by `scale` (ReduceForMatcher of Rectifier::Rectify),
// into `matcher`: at 1 rectified straight into it; at 1/2 where the rectifier can, in one pass
// (Rectifier::RectifyHalved); else through `full` (the full-size rectified pair).
void RectifyForMatcher(const Rectifier& rectifier, double scale, const cv::Mat& left_raw,
                       const cv::Mat& right_raw, RectifiedPair* full, RectifiedPair* matcher);

}  // namespace stereoped::stereo
