#pragma once

#include <string>

namespace stereoped::common {

// The whole file as a string; throws std::invalid_argument naming the file when it cannot be
// read (missing, not a regular file, a read error).
std::string ReadTextFile(const std::string& path);

}  // namespace stereoped::common
