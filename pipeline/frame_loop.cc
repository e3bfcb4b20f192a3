#include "pipeline/frame_loop.h"

#include <stdexcept>

namespace stereoped::pipeline {

void ThrowOnSkip(const io::FrameInfo& /*frame*/, const std::string& reason) {
  throw std::invalid_argument(reason);
}

void AdoptFirstFrameSize(calib::StereoRig* rig, const cv::Size& size,
                         const std::string& left_path) {
  calib::CheckImageSize(*rig, size, left_path);
  if (rig->image_size.empty()) rig->image_size = size;
}

std::string FrameSizeMismatch(const calib::StereoRig& rig, const cv::Size& size,
                              const std::string& left_path) {
  if (size == rig.image_size) return "";
  return left_path + ": image is " + std::to_string(size.width) + "x" +
         std::to_string(size.height) + ", the sequence is " + std::to_string(rig.image_size.width) +
         "x" + std::to_string(rig.image_size.height);
}

std::string ProcessingFailed(const std::string& left_path, const std::exception& e) {
  return left_path + ": processing failed: " + e.what();
}

FrameLoop::FrameLoop(const PipelineConfig& config, calib::StereoRig rig,
                     std::optional<detector::TemplateBank> bank, std::string verifier_weights)
    : config_(config),
      rig_(std::move(rig)),
      bank_(std::move(bank)),
      verifier_weights_(std::move(verifier_weights)) {
  config_.Check();
}

FrameLoopResult FrameLoop::Run(const std::vector<io::FramePaths>& frames, TimingRecorder* timing,
                               const OnFrame& on_frame, const OnSkip& on_skip) {
  const std::unique_ptr<io::FrameSource> source = io::SourceOfFrames(frames, "frame list");
  return Run(*source, timing, on_frame, on_skip);
}

FrameLoopResult FrameLoop::Run(io::FrameSource& source, TimingRecorder* timing,
                               const OnFrame& on_frame, const OnSkip& on_skip,
                               const std::atomic<bool>* stop, const OnStart& on_start,
                               const OnTimed& on_timed) {
  FrameLoopResult result;
  const bool time_read = timing != nullptr && timing->HasStage("read");
  auto skip = [&](const io::FrameInfo& frame, const std::string& reason) {
    if (timing) timing->AbortFrame();
    ++result.skipped;
    if (on_skip) on_skip(frame, reason);
  };
  for (;;) {
    if (stop != nullptr && stop->load()) {
      result.interrupted = true;
      break;
    }
    if (timing) timing->BeginFrame("");
    io::FrameInfo frame;
    io::StereoImages images;
    std::string reason;
    io::SourceStatus status;
    {
      ScopedStageTimer t(time_read ? timing : nullptr, "read");
      status = source.Next(&frame, &images, &reason);
    }
    if (status == io::SourceStatus::kEnd) {
      if (timing) timing->AbortFrame();
      break;
    }
    if (timing) timing->SetFrameName(frame.name, frame.timestamp_s);
    if (status == io::SourceStatus::kSkip) {
      skip(frame, reason);
      continue;
    }
    if (!pipeline_) {
      AdoptFirstFrameSize(&rig_, images.left.size(), frame.left);
      pipeline_ = std::make_unique<FramePipeline>(config_, rig_, bank_, verifier_weights_);
      if (on_start) on_start(*pipeline_, rig_);
    } else if (std::string why = FrameSizeMismatch(rig_, images.left.size(), frame.left);
               !why.empty()) {
      skip(frame, why);
      continue;
    }
    const FrameOutput* out = nullptr;
    try {
      out = &pipeline_->Process(images, timing);
    } catch (const std::exception& e) {
      skip(frame, ProcessingFailed(frame.left, e));
      continue;
    }
    on_frame(frame, images, *out);
    if (timing) timing->EndFrame();
    ++result.processed;
    if (on_timed) on_timed();
  }
  return result;
}

}  // namespace stereoped::pipeline
