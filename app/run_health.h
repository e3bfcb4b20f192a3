#pragma once
// Health checks of a run, at warn level, each naming the likely cause and the fix: a left/right
// swap (the disparity is denser with the images exchanged; checked on the first frame), ground
// plane fallbacks on most frames (a wrong height prior for this rig), and little valid depth.

#include <string>

#include "io/sequence.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/pipeline_config.h"

namespace stereoped::app {

class RunHealth {
 public:
  explicit RunHealth(const pipeline::PipelineConfig& config);
  // Call once per processed frame; the first one also rectifies and matches the pair with the
  // cameras exchanged.
  void AddFrame(const pipeline::FrameOutput& out, const io::StereoImages& images,
                const pipeline::FramePipeline& pipeline);
  // The end-of-run warnings.
  void Report() const;

  // Fractions measured (for tests): valid disparity as given and with the images exchanged, on
  // the first frame.
  double first_valid_fraction() const { return first_valid_; }
  double first_swapped_valid_fraction() const { return first_swapped_valid_; }
  bool swap_suspected() const { return swap_suspected_; }

 private:
  pipeline::PipelineConfig config_;
  int frames_ = 0, fallbacks_ = 0;
  double valid_sum_ = 0;
  double first_valid_ = 0, first_swapped_valid_ = 0;
  bool swap_suspected_ = false;
};

}  // namespace stereoped::app
