#include "io/ros2_image_msgs.h"

#include <algorithm>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "io/image_codec.h"

namespace stereoped::io {
namespace {

Ros2Header ReadHeader(CdrReader* r) {
  Ros2Header h;
  h.sec = r->I32("header.stamp.sec");
  h.nanosec = r->U32("header.stamp.nanosec");
  h.frame_id = r->String("header.frame_id");
  return h;
}

// ROS 1's std_msgs/Header: a sequence number first, the seconds unsigned.
Ros2Header ReadRos1Header(CdrReader* r) {
  r->U32("header.seq");
  Ros2Header h;
  const uint32_t sec = r->U32("header.stamp.secs");
  h.sec = static_cast<int32_t>(std::min<uint32_t>(sec, INT32_MAX));
  h.nanosec = r->U32("header.stamp.nsecs");
  h.frame_id = r->String("header.frame_id");
  return h;
}

// Every field after the header: ROS 1 and ROS 2 agree on them.
Ros2Image ReadImage(CdrReader* r, const Ros2Header& header) {
  Ros2Image m;
  m.header = header;
  m.height = r->U32("height");
  m.width = r->U32("width");
  m.encoding = r->String("encoding");
  m.is_bigendian = r->U8("is_bigendian");
  m.step = r->U32("step");
  m.size = r->SequenceCount("data", 1);
  m.data = r->Bytes(m.size, "data");
  return m;
}

Ros2CompressedImage ReadCompressedImage(CdrReader* r, const Ros2Header& header) {
  Ros2CompressedImage m;
  m.header = header;
  m.format = r->String("format");
  m.size = r->SequenceCount("data", 1);
  m.data = r->Bytes(m.size, "data");
  return m;
}

Ros2CameraInfo ReadCameraInfo(CdrReader* r, const Ros2Header& header) {
  Ros2CameraInfo m;
  m.header = header;
  const uint32_t height = r->U32("height");
  const uint32_t width = r->U32("width");
  if (height > kMaxRos2ImageSide || width > kMaxRos2ImageSide) {
    throw CdrError("camera_info " + std::to_string(width) + "x" + std::to_string(height) +
                   ", more than " + std::to_string(kMaxRos2ImageSide) + " px a side");
  }
  m.info.height = static_cast<int>(height);
  m.info.width = static_cast<int>(width);
  m.info.distortion_model = r->String("distortion_model");
  const uint32_t n = r->SequenceCount("d", 8);
  m.info.D.resize(n);
  for (uint32_t i = 0; i < n; ++i) m.info.D[i] = r->F64("d");
  for (int i = 0; i < 9; ++i) m.info.K.val[i] = r->F64("k");
  for (int i = 0; i < 9; ++i) m.info.R.val[i] = r->F64("r");
  for (int i = 0; i < 12; ++i) m.info.P.val[i] = r->F64("p");
  // binning_x, binning_y and roi follow; a rig needs none of them.
  return m;
}

// OpenCV's demosaicing code for an 8-bit Bayer encoding, -1 for another. OpenCV names a pattern
// by its second row's second and third pixels: ROS's rggb is OpenCV's BG (as cv_bridge maps them).
int BayerToBgr(const std::string& encoding) {
  if (encoding == "bayer_rggb8") return cv::COLOR_BayerBG2BGR;
  if (encoding == "bayer_bggr8") return cv::COLOR_BayerRG2BGR;
  if (encoding == "bayer_gbrg8") return cv::COLOR_BayerGR2BGR;
  if (encoding == "bayer_grbg8") return cv::COLOR_BayerGB2BGR;
  return -1;
}

// The pixel bytes of an encoding this reader takes, 0 for another.
int BytesPerPixel(const std::string& encoding) {
  if (encoding == "mono8" || BayerToBgr(encoding) >= 0) return 1;
  if (encoding == "bgr8" || encoding == "rgb8") return 3;
  if (encoding == "bgra8" || encoding == "rgba8") return 4;
  return 0;
}

}  // namespace

Ros2Image ParseRos2Image(const uint8_t* data, size_t size) {
  CdrReader r(data, size);
  return ReadImage(&r, ReadHeader(&r));
}

Ros2CompressedImage ParseRos2CompressedImage(const uint8_t* data, size_t size) {
  CdrReader r(data, size);
  return ReadCompressedImage(&r, ReadHeader(&r));
}

Ros2CameraInfo ParseRos2CameraInfo(const uint8_t* data, size_t size) {
  CdrReader r(data, size);
  return ReadCameraInfo(&r, ReadHeader(&r));
}

Ros2Image ParseRos1Image(const uint8_t* data, size_t size) {
  CdrReader r = CdrReader::Ros1(data, size);
  return ReadImage(&r, ReadRos1Header(&r));
}

Ros2CompressedImage ParseRos1CompressedImage(const uint8_t* data, size_t size) {
  CdrReader r = CdrReader::Ros1(data, size);
  return ReadCompressedImage(&r, ReadRos1Header(&r));
}

Ros2CameraInfo ParseRos1CameraInfo(const uint8_t* data, size_t size) {
  CdrReader r = CdrReader::Ros1(data, size);
  return ReadCameraInfo(&r, ReadRos1Header(&r));
}

std::string ParseRos2String(const uint8_t* data, size_t size) {
  CdrReader r(data, size);
  return r.String("data");
}

cv::Mat Ros2ImageToBgr(const Ros2Image& image) {
  const Ros2Image& m = image;
  const int bpp = BytesPerPixel(m.encoding);
  if (bpp == 0) {
    const bool wide = m.encoding.find("16") != std::string::npos;
    throw UnsupportedEncoding(
        "encoding '" + m.encoding + "'" +
        (wide ? " (16 bits a channel; this detector reads 8-bit images)" : "") +
        ": this reader takes mono8, bgr8, rgb8, bgra8, rgba8 and the 8-bit Bayer encodings");
  }
  const std::string size_text = std::to_string(m.width) + "x" + std::to_string(m.height) + " " +
                                m.encoding + " image with step " + std::to_string(m.step);
  if (m.width == 0 || m.height == 0 || m.width > kMaxRos2ImageSide ||
      m.height > kMaxRos2ImageSide) {
    throw std::invalid_argument(size_text + ": each side must be 1.." +
                                std::to_string(kMaxRos2ImageSide) + " px");
  }
  // Both sides are at most 2^15, so these products fit in 64 bits with room.
  const uint64_t row_bytes = uint64_t{m.width} * static_cast<uint64_t>(bpp);
  const uint64_t need = uint64_t{m.step} * m.height;
  if (m.step < row_bytes) {
    throw std::invalid_argument(size_text + ": a row takes " + std::to_string(row_bytes) +
                                " bytes, more than the step");
  }
  if (need > m.size) {
    throw std::invalid_argument(size_text + ": step x height = " + std::to_string(need) +
                                " bytes, the message holds " + std::to_string(m.size));
  }
  const cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), CV_8UC(bpp),
                     const_cast<uint8_t*>(m.data), m.step);
  cv::Mat bgr;
  if (m.encoding == "bgr8") {
    bgr = view.clone();
  } else if (m.encoding == "rgb8") {
    cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  } else if (m.encoding == "mono8") {
    cv::cvtColor(view, bgr, cv::COLOR_GRAY2BGR);
  } else if (const int bayer = BayerToBgr(m.encoding); bayer >= 0) {
    cv::cvtColor(view, bgr, bayer);
  } else if (m.encoding == "bgra8") {
    cv::cvtColor(view, bgr, cv::COLOR_BGRA2BGR);
  } else {
    cv::cvtColor(view, bgr, cv::COLOR_RGBA2BGR);
  }
  return bgr;
}

cv::Mat Ros2CompressedImageToBgr(const Ros2CompressedImage& image) {
  const Ros2CompressedImage& m = image;
  return DecodeImage(std::string(reinterpret_cast<const char*>(m.data), m.size), ImageMode::kColor,
                     "compressed image (" + m.format + ")");
}

}  // namespace stereoped::io
