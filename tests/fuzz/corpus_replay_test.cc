// Replays one fuzz target over its committed corpus (seeds and former crashes) in the normal
// test build, so that every input the fuzzer ever found stays fixed without clang or libFuzzer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {
namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryInputIsParsedOrRejected) {
  // The target's corpus folder, set by ctest (tests/fuzz/CMakeLists.txt): this file is compiled
  // once and linked with each target.
  const char* corpus = std::getenv("STEREOPED_FUZZ_CORPUS");
  ASSERT_TRUE(corpus != nullptr && *corpus != 0) << "STEREOPED_FUZZ_CORPUS is not set";
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus << ": not a folder";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(corpus)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  // A seed corpus of a handful of files at least: valid inputs and near misses.
  ASSERT_GE(files.size(), 3u) << corpus;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string data = bytes.str();
    // Undocumented exceptions escape the target and fail this test; crashes and sanitizer
    // reports (asan build) end it.
    EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(data.data()), data.size()),
              0);
  }
}

}  // namespace
