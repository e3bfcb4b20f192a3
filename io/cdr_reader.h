#pragma once
// Plain CDR (XCDR1) as ROS 2 serialises its messages: a 4-byte encapsulation header (00 01 little
// endian, 00 00 big endian, then two option bytes this reader ignores: writers disagree on them),
// every primitive aligned to its size (at most 8) counted from the first byte after the header,
// strings as a u32 length that includes the NUL, sequences as a u32 element count. The bytes are
// untrusted: every length is checked against what is left before anything is read or allocated.
// The same reader takes ROS 1's serialization (CdrReader::Ros1: what a ROS 1 bag stores): little
// endian, no header, no alignment, strings as a u32 length without a NUL.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace stereoped::io {

// A CDR (or ROS 1) buffer that does not hold what its lengths say. The message names the offset
// (from the first byte of the buffer, header included) and what was being read.
class CdrError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class CdrReader {
 public:
  // `data` must outlive the reader. Throws CdrError for a buffer shorter than the header or an
  // encapsulation other than CDR_LE / CDR_BE.
  CdrReader(const uint8_t* data, size_t size);
  // A ROS 1 message's bytes (no encapsulation header to check).
  static CdrReader Ros1(const uint8_t* data, size_t size);

  bool little_endian() const { return little_endian_; }
  size_t offset() const { return pos_; }  // from the buffer's first byte
  size_t remaining() const { return size_ - pos_; }

  uint8_t U8(const char* what);
  uint16_t U16(const char* what);
  uint32_t U32(const char* what);
  int32_t I32(const char* what) { return static_cast<int32_t>(U32(what)); }
  uint64_t U64(const char* what);
  double F64(const char* what);
  // A string: its length (NUL included; 0 read as empty, as some writers send), its bytes, the NUL;
  // ROS 1: its length and its bytes.
  std::string String(const char* what);
  // A sequence's element count, checked to fit the bytes left at `element_bytes` each (after the
  // first element's alignment), so a caller may allocate count elements.
  uint32_t SequenceCount(const char* what, size_t element_bytes);
  // `n` raw bytes at the current position (a uint8[] sequence's data), checked to be there.
  const uint8_t* Bytes(size_t n, const char* what);

 private:
  void Align(size_t n, const char* what);
  void Need(size_t n, const char* what) const;
  [[noreturn]] void Fail(const std::string& why, const char* what) const;

  CdrReader(const uint8_t* data, size_t size, bool ros1);

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 4;
  size_t start_ = 4;  // where alignment counts from: after the header
  bool little_endian_ = true;
  bool ros1_ = false;  // no header, no alignment, strings without their NUL
};

}  // namespace stereoped::io
