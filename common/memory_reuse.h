#pragma once
// Large per-frame buffers (the decoded images, OpenCV's scratch) come and go every frame. glibc
// serves blocks over its mmap threshold (128 KB, raised as it sees such blocks freed, not always
// far enough) with fresh pages, and each first touch is a page fault: about 13 us per 4 KB page
// on the machine measured, half of decoding a Bahnhof pair. KeepLargeBlocksForReuse has blocks
// up to 64 MB served from the heap and up to 256 MB of freed memory kept, so the next frame
// reuses warm pages (the memory stays at its peak instead of shrinking back between frames).
// Process-wide, so the programs call it once at start (stereoped, stereoped_node); a library user
// decides for its own process. Does nothing outside glibc.

namespace stereoped::common {

// True when the allocator took the settings (always false outside glibc).
bool KeepLargeBlocksForReuse();

}  // namespace stereoped::common
