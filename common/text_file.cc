#include "common/text_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stereoped::common {
namespace fs = std::filesystem;

std::string ReadTextFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": " +
                                (fs::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot be opened for reading");
  // One read of the size the file has (a stream copy grows its buffer by doubling: the images
  // are read here too, two per frame). A file whose size cannot be told (procfs says 0) or that
  // grows meanwhile is read, or read on, by the stream copy.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  in.clear();
  in.seekg(0);
  std::string bytes;
  if (size > 0) {
    bytes.resize(static_cast<size_t>(size));
    in.read(bytes.data(), size);
    bytes.resize(static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw std::invalid_argument(path + ": read error");
  if (!in.eof()) {
    in.clear();
    std::ostringstream rest;
    rest << in.rdbuf();
    bytes += rest.str();
  }
  return bytes;
}

}  // namespace stereoped::common
