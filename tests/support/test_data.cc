#include "tests/support/test_data.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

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

std::string MakeTempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path dir =
      fs::temp_directory_path() /
      ("stereoped-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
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
