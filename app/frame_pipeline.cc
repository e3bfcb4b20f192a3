#include "app/frame_pipeline.h"

#include <opencv2/imgproc.hpp>

namespace stereoped::app {

FramePipeline::FramePipeline(const PipelineConfig& config, const calib::StereoRig& rig,
                             std::optional<detector::TemplateBank> bank)
    : config_(config),
      rectifier_(rig, config.rectifier),
      disparity_(config.disparity),
      depth_(rectifier_.geometry(), config.depth),
      ground_(config.ground),
      labeler_(config.labeling),
      roi_(config.roi) {
  if (bank) detector_.emplace(std::move(*bank), config.detector);
}

std::vector<std::string> FramePipeline::StageNames() { return {"rectify", "disparity", "depth", "ground", "labeling", "roi", "detector"};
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
      if (d.score < config_.th_hard) continue;
      FrameDetection fd;
      fd.detection = d;
      fd.detector_score = d.score;
      fd.full_body_raw = rectifier_.BoxRectifiedToRaw(d.full_body_box);
      fd.upper_body_raw = rectifier_.BoxRectifiedToRaw(d.upper_body_box);
      fd.decided_by = d.score >= config_.th_soft ? "detector" : "unverified";
      out_.detections.push_back(fd);
    }
  }
  return out_;
}

}  // namespace stereoped::app
