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

#include "calib/stereo_rig.h"
#include "io/sequence.h"

namespace stereoped::io {

// A folder of pairs, in any of the layouts this program reads:
//  - ETH: image_%08d_0.png / image_%08d_1.png (or .jpg), in the folder or in left/ and right/;
//  - KITTI: image_2/ + image_3/ (colour) or image_0/ + image_1/ (gray), NNNNNN.png or
//    NNNNNN_10.png, with times.txt (seconds, one line per frame) for timestamps and calib.txt
//    beside them (CalibrationHint).
// Frames first <= index <= last (last < 0: no bound). Throws std::invalid_argument naming the
// folder and what it holds when no layout fits or no frame is in the range.
std::unique_ptr<common::FrameSource> OpenSequence(const std::string& dir, int first = 0,
                                                  int last = -1);

// The frames of a list (what FindFrames found), as a source.
std::unique_ptr<common::FrameSource> SourceOfFrames(std::vector<FramePaths> frames,
                                                    std::string describe);

enum class StereoLayout { kSideBySide, kTopBottom };
StereoLayout ParseStereoLayout(const std::string& name);  // "side-by-side" | "top-bottom"

// One video file holding both views; frames first..last (last < 0: to the end). Throws
// std::invalid_argument naming the file: missing, not a video OpenCV reads, or a frame whose
// width (side by side) or height (top and bottom) is odd.
std::unique_ptr<common::FrameSource> OpenStereoVideo(const std::string& path, StereoLayout layout,
                                                     int first = 0, int last = -1);
// Two video files, frame by frame; the shorter one ends the source.
std::unique_ptr<common::FrameSource> OpenVideoPair(const std::string& left,
                                                   const std::string& right, int first = 0,
                                                   int last = -1);
// Live cameras (/dev/videoN): one device with both views in each frame, or two devices. Run
// until stopped (or `last` frames). Throws std::invalid_argument naming the device.
std::unique_ptr<common::FrameSource> OpenStereoCamera(int device, StereoLayout layout,
                                                      int last = -1);
std::unique_ptr<common::FrameSource> OpenCameraPair(int left_device, int right_device,
                                                    int last = -1);

// A ROS 1 bag (io/ros1_bag_reader.h: our own reader, no ROS needed): sensor_msgs/Image (mono8,
// bgr8, rgb8, bgra8, rgba8, 8-bit Bayer) or sensor_msgs/CompressedImage on the two topics, paired
// by header stamp within `tolerance_s`; an image without a partner in time is skipped and named.
// Throws std::invalid_argument naming the file for a missing or unreadable bag, a topic not in
// it, topics without messages, or an image encoding not taken.
std::unique_ptr<common::FrameSource> OpenBag(const std::string& path, const std::string& left_topic,
                                             const std::string& right_topic,
                                             double tolerance_s = 0.005, int first = 0,
                                             int last = -1);
// The rig of a ROS 1 bag's sensor_msgs/CameraInfo pair beside the image topics (the first
// message of each camera_info topic, io/camera_info_rig.h's reading), as `convert --bag` and
// camera drivers write them. Throws std::invalid_argument naming the bag and the topic for a
// missing or empty camera_info topic or a message of another type, the problem for bad values.
calib::StereoRig ReadBagRig(const std::string& path, const std::string& left_topic,
                            const std::string& right_topic);

}  // namespace stereoped::io
