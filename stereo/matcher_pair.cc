#include "stereo/matcher_pair.h"

#include <opencv2/imgproc.hpp>

#include "stereo/area_halving.h"

namespace stereoped::stereo {

void ReduceForMatcher(const cv::Mat& full, double scale, cv::Mat* reduced) {
  if (scale == 1.0) {
    full.copyTo(*reduced);
    return;
  }
  // Half scale of an even-sized image (the default on the ETH rig) without cv::resize's per-call
  // buffers; the same pixels.
  if (scale == 0.5 && HalveByArea(full, reduced)) return;
  // By the factor, not a size: cv::resize then takes 1/3 as the exact 3 it is.
  cv::resize(full, *reduced, cv::Size(), scale, scale, cv::INTER_AREA);
}

void RectifyForMatcher(const Rectifier& rectifier, double scale, const cv::Mat& left_raw,
                       const cv::Mat& right_raw, RectifiedPair* full, RectifiedPair* matcher) {
  if (scale == 1.0) {
    rectifier.Rectify(left_raw, right_raw, matcher);
    return;
  }
  if (scale == 0.5 && rectifier.RectifyHalved(left_raw, right_raw, matcher)) return;
  rectifier.Rectify(left_raw, right_raw, full);
  ReduceForMatcher(full->left, scale, &matcher->left);
  ReduceForMatcher(full->right, scale, &matcher->right);
}

}  // namespace stereoped::stereo
