#include "io/kitti_disparity_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "io/image_file.h"
#include "io/output_files.h"

namespace stereoped::io {

cv::Mat ReadKittiDisparity(const std::string& path) {
  const cv::Mat raw = ReadImage(path, ImageMode::kUnchanged);
  if (raw.depth() != CV_16U || raw.channels() != 1) {
    throw std::invalid_argument(
        path + ": is " + std::to_string(raw.elemSize1() * 8) + "-bit with " +
        std::to_string(raw.channels()) +
        " channel(s); a KITTI disparity PNG is 16-bit single-channel (disparity = value / 256)");
  }
  cv::Mat disparity_px;
  raw.convertTo(disparity_px, CV_32F, 1.0 / 256.0);
  return disparity_px;
}

cv::Mat EncodeKittiDisparity(const cv::Mat& disparity_px) {
  if (disparity_px.type() != CV_32F) {
    throw std::invalid_argument("EncodeKittiDisparity: the disparity must be CV_32F px");
  }
  cv::Mat encoded(disparity_px.size(), CV_16U);
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* d = disparity_px.ptr<float>(v);
    ushort* out = encoded.ptr<ushort>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      if (!(d[u] > 0.0f) || !std::isfinite(d[u])) {
        out[u] = 0;
      } else {
        out[u] = static_cast<ushort>(std::clamp(std::lround(d[u] * 256.0), 1L, 65535L));
      }
    }
  }
  return encoded;
}

void WriteKittiDisparity(const std::string& path, const cv::Mat& disparity_px) {
  WritePngAtomically(path, EncodeKittiDisparity(disparity_px));
}

}  // namespace stereoped::io
