#include "io/decompress.h"

#include <bzlib.h>
#include <lz4frame.h>

#include <climits>

namespace stereoped::io {
namespace {

struct Lz4Context {
  LZ4F_dctx* ctx = nullptr;
  Lz4Context() {
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) ctx = nullptr;
  }
  ~Lz4Context() {
    if (ctx != nullptr) LZ4F_freeDecompressionContext(ctx);
  }
  Lz4Context(const Lz4Context&) = delete;
  Lz4Context& operator=(const Lz4Context&) = delete;
};

}  // namespace

std::string DecompressLz4Frame(const uint8_t* src, size_t n, uint8_t* dst, size_t dst_size) {
  const Lz4Context lz4;
  if (lz4.ctx == nullptr) return "lz4: no decompression context";
  size_t in = 0, out = 0;
  while (true) {
    size_t dst_n = dst_size - out, src_n = n - in;
    const size_t r = LZ4F_decompress(lz4.ctx, dst + out, &dst_n, src + in, &src_n, nullptr);
    if (LZ4F_isError(r)) return std::string("lz4: ") + LZ4F_getErrorName(r);
    in += src_n;
    out += dst_n;
    if (r == 0) break;  // the frame is complete
    if (src_n == 0 && dst_n == 0) {
      return out == dst_size ? "its lz4 frame holds more than the " + std::to_string(dst_size) +
                                   " bytes the chunk says"
                             : "its lz4 frame ends after " + std::to_string(out) + " of " +
                                   std::to_string(dst_size) + " bytes";
    }
  }
  if (out != dst_size) {
    return "lz4 gives " + std::to_string(out) + " bytes, the chunk says " +
           std::to_string(dst_size);
  }
  return {};
}

std::string DecompressBz2(const uint8_t* src, size_t n, uint8_t* dst, size_t dst_size) {
  if (n > UINT_MAX || dst_size > UINT_MAX) return "bz2: a chunk of 4 GB or more";
  unsigned int got = static_cast<unsigned int>(dst_size);
  const int r = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(dst), &got,
                                           const_cast<char*>(reinterpret_cast<const char*>(src)),
                                           static_cast<unsigned int>(n), 0, 0);
  if (r == BZ_OUTBUFF_FULL) {
    return "its bz2 stream holds more than the " + std::to_string(dst_size) +
           " bytes the chunk says";
  }
  if (r != BZ_OK) return "bz2: error " + std::to_string(r) + " (a corrupt or cut stream)";
  if (got != dst_size) {
    return "bz2 gives " + std::to_string(got) + " bytes, the chunk says " +
           std::to_string(dst_size);
  }
  return {};
}

}  // namespace stereoped::io
