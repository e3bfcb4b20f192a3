#pragma once
// The block decompressors the bag readers share (io/mcap_reader.h's lz4 chunks, and
// io/ros1_bag_reader.h's lz4 and bz2 chunks). Each decompresses `n` bytes at `src` into exactly
// `dst_size` bytes at `dst` and returns what went wrong, or "" when it did not: the caller names
// the file and the record.

#include <cstddef>
#include <cstdint>
#include <string>

namespace stereoped::io {

// One LZ4 frame (lz4frame.h's format; rosbag's roslz4 writes it too).
std::string DecompressLz4Frame(const uint8_t* src, size_t n, uint8_t* dst, size_t dst_size);
// One bzip2 stream.
std::string DecompressBz2(const uint8_t* src, size_t n, uint8_t* dst, size_t dst_size);

}  // namespace stereoped::io
