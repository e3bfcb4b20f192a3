#include "tests/support/test_data.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "io/image_file.h"

namespace stereoped::testing {
namespace fs = std::filesystem;

std::string DataRoot() {
  if (const char* env = std::getenv("STEREOPED_DATA_DIR"); env && *env) return env;
  return STEREOPED_DATA_DIR_COMPILED;
}

std::string DataPath(const std::string& relative) {
  return (fs::path(DataRoot()) / relative).string();
}

bool DataExists(const std::string& relative) {
  std::error_code ec;
  return fs::exists(DataPath(relative), ec);
}

bool RunningInCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

bool MatplotlibAvailable() {
  // The interpreters reports::DrawPlots tries, in its order.
  static const bool available = [] {
    const char* env = std::getenv("STEREOPED_PYTHON");
    const std::vector<std::string> pythons =
        env != nullptr && *env != 0 ? std::vector<std::string>{env}
                                    : std::vector<std::string>{"/usr/bin/python3", "python3"};
    for (const std::string& python : pythons) {
      const std::string check = python + " -c 'import matplotlib' >/dev/null 2>&1";
      if (std::system(check.c_str()) == 0) return true;
    }
    return false;
  }();
  return available;
}

void ExpectPlotDrawn(const std::string& png_path) {
  std::filesystem::path spec(png_path);
  spec.replace_extension(".plot.json");
  EXPECT_TRUE(std::filesystem::exists(spec)) << spec << ": the plot's data";
  // A drawn PNG answers whether matplotlib is there; asking python3 costs a second.
  if (!std::filesystem::exists(png_path) && !MatplotlibAvailable()) {
    EXPECT_FALSE(RunningInCi()) << "python3-matplotlib is missing: " << png_path << " not drawn";
    return;
  }
  const cv::Mat png = io::ReadImage(png_path);
  EXPECT_GE(png.cols, 800) << png_path;
  EXPECT_GE(png.rows, 300) << png_path;
  EXPECT_FALSE(std::filesystem::exists(png_path + ".part")) << png_path;
}

std::string MakeTempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path dir =
      fs::temp_directory_path() /
      ("stereoped-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string InvalidArgumentOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

std::string ProjectDataPath(const std::string& relative) {
  const char* env = std::getenv("STEREOPED_SHARE_DIR");
  return std::string(env && *env ? env : "data") + "/" + relative;
}

}  // namespace stereoped::testing
