#include "io/sequence.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <stdexcept>

#include "io/rig_io.h"

namespace stereoped::io {
using namespace stereoped::calib;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;

std::vector<FramePaths> FindFrames(const std::string& dir, int first, int last) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::invalid_argument(dir + ": " +
                                (fs::exists(dir, ec) ? "not a folder" : "no such folder"));
  }
  const bool split = fs::is_directory(fs::path(dir) / "left", ec);
  const fs::path left_dir = split ? fs::path(dir) / "left" : fs::path(dir);
  const fs::path right_dir = split ? fs::path(dir) / "right" : fs::path(dir);
  // PNG (the ETH sequences) or JPEG; the right image has the left one's extension.
  static const std::regex kLeftName(R"(image_(\d{8})_0\.(png|jpg|jpeg))");
  std::vector<FramePaths> frames;
  for (const fs::directory_entry& entry : fs::directory_iterator(left_dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch match;
    if (!std::regex_match(name, match, kLeftName)) continue;
    const int index = std::stoi(match[1]);
    if (index < first || (last >= 0 && index > last)) continue;
    char right_name[64];
    std::snprintf(right_name, sizeof(right_name), "image_%08d_1.%s", index, match[2].str().c_str());
    frames.push_back(
        {index, entry.path().string(), (right_dir / right_name).string(), "left/" + name});
  }
  if (ec)
    throw std::invalid_argument(left_dir.string() + ": cannot be listed (" + ec.message() + ")");
  std::sort(frames.begin(), frames.end(),
            [](const FramePaths& a, const FramePaths& b) { return a.index < b.index; });
  if (frames.empty()) {
    std::string range =
        "frames " + std::to_string(first) + ".." + (last >= 0 ? std::to_string(last) : "end");
    // Say what is there instead: other image types, or frames outside the range.
    int other_types = 0, out_of_range = 0;
    static const std::regex kAnyLeft(R"(image_(\d{8})_0\.(png|jpg|jpeg|ppm|bmp|tif|tiff))",
                                     std::regex::icase);
    for (const fs::directory_entry& entry : fs::directory_iterator(left_dir, ec)) {
      std::smatch m;
      const std::string name = entry.path().filename().string();
      if (!std::regex_match(name, m, kAnyLeft)) continue;
      if (!std::regex_match(name, kLeftName))
        ++other_types;
      else
        ++out_of_range;
    }
    std::string hint;
    if (other_types > 0) {
      hint = "; it holds " + std::to_string(other_types) +
             " left images of another type (.ppm, .bmp, .tif): convert them to PNG or JPEG";
    } else if (out_of_range > 0) {
      hint = "; it holds " + std::to_string(out_of_range) + " left images outside the range";
    }
    throw std::invalid_argument(left_dir.string() +
                                ": no left images image_NNNNNNNN_0.png or "
                                ".jpg (" +
                                range + ")" + hint);
  }
  return frames;
}

namespace {

// Drops a PNG's iCCP (embedded colour profile) chunks before decoding: the pipeline reads raw
// values and never uses a profile, and libpng warns on stderr about the slightly wrong sRGB
// profile many cameras write ("iCCP: known incorrect sRGB profile"), once per image, outside
// the log. Anything that is not a well-formed PNG is left alone for the decoder to judge.
void StripPngColourProfile(std::string* bytes) {
  static const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (bytes->size() < 8 || bytes->compare(0, 8, kSignature, 8) != 0) return;
  std::string out = bytes->substr(0, 8);
  size_t i = 8;
  while (i + 12 <= bytes->size()) {
    const auto b = [&](size_t k) {
      return static_cast<uint32_t>(static_cast<unsigned char>((*bytes)[k]));
    };
    const uint32_t length = b(i) << 24 | b(i + 1) << 16 | b(i + 2) << 8 | b(i + 3);
    if (length > bytes->size() - i - 12) return;  // malformed: decode as it is
    if (bytes->compare(i + 4, 4, "iCCP") != 0) out.append(*bytes, i, length + 12);
    i += length + 12;
  }
  if (i == bytes->size()) bytes->swap(out);
}

cv::Mat ReadImage(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": " +
                                (fs::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  // Decode from memory so that a truncated or corrupt file is one clear error, not a partial image.
  std::string bytes = io::ReadTextFile(path);
  if (bytes.empty()) throw std::invalid_argument(path + ": empty file (0 bytes)");
  StripPngColourProfile(&bytes);
  cv::Mat image;
  try {
    image = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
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
    throw std::invalid_argument(
        frame.right + ": right image is " + std::to_string(images.right.cols) + "x" +
        std::to_string(images.right.rows) + " but the left image " + frame.left + " is " +
        std::to_string(images.left.cols) + "x" + std::to_string(images.left.rows));
  }
  return images;
}

}  // namespace stereoped::io
