#include "io/cdr_reader.h"

#include <cstring>

namespace stereoped::io {
namespace {

constexpr size_t kHeaderBytes = 4;

}  // namespace

CdrReader::CdrReader(const uint8_t* data, size_t size) : data_(data), size_(size) {
  if (size < kHeaderBytes) {
    throw CdrError("CDR: " + std::to_string(size) +
                   " bytes, shorter than the 4-byte encapsulation header");
  }
  // Byte 0 is 0 for plain CDR; byte 1 is the representation: 0 big endian, 1 little endian.
  if (data[0] != 0 || data[1] > 1) {
    throw CdrError("CDR: encapsulation " + std::to_string(data[0]) + " " + std::to_string(data[1]) +
                   ", expected 00 01 (CDR_LE) or 00 00 (CDR_BE)");
  }
  little_endian_ = data[1] == 1;
}

CdrReader::CdrReader(const uint8_t* data, size_t size, bool ros1)
    : data_(data), size_(size), pos_(0), start_(0), ros1_(ros1) {}

CdrReader CdrReader::Ros1(const uint8_t* data, size_t size) { return {data, size, true}; }

void CdrReader::Fail(const std::string& why, const char* what) const {
  throw CdrError(std::string(ros1_ ? "ROS 1 message: " : "CDR: ") + what + " at byte " +
                 std::to_string(pos_) + " of " + std::to_string(size_) + ": " + why);
}

void CdrReader::Need(size_t n, const char* what) const {
  if (n > size_ - pos_) {
    Fail("needs " + std::to_string(n) + " bytes, " + std::to_string(size_ - pos_) + " left", what);
  }
}

void CdrReader::Align(size_t n, const char* what) {
  if (ros1_) return;
  const size_t rel = pos_ - start_;
  const size_t pad = (n - rel % n) % n;
  Need(pad, what);
  pos_ += pad;
}

uint8_t CdrReader::U8(const char* what) {
  Need(1, what);
  return data_[pos_++];
}

uint16_t CdrReader::U16(const char* what) {
  Align(2, what);
  Need(2, what);
  const uint8_t* p = data_ + pos_;
  pos_ += 2;
  return little_endian_ ? static_cast<uint16_t>(p[0] | (p[1] << 8))
                        : static_cast<uint16_t>(p[1] | (p[0] << 8));
}

uint32_t CdrReader::U32(const char* what) {
  Align(4, what);
  Need(4, what);
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    const uint8_t b = data_[pos_ + (little_endian_ ? 3 - i : i)];
    v = (v << 8) | b;
  }
  pos_ += 4;
  return v;
}

uint64_t CdrReader::U64(const char* what) {
  Align(8, what);
  Need(8, what);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    const uint8_t b = data_[pos_ + (little_endian_ ? 7 - i : i)];
    v = (v << 8) | b;
  }
  pos_ += 8;
  return v;
}

double CdrReader::F64(const char* what) {
  const uint64_t bits = U64(what);
  double v = 0;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

std::string CdrReader::String(const char* what) {
  const uint32_t n = U32(what);
  if (n == 0) return {};
  if (n > size_ - pos_) {
    pos_ -= 4;  // the error names the string's start, its length
    Fail("a string of " + std::to_string(n) + " bytes, " + std::to_string(size_ - pos_ - 4) +
             " left after its length",
         what);
  }
  const char* p = reinterpret_cast<const char*>(data_ + pos_);
  if (ros1_) {
    pos_ += n;
    return std::string(p, n);
  }
  if (p[n - 1] != '\0') Fail("a string of " + std::to_string(n) + " bytes without its NUL", what);
  pos_ += n;
  return std::string(p, n - 1);
}

uint32_t CdrReader::SequenceCount(const char* what, size_t element_bytes) {
  const uint32_t n = U32(what);
  if (n == 0) return 0;
  const size_t align = ros1_                ? 1
                       : element_bytes >= 8 ? 8
                       : element_bytes >= 4 ? 4
                       : element_bytes >= 2 ? 2
                                            : 1;
  const size_t rel = pos_ - start_;
  const size_t pad = (align - rel % align) % align;
  const size_t left = size_ - pos_;
  // n * element_bytes + pad <= left, without overflow.
  if (pad > left || (element_bytes > 0 && n > (left - pad) / element_bytes)) {
    Fail("a sequence of " + std::to_string(n) + " elements of " + std::to_string(element_bytes) +
             " bytes, " + std::to_string(left) + " bytes left",
         what);
  }
  return n;
}

const uint8_t* CdrReader::Bytes(size_t n, const char* what) {
  Need(n, what);
  const uint8_t* p = data_ + pos_;
  pos_ += n;
  return p;
}

}  // namespace stereoped::io
