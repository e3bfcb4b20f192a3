#pragma once
// A thread that runs FramePipeline::ProcessFrontEnd on frames handed to it, in order, while the
// caller's thread runs the back-end of an earlier frame (FrameLoopOptions::overlap_front_end).

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "common/stereo_frame.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/timing.h"

namespace stereoped::pipeline {

// One frame's front-end work. The caller fills `images` and owns the job; from Submit to Wait
// it belongs to the worker.
struct FrontEndJob {
  common::StereoImages images;
  FrameOutput out;  // the front-end's part of it; its buffers serve the job's next frame
  TimingRecorder timing{FramePipeline::FrontEndStageNames()};  // one row: this frame's
  std::exception_ptr error;  // what ProcessFrontEnd threw; null when it did not
};

class FrontEndWorker {
 public:
  // Starts the thread. `pipeline` must outlive the worker, and while it runs only its back-end
  // (ProcessBackEnd) may be called from another thread.
  explicit FrontEndWorker(FramePipeline* pipeline);
  // Cancel(), then joins the thread.
  ~FrontEndWorker();
  FrontEndWorker(const FrontEndWorker&) = delete;
  FrontEndWorker& operator=(const FrontEndWorker&) = delete;

  // Queues `job` behind the jobs submitted before it.
  void Submit(FrontEndJob* job);
  // Blocks until `job` (submitted) is done; it is the caller's again.
  void Wait(const FrontEndJob* job);
  // Drops the jobs not started and waits for the one in progress: every job is the caller's
  // again (done or not).
  void Cancel();

 private:
  void Work();

  FramePipeline* const pipeline_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<FrontEndJob*> pending_;      // guarded by mutex_: submitted, not started
  const FrontEndJob* running_ = nullptr;  // guarded by mutex_
  bool quit_ = false;                     // guarded by mutex_
  std::thread thread_;
};

}  // namespace stereoped::pipeline
