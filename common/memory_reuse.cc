#include "common/memory_reuse.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace stereoped::common {

bool KeepLargeBlocksForReuse() {
#if defined(__GLIBC__)
  constexpr int kMmapThreshold = 64 << 20;
  constexpr int kTrimThreshold = 256 << 20;
  return mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 &&
         mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
#else
  return false;
#endif
}

}  // namespace stereoped::common
