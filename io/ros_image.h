#pragma once
// sensor_msgs/Image <-> OpenCV, for the bag source and the ROS node (built only with ROS 1's
// sensor_msgs headers; see io/CMakeLists.txt). No cv_bridge: the five 8-bit encodings cameras
// publish are converted here, and everything else is named as unsupported.

#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>
#include <string>

namespace stereoped::io {

// The image as 8-bit BGR (a copy: the message may go away). mono8, bgr8, rgb8, bgra8, rgba8;
// empty with `why` set for another encoding or a message whose size, step and data disagree.
cv::Mat RosImageToBgr(const sensor_msgs::Image& msg, std::string* why);

// An 8-bit BGR (or gray) image as a bgr8 (mono8) message with `header`.
sensor_msgs::Image BgrToRosImage(const cv::Mat& image, const std_msgs::Header& header);

}  // namespace stereoped::io
