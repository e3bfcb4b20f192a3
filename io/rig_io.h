#pragma once
// Calibration file readers and writers, all into calib::StereoRig. Every reader checks the rig
// (CheckRig) and throws std::invalid_argument naming the file and the problem.

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "calib/stereo_rig.h"

namespace stereoped::io {

// ETH/doppia protobuf text: left_camera / right_camera { internal_parameters { k11..k33 }
// radial_distortion { k1 k2 } pose { rotation { r11..r33 } translation { t1 t2 t3 } } }, where the
// right camera's pose is x_right = R x_left + t (metres). The image size is not in the file.
calib::StereoRig ReadEthProtoRig(const std::string& path);

// ETH `cam1.cal` / `cam2.cal` text pair: K (9 numbers, row-major), distortion (4: k1 k2 p1 p2),
// then optionally R (9) and t (3) of the camera, as x_cam = R x_world + t (cam1's is identity on
// the ETH sequences; cam2.cal must have them). The image size is not in the files.
calib::StereoRig ReadEthCalRig(const std::string& cam1_path, const std::string& cam2_path);

// OpenCV FileStorage YAML as written by OpenCvYamlRigText / `stereoped calibrate` (or by OpenCV):
// image_width, image_height, K1, D1, K2, D2, R, T (x_right = R x_left + T, metres). Read with
// yaml-cpp, never with cv::FileStorage (which hangs on some corrupt input).
calib::StereoRig ReadOpenCvYamlRig(const std::string& path);

// Keys appended to a rig file after the rig (readers ignore them), in this order.
struct RigFileExtras {
  std::string comment;
  std::vector<std::pair<std::string, cv::Mat>> matrices;  // as !!opencv-matrix, doubles
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> strings;
};

// The YAML text of `rig` in the format ReadOpenCvYamlRig reads, written with yaml-cpp in
// OpenCV's layout (%YAML:1.0, !!opencv-matrix), so cv::FileStorage reads it too.
std::string OpenCvYamlRigText(const calib::StereoRig& rig, const RigFileExtras& extras = {});

// KITTI's calib.txt (object, tracking, raw and stereo benchmarks): lines "P0: 12 numbers" ..
// "P3:", the rectified 3x4 projections of the gray (P0 left, P1 right) and colour (P2, P3)
// cameras. The pair is already rectified, so K comes from P, D = 0, R = I and
// t = (-(Px - Px') / f, 0, 0) with Px = P(0, 3). The image size is not in the file.
enum class KittiCameraPair { kGray, kColor };
calib::StereoRig ReadKittiCalibRig(const std::string& path, KittiCameraPair pair);
// Whether `text` is a KITTI calib.txt (has P0:/P1:/P2: lines).
bool LooksLikeKittiCalib(const std::string& text);

// Chooses the reader by the file: *.yaml|*.yml|*.xml -> OpenCV YAML; cam1.cal (cam2.cal beside it)
// or a folder holding both -> ETH .cal; anything with a `left_camera {` block -> ETH proto text;
// P0:..P3: lines -> KITTI calib.txt, the colour pair (P2/P3) when present, else the gray one.
calib::StereoRig ReadStereoRig(const std::string& path);

}  // namespace stereoped::io
