#pragma once
// The ROS 2 messages a stereo recording holds, decoded from their CDR bytes (io/cdr_reader.h) as
// Humble and Jazzy lay them out: sensor_msgs/msg/Image, CompressedImage and CameraInfo, and
// std_msgs/msg/String; and the first three as a ROS 1 bag holds them. The bytes are untrusted: a
// message that does not hold what it says throws CdrError (a skipped frame for the caller), an
// image whose step or size does not fit its data std::invalid_argument, before anything is copied.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "io/cdr_reader.h"
#include "io/ros_stereo_output.h"

namespace stereoped::io {

struct Ros2Header {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::string frame_id;
  double stamp_s() const { return sec + nanosec * 1e-9; }
};

// A view of a sensor_msgs/msg/Image: `data` points into the message's bytes.
struct Ros2Image {
  Ros2Header header;
  uint32_t height = 0, width = 0;
  std::string encoding;
  uint8_t is_bigendian = 0;
  uint32_t step = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

struct Ros2CompressedImage {
  Ros2Header header;
  std::string format;  // "jpeg", "png", or image_transport's "bgr8; jpeg compressed bgr8"
  const uint8_t* data = nullptr;
  size_t size = 0;
};

struct Ros2CameraInfo {
  Ros2Header header;
  CameraInfo info;  // width, height, distortion_model, D, K, R, P
};

// Each throws CdrError naming the field and the byte where the message stops fitting.
Ros2Image ParseRos2Image(const uint8_t* data, size_t size);
Ros2CompressedImage ParseRos2CompressedImage(const uint8_t* data, size_t size);
Ros2CameraInfo ParseRos2CameraInfo(const uint8_t* data, size_t size);
std::string ParseRos2String(const uint8_t* data, size_t size);  // std_msgs/msg/String

// The same three messages as a ROS 1 bag stores them (ROS 1's serialization, CdrReader::Ros1):
// the fields are ROS 2's but for the header's leading seq, so they decode into the same views,
// and the same checks and conversions apply. The same errors (CdrError).
Ros2Image ParseRos1Image(const uint8_t* data, size_t size);
Ros2CompressedImage ParseRos1CompressedImage(const uint8_t* data, size_t size);
Ros2CameraInfo ParseRos1CameraInfo(const uint8_t* data, size_t size);

// The largest image side taken (pixels): beyond a 32K sensor, a size field is corrupt.
inline constexpr uint32_t kMaxRos2ImageSide = 32768;

// The image as 8-bit BGR (a copy). Encodings mono8, bgr8, rgb8, bgra8, rgba8 and bayer_rggb8,
// bayer_bggr8, bayer_gbrg8, bayer_grbg8 (demosaiced as cv_bridge does). Throws
// UnsupportedEncoding for another encoding (16-bit ones included: this detector reads 8-bit
// images only), std::invalid_argument for a size, step or data length that do not fit.
cv::Mat Ros2ImageToBgr(const Ros2Image& image);
// The compressed image (PNG or JPEG) decoded to 8-bit BGR; std::invalid_argument when it is not.
cv::Mat Ros2CompressedImageToBgr(const Ros2CompressedImage& image);

// An image encoding this reader does not take: every image of the topic would be skipped, so the
// caller stops with an error instead of skipping them one by one.
class UnsupportedEncoding : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace stereoped::io
