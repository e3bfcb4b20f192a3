#include "io/ros_image.h"

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stereoped::io {

cv::Mat RosImageToBgr(const sensor_msgs::Image& msg, std::string* why) {
  const std::string& e = msg.encoding;
  const int channels = e == "mono8"                     ? 1
                       : (e == "bgr8" || e == "rgb8")   ? 3
                       : (e == "bgra8" || e == "rgba8") ? 4
                                                        : 0;
  if (channels == 0) {
    *why = "encoding " + e + " (this reader takes mono8, bgr8, rgb8, bgra8, rgba8)";
    return {};
  }
  const size_t row_bytes = static_cast<size_t>(msg.width) * channels;
  if (msg.width == 0 || msg.height == 0 || msg.step < row_bytes ||
      msg.data.size() < static_cast<size_t>(msg.step) * msg.height) {
    *why = "image " + std::to_string(msg.width) + "x" + std::to_string(msg.height) + " with step " +
           std::to_string(msg.step) + " does not fit its " + std::to_string(msg.data.size()) +
           " data bytes";
    return {};
  }
  const cv::Mat view(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_8UC(channels),
                     const_cast<uint8_t*>(msg.data.data()), msg.step);
  cv::Mat bgr;
  if (e == "mono8") cv::cvtColor(view, bgr, cv::COLOR_GRAY2BGR);
  if (e == "bgr8") bgr = view.clone();
  if (e == "rgb8") cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  if (e == "bgra8") cv::cvtColor(view, bgr, cv::COLOR_BGRA2BGR);
  if (e == "rgba8") cv::cvtColor(view, bgr, cv::COLOR_RGBA2BGR);
  return bgr;
}

sensor_msgs::Image BgrToRosImage(const cv::Mat& image, const std_msgs::Header& header) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("BgrToRosImage: an 8-bit gray or BGR image is needed");
  }
  sensor_msgs::Image msg;
  msg.header = header;
  msg.height = static_cast<uint32_t>(image.rows);
  msg.width = static_cast<uint32_t>(image.cols);
  msg.encoding = image.channels() == 1 ? "mono8" : "bgr8";
  msg.is_bigendian = 0;
  msg.step = static_cast<uint32_t>(image.cols * image.channels());
  msg.data.resize(static_cast<size_t>(msg.step) * msg.height);
  for (int y = 0; y < image.rows; ++y) {
    std::memcpy(&msg.data[static_cast<size_t>(y) * msg.step], image.ptr(y), msg.step);
  }
  return msg;
}

}  // namespace stereoped::io
