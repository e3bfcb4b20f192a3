#include "io/sequence.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "io/rig_io.h"

namespace stereoped::io {
using namespace stereoped::calib;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

std::vector<FramePaths> FindFrames(const std::string& dir, int first, int last) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::invalid_argument(dir + ": " + (fs::exists(dir, ec) ? "not a folder" : "no such folder"));
  }
  const bool split = fs::is_directory(fs::path(dir) / "left", ec);
  const fs::path left_dir = split ? fs::path(dir) / "left" : fs::path(dir);
  const fs::path right_dir = split ? fs::path(dir) / "right" : fs::path(dir);
  static const std::regex kLeftName(R"(image_(\d{8})_0\.png)");
  std::vector<FramePaths> frames;
  for (const fs::directory_entry& entry : fs::directory_iterator(left_dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch match;
    if (!std::regex_match(name, match, kLeftName)) continue;
    const int index = std::stoi(match[1]);
    if (index < first || (last >= 0 && index > last)) continue;
    char right_name[64];
    std::snprintf(right_name, sizeof(right_name), "image_%08d_1.png", index);
    frames.push_back({index, entry.path().string(), (right_dir / right_name).string(),
                      "left/" + name});
  }
  if (ec) throw std::invalid_argument(left_dir.string() + ": cannot be listed (" + ec.message() + ")");
  std::sort(frames.begin(), frames.end(),
            [](const FramePaths& a, const FramePaths& b) { return a.index < b.index; });
  if (frames.empty()) {
    std::string range = "frames " + std::to_string(first) + ".." + (last >= 0 ? std::to_string(last) : "end");
    throw std::invalid_argument(left_dir.string() + ": no left images image_NNNNNNNN_0.png (" +
                                range + ")");
  }
  return frames;
}

namespace {

cv::Mat ReadImage(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": " + (fs::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  // Decode from memory so that a truncated or corrupt file is one clear error, not a partial image.
  const std::string bytes = io::ReadTextFile(path);
  if (bytes.empty()) throw std::invalid_argument(path + ": empty file (0 bytes)");
  cv::Mat image;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U,
                                 const_cast<char*>(bytes.data())),
                         cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(path + ": cannot be decoded as an image (" + e.err + ")");
  }
  if (image.empty()) {
    throw std::invalid_argument(path + ": cannot be decoded as an image (truncated or corrupt)");
  }
  return image;
}

}  // namespace

StereoImages ReadStereoImages(const FramePaths& frame) {
  StereoImages images;
  images.left = ReadImage(frame.left);
  images.right = ReadImage(frame.right);
  if (images.left.size() != images.right.size()) {
    throw std::invalid_argument(frame.right + ": right image is " +
                                std::to_string(images.right.cols) + "x" +
                                std::to_string(images.right.rows) + " but the left image " +
                                frame.left + " is " + std::to_string(images.left.cols) + "x" +
                                std::to_string(images.left.rows));
  }
  return images;
}

}  // namespace stereoped::io
