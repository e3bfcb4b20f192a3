#pragma once
// What every stage that handles whole frames shares: a stereo pair, what is known about it, and
// the interface of the things that give pairs one after another. The frame loop (pipeline/) reads
// pairs through FrameSource; io/ implements it for folders, videos, cameras and bags; the ROS node
// and the tests feed their own.

#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace stereoped::common {

struct StereoImages {
  cv::Mat left;  // CV_8UC3 BGR
  cv::Mat right;
};

struct FrameInfo {
  int index = 0;
  std::string name;  // "left/image_00000042_0.png" (ETH), "image_2/000042.png" (KITTI), ...
  std::string left;  // where the left image came from: a path, or "VIDEO#42"
  std::string right;
  double timestamp_s = 0;
  bool source_time = false;  // true: the source's clock; false: the wall clock at reading
  // Set by pipeline::Prefetch: what reading and decoding the pair took on the reader thread (ms).
  double read_ms = -1;
  // The rectified left camera's pose, world_from_camera (4x4, metres), when a pose file gives it
  // (io/pose_file.h, `run --poses`).
  std::optional<cv::Matx44d> world_from_camera;
};

enum class SourceStatus {
  kFrame,  // a pair was read
  kSkip,   // this frame could not be read (why: in the reason); the next may be fine
  kEnd,    // no more frames
};

class FrameSource {
 public:
  virtual ~FrameSource();
  // What it reads, for the log and run.json ("ETH folder DIR, 6 frames", "video FILE, ...").
  virtual std::string Describe() const = 0;
  // The next pair (8-bit BGR) and its info. kSkip fills `reason` naming the file and the problem.
  virtual SourceStatus Next(FrameInfo* frame, StereoImages* images, std::string* reason) = 0;
  // Back to the first frame (--repeat); false for a live source.
  virtual bool Rewind() = 0;
  // Frames it holds, -1 when unknown (live cameras, videos without a frame count).
  virtual int size() const { return -1; }
  // The calibration file that comes with the source (KITTI's calib.txt), empty when none.
  virtual std::string CalibrationHint() const { return ""; }
};

}  // namespace stereoped::common
