#include "app/frame_pipeline.h"

#include <opencv2/imgproc.hpp>

namespace stereoped::app {

FramePipeline::FramePipeline(const PipelineConfig& config, const calib::StereoRig& rig)
    : config_(config),
      rectifier_(rig, config.rectifier),
      disparity_(config.disparity),
      depth_(rectifier_.geometry(), config.depth),
      ground_(config.ground),
      labeler_(config.labeling) {}

std::vector<std::string> FramePipeline::StageNames() { return {"rectify", "disparity", "depth", "ground", "labeling"};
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
  return out_;
}

}  // namespace stereoped::app
