#include "pipeline/frame_loop.h"

#include <array>
#include <chrono>
#include <deque>
#include <exception>
#include <optional>
#include <stdexcept>
#include <vector>

#include "pipeline/front_end_worker.h"

namespace stereoped::pipeline {

void ThrowOnSkip(const common::FrameInfo& /*frame*/, const std::string& reason) {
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

namespace {

FrameTime TimeOf(const common::FrameInfo& frame) {
  return {frame.timestamp_s, frame.source_time, frame.world_from_camera};
}

// The caller's side of a loop: its callbacks, its timing rows and the counts.
struct Delivery {
  TimingRecorder* timing;
  const FrameLoop::OnFrame& on_frame;
  const FrameLoop::OnSkip& on_skip;
  const FrameLoop::OnTimed& on_timed;
  FrameLoopResult result;

  // The frame's row must have been begun.
  void Skip(const common::FrameInfo& frame, const std::string& reason) {
    if (timing) timing->AbortFrame();
    ++result.skipped;
    if (on_skip) on_skip(frame, reason);
  }
  void Deliver(const common::FrameInfo& frame, const common::StereoImages& images,
               const FrameOutput& out) {
    on_frame(frame, images, out);
    if (timing) timing->EndFrame();
    ++result.processed;
    if (on_timed) on_timed();
  }
};

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

struct FrameLoop::Overlap {
  // A frame read and not yet handed to the caller: a skip to report, or a job at the worker.
  struct InFlight {
    common::FrameInfo frame;
    double read_ms = 0;
    std::optional<std::string> skip;
    FrontEndJob job;
  };
  std::array<InFlight, 2> slots;
  std::unique_ptr<FrontEndWorker> worker;  // once the pipeline exists; stops before the slots go
};

FrameLoop::FrameLoop(const PipelineConfig& config, calib::StereoRig rig,
                     std::optional<detector::TemplateBank> bank, std::string verifier_weights,
                     FrameLoopOptions options)
    : config_(config),
      options_(options),
      rig_(std::move(rig)),
      bank_(std::move(bank)),
      verifier_weights_(std::move(verifier_weights)) {
  config_.Check();
}

FrameLoop::~FrameLoop() = default;
FrameLoop::FrameLoop(FrameLoop&&) noexcept = default;

FrameLoopResult FrameLoop::Run(common::FrameSource& source, TimingRecorder* timing,
                               const OnFrame& on_frame, const OnSkip& on_skip,
                               const std::atomic<bool>* stop, const OnStart& on_start,
                               const OnTimed& on_timed) {
  return options_.overlap_front_end
             ? RunOverlapped(source, timing, on_frame, on_skip, stop, on_start, on_timed)
             : RunInTurn(source, timing, on_frame, on_skip, stop, on_start, on_timed);
}

std::optional<std::string> FrameLoop::Admit(common::SourceStatus status,
                                            const common::FrameInfo& frame,
                                            const common::StereoImages& images, std::string reason,
                                            const OnStart& on_start) {
  if (status == common::SourceStatus::kSkip) return reason;
  if (!pipeline_) {
    AdoptFirstFrameSize(&rig_, images.left.size(), frame.left);
    pipeline_ = std::make_unique<FramePipeline>(config_, rig_, bank_, verifier_weights_);
    if (on_start) on_start(*pipeline_, rig_);
    return std::nullopt;
  }
  std::string why = FrameSizeMismatch(rig_, images.left.size(), frame.left);
  if (why.empty()) return std::nullopt;
  return why;
}

FrameLoopResult FrameLoop::RunInTurn(common::FrameSource& source, TimingRecorder* timing,
                                     const OnFrame& on_frame, const OnSkip& on_skip,
                                     const std::atomic<bool>* stop, const OnStart& on_start,
                                     const OnTimed& on_timed) {
  Delivery d{timing, on_frame, on_skip, on_timed, {}};
  const bool time_read = timing != nullptr && timing->HasStage("read");
  for (;;) {
    if (stop != nullptr && stop->load()) {
      d.result.interrupted = true;
      break;
    }
    common::FrameInfo frame;
    common::StereoImages images;
    std::string reason;
    const auto start = std::chrono::steady_clock::now();
    const common::SourceStatus status = source.Next(&frame, &images, &reason);
    if (status == common::SourceStatus::kEnd) break;
    if (timing) {
      timing->BeginFrame(frame.name, frame.timestamp_s);
      if (time_read) timing->Add("read", MsSince(start));
    }
    if (const std::optional<std::string> why =
            Admit(status, frame, images, std::move(reason), on_start)) {
      d.Skip(frame, *why);
      continue;
    }
    const FrameOutput* out = nullptr;
    try {
      out = &pipeline_->Process(images, timing, TimeOf(frame));
    } catch (const std::exception& e) {
      d.Skip(frame, ProcessingFailed(frame.left, e));
      continue;
    }
    d.Deliver(frame, images, *out);
  }
  return d.result;
}

FrameLoopResult FrameLoop::RunOverlapped(common::FrameSource& source, TimingRecorder* timing,
                                         const OnFrame& on_frame, const OnSkip& on_skip,
                                         const std::atomic<bool>* stop, const OnStart& on_start,
                                         const OnTimed& on_timed) {
  Delivery d{timing, on_frame, on_skip, on_timed, {}};
  const bool time_read = timing != nullptr && timing->HasStage("read");
  const std::vector<std::string> front_stages = FramePipeline::FrontEndStageNames();
  using InFlight = Overlap::InFlight;
  if (!overlap_) overlap_ = std::make_unique<Overlap>();
  // However this run ends, the frames not delivered are dropped: the slots serve the next run.
  struct CancelOnExit {
    Overlap* overlap;
    ~CancelOnExit() {
      if (overlap->worker) overlap->worker->Cancel();
    }
  } cancel_on_exit{overlap_.get()};
  std::vector<InFlight*> free_slots;
  for (InFlight& slot : overlap_->slots) free_slots.push_back(&slot);
  std::deque<InFlight*> in_flight;  // oldest first
  // An error of the source's comes after the frames read before it, as frame by frame.
  std::exception_ptr read_error;
  bool reading = true;
  for (;;) {
    if (stop != nullptr && stop->load()) {
      d.result.interrupted = true;
      break;
    }
    // Until a frame has built the pipeline (and run on_start), no reading ahead of the skips.
    while (reading && !free_slots.empty() && (pipeline_ || in_flight.empty())) {
      InFlight* f = free_slots.back();
      f->frame = {};
      std::string reason;
      common::SourceStatus status = common::SourceStatus::kEnd;
      const auto start = std::chrono::steady_clock::now();
      try {
        status = source.Next(&f->frame, &f->job.images, &reason);
      } catch (...) {
        read_error = std::current_exception();
      }
      f->read_ms = MsSince(start);
      if (status == common::SourceStatus::kEnd) {
        reading = false;
        break;
      }
      f->skip = Admit(status, f->frame, f->job.images, std::move(reason), on_start);
      free_slots.pop_back();
      in_flight.push_back(f);
      if (f->skip) continue;
      if (!overlap_->worker) {
        overlap_->worker = std::make_unique<FrontEndWorker>(pipeline_.get());
        for (InFlight& slot : overlap_->slots) pipeline_->PrepareOutput(&slot.job.out);
      }
      overlap_->worker->Submit(&f->job);
    }
    if (in_flight.empty()) break;
    InFlight* f = in_flight.front();
    in_flight.pop_front();
    free_slots.push_back(f);  // read into again once this frame is delivered
    if (timing) timing->BeginFrame(f->frame.name, f->frame.timestamp_s);
    if (f->skip) {
      d.Skip(f->frame, *f->skip);
      continue;
    }
    overlap_->worker->Wait(&f->job);
    const FrameOutput* out = nullptr;
    try {
      if (f->job.error) std::rethrow_exception(f->job.error);
      if (timing) {
        if (time_read) timing->Add("read", f->read_ms);
        const std::vector<double> front_ms = f->job.timing.LastFrameMs();
        for (size_t s = 0; s < front_stages.size(); ++s) timing->Add(front_stages[s], front_ms[s]);
      }
      out =
          &pipeline_->ProcessBackEnd(nullptr, f->job.images, timing, &f->job.out, TimeOf(f->frame));
    } catch (const std::exception& e) {
      d.Skip(f->frame, ProcessingFailed(f->frame.left, e));
      continue;
    }
    d.Deliver(f->frame, f->job.images, *out);
  }
  if (read_error && !d.result.interrupted) std::rethrow_exception(read_error);
  return d.result;
}

}  // namespace stereoped::pipeline
