#pragma once
// Rectification of raw stereo pairs: maps built once per rig, one remap per image per frame,
// and the point/box mapping between the raw left image (where annotations and outputs live)
// and the rectified left image (where depth lives).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "calib/stereo_rig.h"
#include "stereo/rectified_geometry.h"

namespace stereoped::stereo {

struct RectifierOptions {
  // cv::stereoRectify free scaling: 0 keeps only valid pixels (no black borders, which SGBM
  // would match as texture-less), 1 keeps every source pixel. 0 suits detection.
  double alpha = 0.0;
  // Interpolation of the remap. Linear is the accuracy/speed sweet spot for 8-bit images.
  int interpolation = cv::INTER_LINEAR;

  // Throws std::invalid_argument naming the violated constraint.
  void Check() const;
};

struct RectifiedPair {
  cv::Mat left;   // same type as the input
  cv::Mat right;
};

class Rectifier {
 public:
  // `rig.image_size` must be set. Throws std::invalid_argument for a bad rig or options.
  Rectifier(const calib::StereoRig& rig, const RectifierOptions& options);

  // Remaps a raw pair; both must have the rig's image size (checked, throws).
  RectifiedPair Rectify(const cv::Mat& left_raw, const cv::Mat& right_raw) const;
  // The same into `out`, reusing its buffers (fresh pages cost more than the remap itself).
  void Rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, RectifiedPair* out) const;
  // Remaps one raw left image (for overlays and appearance checks in the rectified frame).
  cv::Mat RectifyLeft(const cv::Mat& left_raw) const;

  const RectifiedGeometry& geometry() const { return geometry_; }

  cv::Point2d RawToRectified(const cv::Point2d& raw_left_px) const;
  cv::Point2d RectifiedToRaw(const cv::Point2d& rectified_left_px) const;
  // Boxes are mapped by the midpoints of their four edges, so that a person's head top and
  // foot point (the parts that matter for matching) map exactly; BoxRectifiedToRaw is the
  // exact inverse of BoxRawToRectified (to 1e-3 px).
  cv::Rect2d BoxRawToRectified(const cv::Rect2d& raw_box) const;
  cv::Rect2d BoxRectifiedToRaw(const cv::Rect2d& rectified_box) const;

 private:
  calib::StereoRig rig_;
  RectifierOptions options_;
  RectifiedGeometry geometry_;
  cv::Matx33d R2_;
  cv::Mat left_map1_, left_map2_, right_map1_, right_map2_;
};

}  // namespace stereoped::stereo
