#pragma once
// Pictures for people: colour-mapped disparity and overlays.

#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/frame_pipeline.h"
#include "reports/track_drawing.h"

namespace stereoped::reports {

// Disparity (CV_32F px, <= 0 invalid) as a BGR image: TURBO colour map scaled to
// [0, max_disparity_px], invalid pixels black.
cv::Mat ColorizeDisparity(const cv::Mat& disparity_px, double max_disparity_px);

// Full-body (thick) and upper-body (thin) boxes on the raw left image with their final scores:
// green when the depth score alone kept them (paper rule), orange when decided with the verifier
// ("(v)"; "(p)" for an appearance proposal), red when kept unverified; the ROIs drawn faintly.
// With `history` (tracking on), each person is drawn in its track's colour with its id and the
// trail of its feet; a coasting track's predicted box is dashed.
cv::Mat DrawDetections(const cv::Mat& left_raw,
                       const std::vector<pipeline::FrameDetection>& detections,
                       const std::vector<cv::Rect2d>& rois_raw = {},
                       const TrackHistory* history = nullptr);

// The structure labels (CV_8U groundplane::StructureLabel on a grid of `stride` px) blended over
// the rectified left image: ground green, object red, clutter (sparse or free-space-band points)
// blue, elevated yellow, with a legend.
cv::Mat DrawStructureLabels(const cv::Mat& rectified_left, const cv::Mat& labels, int stride);

}  // namespace stereoped::reports
