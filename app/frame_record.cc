#include "app/frame_record.h"

#include <cmath>

namespace stereoped::app {
namespace {

// JSON has no NaN; a non-finite number (never expected) is written as null, not as garbage.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json PlaneJson(const groundplane::GroundPlane& p) {
  return {{"normal", {Number(p.normal.x()), Number(p.normal.y()), Number(p.normal.z())}},
          {"d", Number(p.d)},
          {"height_m", Number(p.camera_height_m())},
          {"pitch_deg", Number(p.pitch_deg())},
          {"roll_deg", Number(p.roll_deg())}};
}

}  // namespace

nlohmann::json Box(const cv::Rect2d& b) {
  return {Number(b.x), Number(b.y), Number(b.x + b.width), Number(b.y + b.height)};
}

nlohmann::json DetectionJson(const FrameDetection& d) {
  const detector::Detection& det = d.detection;
  return {{"box", Box(d.full_body_raw)},
          {"upper_body_box", Box(d.upper_body_raw)},
          {"score", Number(det.score)},
          {"detector_score", Number(d.detector_score)},
          {"decided_by", d.decided_by},
          {"distance", Number(det.distance)},
          {"depth_m", Number(det.depth_m)},
          {"ground_xz_m", {Number(det.ground_xz.x()), Number(det.ground_xz.y())}},
          {"template", det.template_index},
          {"verifier_box", d.decided_by == "verifier" ? Box(d.verifier_box) : nlohmann::json()}};
}

nlohmann::json FrameRecord(const FramePaths& frame, const FrameOutput& out) {
  nlohmann::json detections = nlohmann::json::array();
  for (const FrameDetection& d : out.detections) detections.push_back(DetectionJson(d));
  const double valid_fraction =
      out.depth.depth_m.empty() ? 0.0
                                : static_cast<double>(out.depth.valid_count) / out.depth.depth_m.total();
  return {{"frame", frame.annotation_name},
          {"index", frame.index},
          {"valid_depth_fraction", Number(valid_fraction)},
          {"ground",
           {{"plane", PlaneJson(out.ground.plane)},
            {"status", out.ground.status},
            {"candidates", out.ground.candidate_count},
            {"inliers", out.ground.inlier_count},
            {"rms_m", Number(out.ground.rms_m)}}},
          {"labeling",
           {{"object_points", out.labels.object_points.size()},
            {"object_cells", out.labels.object_cells},
            {"elevated_cells", out.labels.elevated_cells}}},
          {"rois", out.rois.rois.size()},
          {"detections", detections}};
}

}  // namespace stereoped::app
