#include "pipeline/frame_record.h"

#include <cmath>
#include <filesystem>

namespace stereoped::pipeline {
using namespace stereoped::calib;        // NOLINT(google-build-using-namespace)
using namespace stereoped::stereo;       // NOLINT(google-build-using-namespace)
using namespace stereoped::groundplane;  // NOLINT(google-build-using-namespace)
using namespace stereoped::detector;     // NOLINT(google-build-using-namespace)
using namespace stereoped::verifier;     // NOLINT(google-build-using-namespace)
using namespace stereoped::io;           // NOLINT(google-build-using-namespace)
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
  const bool template_match = d.source == CandidateSource::kTemplate;
  const bool verified = d.appearance_score >= 0;
  return {{"box", Box(d.full_body_raw)},
          {"upper_body_box", template_match ? Box(d.upper_body_raw) : nlohmann::json()},
          {"source", CandidateSourceName(d.source)},
          {"score", Number(det.score)},
          {"depth_score", Number(d.depth_score)},
          {"appearance_score", verified ? Number(d.appearance_score) : nlohmann::json()},
          {"decided_by", pipeline::DecisionName(d.decision)},
          {"template_distance", template_match ? Number(det.template_distance) : nlohmann::json()},
          {"depth_m", Number(det.depth_m)},
          {"ground_xz_m", {Number(det.ground_xz.x()), Number(det.ground_xz.y())}},
          {"template", det.template_index},
          {"verifier_box", verified ? Box(d.verifier_box) : nlohmann::json()}};
}

nlohmann::json FrameRecord(const io::FrameInfo& frame, const FrameOutput& out) {
  nlohmann::json detections = nlohmann::json::array();
  for (const FrameDetection& d : out.detections) detections.push_back(DetectionJson(d));
  nlohmann::json rois = nlohmann::json::array();
  for (size_t i = 0; i < out.rois.rois.size() && i < out.rois_raw.size(); ++i) {
    const detector::Roi& r = out.rois.rois[i];
    rois.push_back({{"box", Box(out.rois_raw[i])},
                    {"depth_m", Number(r.median_depth_m)},
                    {"top_height_m", Number(r.top_height_m)},
                    {"points", r.point_count}});
  }
  // Every candidate with its evidence and decision: what fit-decision fits on and what
  // train-verifier mines hard negatives from.
  nlohmann::json candidates = nlohmann::json::array();
  int verified = 0;
  for (const FrameDetection& d : out.candidates) {
    verified += d.appearance_score >= 0 ? 1 : 0;
    candidates.push_back(
        {{"box", Box(d.full_body_raw)},
         {"source", CandidateSourceName(d.source)},
         {"depth_score", Number(d.depth_score)},
         {"appearance_score",
          d.appearance_score >= 0 ? Number(d.appearance_score) : nlohmann::json()},
         {"decided_by", pipeline::DecisionName(d.decision)},
         {"score", Number(d.detection.score)},
         {"verifier_box", d.appearance_score >= 0 ? Box(d.verifier_box) : nlohmann::json()}});
  }
  const double valid_fraction =
      out.depth.depth_m.empty()
          ? 0.0
          : static_cast<double>(out.depth.valid_count) / out.depth.depth_m.total();
  std::error_code ec;
  const bool file = std::filesystem::exists(frame.left, ec);
  return {{"frame", frame.name},
          {"index", frame.index},
          {"timestamp_s", Number(frame.timestamp_s)},
          {"timestamp_source", frame.source_time ? "source" : "wall clock"},
          {"left_image", file ? std::filesystem::absolute(frame.left).string() : frame.left},
          {"valid_depth_fraction", Number(valid_fraction)},
          {"ground",
           {{"plane", PlaneJson(out.ground.plane)},
            {"status", groundplane::GroundStatusName(out.ground.status)},
            {"fallback_reason", out.ground.status == groundplane::GroundStatus::kFallback
                                    ? nlohmann::json(out.ground.fallback_reason)
                                    : nlohmann::json()},
            {"candidates", out.ground.candidate_count},
            {"inliers", out.ground.inlier_count},
            {"rms_m", Number(out.ground.rms_m)}}},
          {"labeling",
           {{"object_points", out.labels.object_points.size()},
            {"object_cells", out.labels.object_cells},
            {"elevated_cells", out.labels.elevated_cells}}},
          {"rois", rois},
          {"candidates",
           {{"templates", out.detector.detections.size()},
            {"proposals", out.proposals.proposals.size()},
            {"verified", verified},
            {"all", candidates}}},
          {"detections", detections}};
}

}  // namespace stereoped::pipeline
