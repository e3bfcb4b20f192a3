#include "pipeline/prefetching_source.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace stereoped::pipeline {
namespace {

struct Item {
  common::SourceStatus status = common::SourceStatus::kEnd;
  common::FrameInfo frame;
  common::StereoImages images;
  std::string reason;
  std::exception_ptr error;
};

class PrefetchingSource final : public common::FrameSource {
 public:
  PrefetchingSource(std::unique_ptr<common::FrameSource> inner, int depth)
      : inner_(std::move(inner)),
        depth_(static_cast<size_t>(depth)),
        describe_(inner_->Describe()),
        size_(inner_->size()),
        calibration_hint_(inner_->CalibrationHint()) {
    Start();
  }
  ~PrefetchingSource() override { Stop(); }
  PrefetchingSource(const PrefetchingSource&) = delete;
  PrefetchingSource& operator=(const PrefetchingSource&) = delete;

  std::string Describe() const override { return describe_; }
  int size() const override { return size_; }
  std::string CalibrationHint() const override { return calibration_hint_; }

  common::SourceStatus Next(common::FrameInfo* frame, common::StereoImages* images,
                            std::string* reason) override {
    Item item;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || worker_done_; });
      // After the end (or an error) the worker has stopped: an empty queue stays empty.
      if (queue_.empty()) return common::SourceStatus::kEnd;
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    if (item.error) std::rethrow_exception(item.error);
    *frame = std::move(item.frame);
    *images = std::move(item.images);
    *reason = std::move(item.reason);
    return item.status;
  }

  bool Rewind() override {
    Stop();
    queue_.clear();
    const bool rewound = inner_->Rewind();
    Start();
    return rewound;
  }

 private:
  void Start() {
    quit_ = false;
    worker_done_ = false;
    worker_ = std::thread([this] { Work(); });
  }

  void Stop() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    changed_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  void Work() {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return quit_ || queue_.size() < depth_; });
        if (quit_) break;
      }
      Item item;
      const auto start = std::chrono::steady_clock::now();
      try {
        item.status = inner_->Next(&item.frame, &item.images, &item.reason);
      } catch (...) {
        item.error = std::current_exception();
      }
      item.frame.read_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      const bool last = item.error != nullptr || item.status == common::SourceStatus::kEnd;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back(std::move(item));
        if (last) worker_done_ = true;
      }
      changed_.notify_all();
      if (last) return;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    worker_done_ = true;
  }

  std::unique_ptr<common::FrameSource> inner_;
  const size_t depth_;
  const std::string describe_;
  const int size_;
  const std::string calibration_hint_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Item> queue_;    // guarded by mutex_
  bool quit_ = false;         // guarded by mutex_
  bool worker_done_ = false;  // guarded by mutex_: the worker pushes nothing more
  std::thread worker_;
};

}  // namespace

std::unique_ptr<common::FrameSource> Prefetch(std::unique_ptr<common::FrameSource> inner,
                                              int depth) {
  if (!inner) throw std::invalid_argument("Prefetch: no source");
  if (depth < 1)
    throw std::invalid_argument("Prefetch: depth must be >= 1, got " + std::to_string(depth));
  return std::make_unique<PrefetchingSource>(std::move(inner), depth);
}

}  // namespace stereoped::pipeline
