#pragma once
// The frame loop's stages, built once per rig and run once per frame.

#include <memory>
#include <string>
#include <vector>

#include "app/pipeline_config.h"
#include "app/sequence.h"
#include "app/timing.h"
#include "calib/stereo_rig.h"
#include "groundplane/ground_plane_estimator.h"
#include "groundplane/structure_labeler.h"
#include "stereo/depth_projector.h"
#include "stereo/disparity_estimator.h"
#include "stereo/rectifier.h"

namespace stereoped::app {

struct FrameOutput {
  stereo::RectifiedPair rectified;  // 8-bit gray
  stereo::DisparityResult disparity;
  stereo::DepthResult depth;
  groundplane::GroundPlaneResult ground;
  groundplane::StructureLabelingResult labels;
};

class FramePipeline {
 public:
  // `rig.image_size` must be set. Throws std::invalid_argument for a bad rig or config.
  FramePipeline(const PipelineConfig& config, const calib::StereoRig& rig);

  // The timing columns, in pipeline order.
  static std::vector<std::string> StageNames();

  // The result stays valid until the next call: its buffers are reused from frame to frame,
  // because fresh pages (first touch) cost more than some stages' work.
  const FrameOutput& Process(const StereoImages& images, TimingRecorder* timing);

  const stereo::Rectifier& rectifier() const { return rectifier_; }

 private:
  PipelineConfig config_;
  stereo::Rectifier rectifier_;
  stereo::DisparityEstimator disparity_;
  stereo::DepthProjector depth_;
  groundplane::GroundPlaneEstimator ground_;
  groundplane::StructureLabeler labeler_;
  FrameOutput out_;
  cv::Mat gray_[2];
};

}  // namespace stereoped::app
