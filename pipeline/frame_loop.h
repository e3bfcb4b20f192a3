#pragma once
// The one frame-loop driver (run, compare, bank training and the tests use it): reads each
// frame's pair, builds the pipeline on the first readable frame (the rig learns its image size
// from it when the file lacks one), checks every later frame's size, processes it and hands the
// output to the caller. A frame whose images cannot be read, whose size differs or whose
// processing throws is skipped and reported to the caller; the loop stops early when asked.

#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/stereo_rig.h"
#include "common/stereo_frame.h"
#include "detector/template_bank.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/timing.h"

namespace stereoped::pipeline {

struct FrameLoopOptions {
  // Each frame's front-end (FramePipeline::ProcessFrontEnd: rectification to ROIs) runs on a
  // worker thread while the caller's thread runs the back-end and on_frame of the frame before
  // and reads the one after (`run --threads 2`): two frames in flight, each with its own
  // buffers. The callbacks come on the caller's thread, with the same outputs in the same order
  // as without; on_frame then runs beside the next frame's front-end, so it may use only the
  // const side of pipeline(). One difference: when the stop flag or an error ends a run, the
  // frame read after the last one delivered has been read and its front-end run (an estimated
  // ground plane's track has seen it), then it is dropped.
  bool overlap_front_end = false;
};

struct FrameLoopResult {
  int processed = 0;
  int skipped = 0;
  bool interrupted = false;  // stopped by the stop flag before the source ended
};

// An OnSkip for callers that must see every frame (evaluation, training): throws
// std::invalid_argument with the reason (it names the file and the problem).
void ThrowOnSkip(const common::FrameInfo& frame, const std::string& reason);

// The frame-size rule of the loop, for drivers of FramePipeline that read frames themselves
// (reports::RunDetectorVariants): the first frame must fit the rig (calib::CheckImageSize
// throws otherwise), and gives a rig without a size its size; a later frame of another size
// than the rig's gets the reason it is skipped, naming `left_path`; "" when it fits.
void AdoptFirstFrameSize(calib::StereoRig* rig, const cv::Size& size, const std::string& left_path);
std::string FrameSizeMismatch(const calib::StereoRig& rig, const cv::Size& size,
                              const std::string& left_path);
// Why a frame whose processing threw is skipped, naming `left_path`.
std::string ProcessingFailed(const std::string& left_path, const std::exception& e);

class FrameLoop {
 public:
  using OnFrame = std::function<void(const common::FrameInfo&, const common::StereoImages&,
                                     const FrameOutput&)>;
  using OnSkip = std::function<void(const common::FrameInfo&, const std::string& reason)>;
  // Called once, when the pipeline has been built on the first readable frame.
  using OnStart = std::function<void(const FramePipeline&, const calib::StereoRig&)>;
  // Called after a processed frame's timing row is complete.
  using OnTimed = std::function<void()>;

  // Nothing is read until Run. See FramePipeline for the bank and the weights.
  FrameLoop(const PipelineConfig& config, calib::StereoRig rig,
            std::optional<detector::TemplateBank> bank, std::string verifier_weights = "",
            FrameLoopOptions options = {});
  ~FrameLoop();
  // Movable (the pipeline and the worker stay where they are), not assignable: an assignment
  // would free the old pipeline before stopping the old worker.
  FrameLoop(FrameLoop&&) noexcept;
  FrameLoop& operator=(FrameLoop&&) = delete;

  // Processes `frames` in order. The recorder (may be null) gets a row per processed frame, with
  // the decoding as "read" when it has that stage; on_frame runs inside the row (its "write" time
  // counts when the caller times it). Throws std::invalid_argument when the first readable frame
  // does not fit the rig (nothing can work) and what FramePipeline's constructor throws.
  FrameLoopResult Run(common::FrameSource& source, TimingRecorder* timing, const OnFrame& on_frame,
                      const OnSkip& on_skip = nullptr, const std::atomic<bool>* stop = nullptr,
                      const OnStart& on_start = nullptr, const OnTimed& on_timed = nullptr);

  // Null before the first frame.
  FramePipeline* pipeline() { return pipeline_.get(); }
  const calib::StereoRig& rig() const { return rig_; }

 private:
  // The frame by frame loop, and the overlapped one (FrameLoopOptions::overlap_front_end).
  FrameLoopResult RunInTurn(common::FrameSource& source, TimingRecorder* timing,
                            const OnFrame& on_frame, const OnSkip& on_skip,
                            const std::atomic<bool>* stop, const OnStart& on_start,
                            const OnTimed& on_timed);
  FrameLoopResult RunOverlapped(common::FrameSource& source, TimingRecorder* timing,
                                const OnFrame& on_frame, const OnSkip& on_skip,
                                const std::atomic<bool>* stop, const OnStart& on_start,
                                const OnTimed& on_timed);
  // Decides on a frame just read: builds the pipeline on the first readable frame (on_start
  // runs then). Returns why the frame is skipped, or nullopt when it is to be processed.
  std::optional<std::string> Admit(common::SourceStatus status, const common::FrameInfo& frame,
                                   const common::StereoImages& images, std::string reason,
                                   const OnStart& on_start);

  PipelineConfig config_;
  FrameLoopOptions options_;
  calib::StereoRig rig_;
  std::optional<detector::TemplateBank> bank_;
  std::string verifier_weights_;
  std::unique_ptr<FramePipeline> pipeline_;
  // The overlapped loop's two frames in flight and its worker, kept from run to run (--repeat).
  // After pipeline_: the worker stops before the pipeline goes.
  struct Overlap;
  std::unique_ptr<Overlap> overlap_;
};

}  // namespace stereoped::pipeline
