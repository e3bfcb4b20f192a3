// libFuzzer target: one ROS 1 message's bytes (as a ROS 1 bag stores them) through every ROS 1
// message parser `run --bag` uses (io/ros2_image_msgs.h: sensor_msgs/Image to BGR with its size
// checks, CompressedImage, CameraInfo and the rig made of a pair of them). The seeds are small
// messages in ROS 1's serialization; tests/io/bag_source_test.cc checks the parsers against
// roscpp's own serialization.
#include "io/camera_info_rig.h"
#include "io/ros2_image_msgs.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace io = stereoped::io;
  using stereoped::fuzz::ExpectParsedOrRejected;
  ExpectParsedOrRejected([&] { io::Ros2ImageToBgr(io::ParseRos1Image(data, size)); });
  ExpectParsedOrRejected(
      [&] { io::Ros2CompressedImageToBgr(io::ParseRos1CompressedImage(data, size)); });
  ExpectParsedOrRejected([&] {
    const io::Ros2CameraInfo info = io::ParseRos1CameraInfo(data, size);
    io::StereoCameraInfo pair{info.info, info.info};
    pair.right.P(0, 3) = -pair.right.P(0, 0) * 0.1;  // a right camera 10 cm to the right
    io::RigOfStereoCameraInfo(pair, "fuzz");
  });
  return 0;
}
