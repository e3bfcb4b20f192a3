#pragma once
// Helpers shared by the libFuzzer targets. A parser's contract is to return or to throw one of
// the documented exceptions (std::invalid_argument for bad content, std::runtime_error for I/O);
// anything else escaping, a crash, a sanitizer report or a hang is a bug the fuzzer reports.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace stereoped::fuzz {

// A folder of this process's own (libFuzzer may run several processes), created once.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("stereoped-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `bytes` to `name` in the scratch folder and returns the file's path, for the readers
// that take a path (the calibration readers).
inline std::string WriteScratchFile(const std::string& name, const std::string& bytes) {
  const std::string path = (ScratchDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string AsText(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `parse`, swallowing the documented exceptions only.
template <typename F>
void ExpectParsedOrRejected(F&& parse) {
  try {
    parse();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace stereoped::fuzz
