#pragma once
// Camera poses beside a sequence, for tracking in a world frame (`run --poses`):
//  - KITTI odometry: one line per frame, the 12 numbers of the 3x4 matrix world_from_camera
//    (row-major); line i is frame i;
//  - TUM RGB-D: "timestamp tx ty tz qx qy qz qw" per line ('#' comments), world_from_camera; a
//    frame takes the pose whose timestamp is nearest its own, within max_gap_s.
// The format is told by the number of values on the first data line.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/frame_source.h"

namespace stereoped::io {

struct PoseFile {
  std::string path;
  bool timed = false;  // TUM: by timestamp; KITTI: by frame index
  std::vector<double> times;
  std::vector<cv::Matx44d> poses;
  double max_gap_s = 0.02;

  // The pose of a frame, or nothing (beyond the file, or no timestamp near enough).
  std::optional<cv::Matx44d> PoseOf(const common::FrameInfo& frame) const;
};

// Throws std::invalid_argument naming the file and line: unreadable, a line with another count
// of values, a value that is not a finite number, a quaternion of length 0, times not
// increasing, or no pose at all.
PoseFile ReadPoseFile(const std::string& path);

// Attaches each frame's pose from `poses` to FrameInfo::world_from_camera (a frame without one
// gets none: the tracker then works in the ground frame for it).
std::unique_ptr<common::FrameSource> WithPoses(std::unique_ptr<common::FrameSource> inner,
                                               PoseFile poses);

}  // namespace stereoped::io
