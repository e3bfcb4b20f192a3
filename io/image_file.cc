#include "io/image_file.h"

#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "io/rig_io.h"

namespace stereoped::io {
namespace fs = std::filesystem;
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

}  // namespace

cv::Mat ReadImage(const std::string& path, int flags) {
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
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), flags);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(path + ": cannot be decoded as an image (" + e.err + ")");
  }
  if (image.empty()) {
    throw std::invalid_argument(path + ": cannot be decoded as an image (truncated or corrupt)");
  }
  return image;
}

}  // namespace stereoped::io
