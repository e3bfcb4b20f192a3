#include "app/frame_pipeline.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace stereoped::app {

FramePipeline::FramePipeline(const PipelineConfig& config, const calib::StereoRig& rig,
                             std::optional<detector::TemplateBank> bank,
                             const std::string& verifier_weights)
    : config_(config),
      rectifier_(rig, config.rectifier),
      disparity_(config.disparity),
      depth_(rectifier_.geometry(), config.depth),
      ground_(config.ground),
      labeler_(config.labeling),
      roi_(config.roi) {
  if (bank) detector_.emplace(std::move(*bank), config.detector);
  if (bank) verifier_ = verifier::MakeVerifier(config.verifier, verifier_weights);
}

std::vector<std::string> FramePipeline::StageNames() { return {"rectify", "disparity", "depth", "ground", "labeling", "roi", "detector", "verifier"};
}

const FrameOutput& FramePipeline::Process(const StereoImages& images, TimingRecorder* timing) {
  {
    ScopedStageTimer t(timing, "rectify");
    // Matching and depth need gray only; converting before the remap saves two thirds of it.
    cv::cvtColor(images.left, gray_[0], cv::COLOR_BGR2GRAY);
    cv::cvtColor(images.right, gray_[1], cv::COLOR_BGR2GRAY);
    rectifier_.Rectify(gray_[0], gray_[1], &out_.rectified);
  }
  {
    ScopedStageTimer t(timing, "disparity");
    disparity_.Compute(out_.rectified.left, out_.rectified.right, &out_.disparity);
  }
  {
    ScopedStageTimer t(timing, "depth");
    depth_.Project(out_.disparity.disparity_px, &out_.depth);
  }
  const double f_px = rectifier_.geometry().f_px;
  {
    ScopedStageTimer t(timing, "ground");
    out_.ground = ground_.Estimate({out_.depth.points, f_px});
  }
  {
    ScopedStageTimer t(timing, "labeling");
    out_.labels = labeler_.Label({out_.depth.points, f_px, out_.ground.plane});
  }
  {
    ScopedStageTimer t(timing, "roi");
    out_.rois = roi_.Extract({&out_.labels.object_points, out_.ground.plane, rectifier_.geometry(),
                              out_.labels.stride});
  }
  out_.detections.clear();
  if (!detector_) return out_;
  {
    ScopedStageTimer t(timing, "detector");
    out_.detector = detector_->Detect(
        {out_.depth.depth_m, &out_.rois.rois, out_.ground.plane, rectifier_.geometry()});
    for (const detector::Detection& d : out_.detector.detections) {
      if (d.score < config_.verifier.th_hard) continue;
      FrameDetection fd;
      fd.detection = d;
      fd.detector_score = d.score;
      fd.full_body_raw = rectifier_.BoxRectifiedToRaw(d.full_body_box);
      fd.upper_body_raw = rectifier_.BoxRectifiedToRaw(d.upper_body_box);
      fd.decided_by = d.score >= config_.verifier.th_soft ? "detector" : "unverified";
      out_.detections.push_back(fd);
    }
  }
  if (!verifier_) return out_;
  {
    // The paper's Sec. V: the unreliable detections are re-scored on the colour image; the
    // verifier's score replaces theirs and decides, against th_hard, whether they stay.
    ScopedStageTimer t(timing, "verifier");
    std::vector<FrameDetection> kept;
    for (FrameDetection& fd : out_.detections) {
      if (fd.decided_by == "unverified") {
        const verifier::VerifierScore v = verifier_->Score(images.left, fd.full_body_raw);
        fd.detection.score = v.score;
        fd.verifier_box = v.best_box;
        fd.decided_by = "verifier";
        if (v.score < config_.verifier.th_hard) continue;
      }
      kept.push_back(fd);
    }
    std::stable_sort(kept.begin(), kept.end(), [](const FrameDetection& a, const FrameDetection& b) {
      return a.detection.score > b.detection.score;
    });
    out_.detections = std::move(kept);
  }
  return out_;
}

}  // namespace stereoped::app
