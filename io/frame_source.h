#pragma once
// Where stereo pairs come from, behind one interface: a folder (ETH layouts, KITTI layouts), one
// video holding both views (side by side or top and bottom, as UVC stereo cameras record), two
// videos, or live cameras (V4L2 / UVC through cv::VideoCapture). Each frame comes with an index,
// a name (what annotation files call it) and a timestamp: the source's own when it has one
// (KITTI times.txt, a video's position), else the wall clock when the frame was read.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/sequence.h"

namespace stereoped::io {

struct FrameInfo {
  int index = 0;
  std::string name;  // "left/image_00000042_0.png" (ETH), "image_2/000042.png" (KITTI), ...
  std::string left;  // where the left image came from: a path, or "VIDEO#42"
  std::string right;
  double timestamp_s = 0;
  bool source_time = false;  // true: the source's clock; false: the wall clock at reading
  // Set by Prefetch: what reading and decoding the pair took on the reader thread (ms).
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

// A folder of pairs, in any of the layouts this program reads:
//  - ETH: image_%08d_0.png / image_%08d_1.png (or .jpg), in the folder or in left/ and right/;
//  - KITTI: image_2/ + image_3/ (colour) or image_0/ + image_1/ (gray), NNNNNN.png or
//    NNNNNN_10.png, with times.txt (seconds, one line per frame) for timestamps and calib.txt
//    beside them (CalibrationHint).
// Frames first <= index <= last (last < 0: no bound). Throws std::invalid_argument naming the
// folder and what it holds when no layout fits or no frame is in the range.
std::unique_ptr<FrameSource> OpenSequence(const std::string& dir, int first = 0, int last = -1);

// The frames of a list (what FindFrames found), as a source.
std::unique_ptr<FrameSource> SourceOfFrames(std::vector<FramePaths> frames, std::string describe);

enum class StereoLayout { kSideBySide, kTopBottom };
StereoLayout ParseStereoLayout(const std::string& name);  // "side-by-side" | "top-bottom"

// One video file holding both views; frames first..last (last < 0: to the end). Throws
// std::invalid_argument naming the file: missing, not a video OpenCV reads, or a frame whose
// width (side by side) or height (top and bottom) is odd.
std::unique_ptr<FrameSource> OpenStereoVideo(const std::string& path, StereoLayout layout,
                                             int first = 0, int last = -1);
// Two video files, frame by frame; the shorter one ends the source.
std::unique_ptr<FrameSource> OpenVideoPair(const std::string& left, const std::string& right,
                                           int first = 0, int last = -1);
// Live cameras (/dev/videoN): one device with both views in each frame, or two devices. Run
// until stopped (or `last` frames). Throws std::invalid_argument naming the device.
std::unique_ptr<FrameSource> OpenStereoCamera(int device, StereoLayout layout, int last = -1);
std::unique_ptr<FrameSource> OpenCameraPair(int left_device, int right_device, int last = -1);

// A ROS 1 bag (read with rosbag_storage, no ROS master): sensor_msgs/Image (mono8, bgr8, rgb8,
// bgra8, rgba8) or sensor_msgs/CompressedImage on the two topics, paired by header stamp
// within `tolerance_s`; an image without a partner in time is skipped and named. Throws
// std::invalid_argument naming the file for a missing or unreadable bag, a topic not in it, or
// topics without messages; and for every bag when this build has no ROS support
// (BagSupportBuiltIn()).
std::unique_ptr<FrameSource> OpenBag(const std::string& path, const std::string& left_topic,
                                     const std::string& right_topic, double tolerance_s = 0.005,
                                     int first = 0, int last = -1);
bool BagSupportBuiltIn();

}  // namespace stereoped::io
