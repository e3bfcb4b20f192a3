#pragma once
// Health checks of a run, at warn level, each naming the likely cause and the fix: a calibration
// that does not fit the images (features matched across the first rectified pair lie on
// different rows: stereo/rectification_check.h), or fits only with the left and right images
// exchanged (swapped); ground plane fallbacks on most frames (a wrong height prior for this
// rig); and little valid depth.

#include <string>

#include "io/sequence.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/pipeline_config.h"
#include "stereo/rectification_check.h"

namespace stereoped::app {

class RunHealth {
 public:
  explicit RunHealth(const pipeline::PipelineConfig& config);
  // Call once per processed frame; the first one also matches features across its rectified
  // pair (and, when they do not fit, across the pair with the images exchanged).
  void AddFrame(const pipeline::FrameOutput& out, const common::StereoImages& images,
                const pipeline::FramePipeline& pipeline);
  // The end-of-run warnings.
  void Report() const;

  // The first frame's checks (for tests and run.json): as given, and exchanged (measured only
  // when as given does not fit).
  const stereo::RectificationCheck& first_check() const { return first_check_; }
  const stereo::RectificationCheck& exchanged_check() const { return exchanged_check_; }
  bool swap_suspected() const { return swap_suspected_; }
  bool misfit_suspected() const { return misfit_suspected_; }

 private:
  pipeline::PipelineConfig config_;
  int frames_ = 0, fallbacks_ = 0;
  double valid_sum_ = 0;
  stereo::RectificationCheck first_check_, exchanged_check_;
  bool swap_suspected_ = false, misfit_suspected_ = false;
};

}  // namespace stereoped::app
