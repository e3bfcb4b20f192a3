#include "common/cpu_paths.h"

#include <cstdlib>
#include <cstring>

namespace stereoped::common {

bool CpuPathAllowed(const char* path) {
  const char* forced = std::getenv("STEREOPED_CPU");
  if (forced == nullptr || *forced == '\0' || std::strcmp(forced, path) == 0) return true;
  return std::strcmp(path, "avx512") == 0 && std::strcmp(forced, "avx512_bf16") == 0;
}

}  // namespace stereoped::common
