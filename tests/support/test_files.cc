#include "tests/support/test_files.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/image_codec.h"

namespace stereoped::testing {

std::string EthFrameName(int index, int camera, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof(name), "image_%08d_%d.%s", index, camera, ext);
  return name;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

int NonEmptyLineCount(const std::string& path) {
  int n = 0;
  for (const std::string& line : ReadLines(path)) n += !line.empty();
  return n;
}

std::vector<std::string> FileNames(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const std::string bytes =
      ext == ".jpg" || ext == ".jpeg" ? io::EncodeJpeg(image) : io::EncodePng(image);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw std::runtime_error(path + ": cannot be written");
}

}  // namespace stereoped::testing
