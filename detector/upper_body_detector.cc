#include "detector/upper_body_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/box_overlap.h"
#include "detector/contour.h"

namespace stereoped::detector {

void UpperBodyDetectorOptions::Check() const {
  window.Check();
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("UpperBodyDetectorOptions::" + what);
  };
  if (matching_size_px < 8 || matching_size_px > 150)
    fail("matching_size_px. Violated constraint: in [8, 150]");
  if (!(contour_sigma_fraction >= 0)) fail("contour_sigma_fraction. Violated constraint: >= 0");
  if (max_maxima_per_roi < 1) fail("max_maxima_per_roi. Violated constraint: >= 1");
  if (!(max_distance_m > 0)) fail("max_distance_m. Violated constraint: > 0");
  if (x_offsets.empty() || y_offsets.empty() || scales.empty())
    fail("x_offsets/y_offsets/scales. Violated constraint: non-empty");
  for (double s : scales) {
    if (!(s > 0.3 && s < 3)) fail("scales. Violated constraint: each in (0.3, 3)");
  }
  if (!(min_score >= 0 && min_score < 1)) fail("min_score. Violated constraint: in [0, 1)");
  if (!(nms_iou > 0 && nms_iou <= 1)) fail("nms_iou. Violated constraint: in (0, 1]");
}

UpperBodyDetector::UpperBodyDetector(TemplateBank bank, const UpperBodyDetectorOptions& options)
    : bank_(std::move(bank)), options_(options) {
  options_.Check();
  bank_.Check("UpperBodyDetector");
  matching_ = ResizeForMatching(bank_, options_.matching_size_px);
}

namespace {}  // namespace

std::vector<Detection> SuppressNonMaxima(std::vector<Detection> detections, double iou) {
  std::vector<Detection> kept;
  SuppressNonMaxima(&detections, iou, &kept);
  return kept;
}

void SuppressNonMaxima(std::vector<Detection>* detections, double iou,
                       std::vector<Detection>* kept) {
  // By descending score, equal scores in their first order: an insertion sort, which is stable
  // and, unlike std::stable_sort, needs no buffer (a frame has tens of candidates).
  std::vector<Detection>& d = *detections;
  for (size_t i = 1; i < d.size(); ++i) {
    for (size_t j = i; j > 0 && d[j - 1].score < d[j].score; --j) std::swap(d[j - 1], d[j]);
  }
  kept->clear();
  for (const Detection& candidate : d) {
    bool suppressed = false;
    for (const Detection& k : *kept) {
      if (common::IoU(candidate.upper_body_box, k.upper_body_box) > iou) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) kept->push_back(candidate);
  }
}

DetectorResult UpperBodyDetector::Detect(const DetectorInput& input) const {
  DetectorScratch scratch;
  DetectorResult result;
  Detect(input, &scratch, &result);
  return result;
}

void UpperBodyDetector::Detect(const DetectorInput& input, DetectorScratch* frame,
                               DetectorResult* out) const {
  DetectorResult& result = *out;
  result.detections.clear();
  result.windows_compared = 0;
  result.maxima = 0;
  if (input.depth_m.empty() || !input.rois) return;
  const DepthWindowOptions& wo = options_.window;
  const int size = options_.matching_size_px;
  std::vector<Detection>& candidates = frame->candidates;
  candidates.clear();
  // One window's buffers for all of this frame's windows.
  WindowScratch& scratch = frame->window;
  cv::Mat& x = frame->normalised_window;
  for (size_t r = 0; r < input.rois->size(); ++r) {
    const Roi& roi = (*input.rois)[r];
    if (roi.median_depth_m > options_.max_distance_m) continue;
    const double person_height = roi.box.height;
    const double side = wo.side_per_person_height * person_height;
    if (side < 4) continue;  // too small to hold a head-and-shoulders shape
    const float band = std::max(static_cast<float>(wo.band_m),
                                static_cast<float>(wo.band_fraction * roi.median_depth_m));
    const cv::Rect region(static_cast<int>(std::floor(roi.box.x)),
                          static_cast<int>(std::floor(roi.box.y)),
                          static_cast<int>(std::ceil(roi.box.width)),
                          static_cast<int>(std::ceil(std::min(roi.box.height, 2.0 * side))));
    if (region.width <= 0 || region.height <= 0) continue;
    TopContour(input.depth_m, region, static_cast<float>(roi.median_depth_m) - band,
               static_cast<float>(roi.median_depth_m) + band, &frame->contour);
    std::vector<ContourMaximum>& maxima = frame->maxima;
    ContourMaxima(frame->contour, options_.contour_sigma_fraction * side, &frame->contour_profiles,
                  &maxima);
    if (static_cast<int>(maxima.size()) > options_.max_maxima_per_roi)
      maxima.resize(options_.max_maxima_per_roi);
    result.maxima += static_cast<int>(maxima.size());
    for (const ContourMaximum& m : maxima) {
      const double head_x = region.x + m.column + 0.5;
      double best = std::numeric_limits<double>::infinity();
      Detection det;
      for (double scale : options_.scales) {
        const double s = side * scale;
        for (double dy : options_.y_offsets) {
          for (double dx : options_.x_offsets) {
            const cv::Rect2d window = WindowForPerson(head_x + dx * s, m.top_row + dy * s,
                                                      s / wo.side_per_person_height, wo);
            // The window's own normalising depth, which also picks the distance-bank template.
            const float depth = WindowCentreDepth(input.depth_m, window, wo, &scratch);
            if (!(depth > 0.0f)) continue;
            if (!NormalisedWindow(input.depth_m, window, size, wo, depth, &x, &scratch)) continue;
            ++result.windows_compared;
            const auto [first, last] = bank_.TemplateRangeFor(depth);
            for (int t = first; t < last; ++t) {
              const double d = TemplateDistance(x, matching_.mean[t], matching_.weight[t]);
              if (d < best) {
                best = d;
                det.upper_body_box = window;
                det.template_index = t;
                det.depth_m = depth;
              }
            }
          }
        }
      }
      if (!std::isfinite(best)) continue;
      det.template_distance = best;
      det.score = bank_.calibration.Score(best);
      if (det.score < options_.min_score) continue;
      det.roi_index = static_cast<int>(r);
      // Full body: from the head top down to the ground under the window centre.
      const cv::Rect2d& ub = det.upper_body_box;
      const double head_top = ub.y + wo.head_top_fraction * ub.height;
      const double u = ub.x + ub.width / 2, v = ub.y + ub.height / 2;
      const stereo::RectifiedGeometry& g = input.geometry;
      const Eigen::Vector3d centre((u - g.cx_px) * det.depth_m / g.f_px,
                                   (v - g.cy_px) * det.depth_m / g.f_px, det.depth_m);
      det.ground_point = centre - input.plane.HeightOf(centre) * input.plane.normal;
      det.ground_xz = input.plane.GroundCoordinates(det.ground_point);
      const double foot_v = ProjectPoint(g, det.ground_point).y;
      const double height = std::max(ub.height, foot_v - head_top);
      const double width = bank_.full_body_aspect * height;
      det.full_body_box = cv::Rect2d(u - width / 2, head_top, width, height);
      candidates.push_back(det);
    }
  }
  SuppressNonMaxima(&candidates, options_.nms_iou, &result.detections);
}

}  // namespace stereoped::detector
