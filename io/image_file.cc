#include "io/image_file.h"

#include <filesystem>
#include <stdexcept>

#include "common/text_file.h"
#include "io/rig_io.h"

namespace stereoped::io {
namespace fs = std::filesystem;

cv::Mat ReadImage(const std::string& path, ImageMode mode) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": " +
                                (fs::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  const std::string bytes = common::ReadTextFile(path);
  if (bytes.empty()) throw std::invalid_argument(path + ": empty file (0 bytes)");
  return DecodeImage(bytes, mode, path);
}

}  // namespace stereoped::io
