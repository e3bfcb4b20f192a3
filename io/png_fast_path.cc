#include "io/png_fast_path.h"

#include <libdeflate.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace stereoped::io {
namespace {

uint32_t BigEndian32(const unsigned char* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

libdeflate_decompressor* ThreadDecompressor() {
  thread_local std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> decompressor(
      libdeflate_alloc_decompressor());
  return decompressor.get();
}

// The PNG filters of one row of 3-byte pixels, in place: `row` holds the filtered bytes and
// gets the pixels; `prior` is the row above, unfiltered (zeros for the first). Both are read one
// byte past the row's end (4-byte loads). Returns false for an unknown filter type.
#if defined(__SSE2__)
inline __m128i LoadPixel(const unsigned char* p) {
  int32_t word;
  std::memcpy(&word, p, 4);
  return _mm_unpacklo_epi8(_mm_cvtsi32_si128(word), _mm_setzero_si128());  // 16-bit lanes
}

inline void StorePixel(unsigned char* p, __m128i pixel) {
  const int32_t word = _mm_cvtsi128_si32(_mm_packus_epi16(pixel, pixel));
  std::memcpy(p, &word, 3);  // not 4: the next byte is the next pixel's, still filtered
}

inline __m128i Abs16(__m128i v) { return _mm_max_epi16(v, _mm_sub_epi16(_mm_setzero_si128(), v)); }
#endif

bool Unfilter(int filter, const unsigned char* prior, size_t stride, unsigned char* row) {
  switch (filter) {
    case 0:  // none
      return true;
    case 1:  // sub
      for (size_t k = 3; k < stride; ++k) row[k] = static_cast<uint8_t>(row[k] + row[k - 3]);
      return true;
    case 2:  // up
      for (size_t k = 0; k < stride; ++k) row[k] = static_cast<uint8_t>(row[k] + prior[k]);
      return true;
    case 3:  // average
#if defined(__SSE2__)
    {
      const __m128i bytes = _mm_set1_epi16(0xff);
      __m128i a = _mm_setzero_si128();
      for (size_t k = 0; k < stride; k += 3) {
        const __m128i sum = _mm_srli_epi16(_mm_add_epi16(a, LoadPixel(prior + k)), 1);
        a = _mm_and_si128(_mm_add_epi16(LoadPixel(row + k), sum), bytes);
        StorePixel(row + k, a);
      }
      return true;
    }
#else
      for (size_t k = 0; k < 3; ++k) row[k] = static_cast<uint8_t>(row[k] + (prior[k] >> 1));
      for (size_t k = 3; k < stride; ++k) {
        row[k] = static_cast<uint8_t>(row[k] + ((row[k - 3] + prior[k]) >> 1));
      }
      return true;
#endif
    case 4:  // Paeth: the one of left (a), up (b), upper left (c) nearest to a + b - c
#if defined(__SSE2__)
    {
      const __m128i bytes = _mm_set1_epi16(0xff);
      __m128i a = _mm_setzero_si128(), c = _mm_setzero_si128();
      for (size_t k = 0; k < stride; k += 3) {
        const __m128i b = LoadPixel(prior + k);
        const __m128i pa = Abs16(_mm_sub_epi16(b, c));  // |p - a|
        const __m128i pb = Abs16(_mm_sub_epi16(a, c));  // |p - b|
        const __m128i pc = Abs16(_mm_add_epi16(_mm_sub_epi16(b, c), _mm_sub_epi16(a, c)));
        // a where pa <= pb and pa <= pc, else b where pb <= pc, else c.
        const __m128i not_a = _mm_or_si128(_mm_cmpgt_epi16(pa, pb), _mm_cmpgt_epi16(pa, pc));
        const __m128i c_not_b = _mm_cmpgt_epi16(pb, pc);
        const __m128i b_or_c =
            _mm_or_si128(_mm_and_si128(c_not_b, c), _mm_andnot_si128(c_not_b, b));
        const __m128i predictor =
            _mm_or_si128(_mm_and_si128(not_a, b_or_c), _mm_andnot_si128(not_a, a));
        a = _mm_and_si128(_mm_add_epi16(LoadPixel(row + k), predictor), bytes);
        StorePixel(row + k, a);
        c = b;
      }
      return true;
    }
#else
    {
      for (size_t k = 0; k < stride; ++k) {
        const int a = k >= 3 ? row[k - 3] : 0, b = prior[k], c = k >= 3 ? prior[k - 3] : 0;
        const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
        const int predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
        row[k] = static_cast<uint8_t>(row[k] + predictor);
      }
      return true;
    }
#endif
    default:
      return false;
  }
}

}  // namespace

bool DecodeRgb8Png(const std::string& bytes, double max_bytes, cv::Mat* bgr) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto* file = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t size = bytes.size();
  if (size < 8 || std::memcmp(file, kSignature, 8) != 0) return false;
  uint32_t width = 0, height = 0;
  bool header = false, end = false, seen_data = false, data_ended = false;
  // The IDAT chunks' bytes, joined, and the inflated rows: buffers each thread keeps, since
  // fresh pages cost more than the decoding (about 13 us per 4 KB page on the machine measured).
  thread_local std::vector<unsigned char> data, rows;
  data.clear();
  for (size_t at = 8; at + 12 <= size;) {
    const uint32_t length = BigEndian32(file + at);
    if (length > size - at - 12) return false;
    const unsigned char* type = file + at + 4;
    const unsigned char* body = file + at + 8;
    const bool critical = (type[0] & 0x20) == 0;
    if (critical && BigEndian32(body + length) != libdeflate_crc32(0, type, length + 4)) {
      return false;
    }
    if (!header && std::memcmp(type, "IHDR", 4) != 0) return false;  // IHDR comes first
    if (std::memcmp(type, "IHDR", 4) == 0) {
      // 8 bits, colour type 2 (RGB), compression and filter method 0, not interlaced.
      if (header || length != 13 || body[8] != 8 || body[9] != 2 || body[10] != 0 ||
          body[11] != 0 || body[12] != 0) {
        return false;
      }
      width = BigEndian32(body);
      height = BigEndian32(body + 4);
      header = true;
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      if (data_ended) return false;  // the IDAT chunks are consecutive
      data.insert(data.end(), body, body + length);
      seen_data = true;
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      end = true;
      break;
    } else if (std::memcmp(type, "tRNS", 4) == 0 || critical) {
      return false;  // transparency (an alpha channel for libpng), or PLTE, or unknown
    }
    if (seen_data && std::memcmp(type, "IDAT", 4) != 0) data_ended = true;
    at += 12 + length;
  }
  // libpng's default limits: a million pixels a side.
  constexpr uint32_t kMaxSide = 1000000;
  if (!header || !end || width == 0 || height == 0 || width > kMaxSide || height > kMaxSide ||
      static_cast<double>(width) * height * 3 > max_bytes) {
    return false;
  }
  const size_t stride = static_cast<size_t>(width) * 3, row_bytes = stride + 1;
  // Deflate expands by at most 1032:1; more claimed rows than the data can hold are libpng's to
  // report, before anything that size is allocated.
  if (static_cast<double>(row_bytes) * height > 1032.0 * static_cast<double>(data.size()) + 64) {
    return false;
  }
  // One byte more than the rows: the pixel loops read 4 bytes at the last pixel.
  rows.resize(row_bytes * height + 1);
  size_t inflated = 0;
  if (libdeflate_zlib_decompress(ThreadDecompressor(), data.data(), data.size(), rows.data(),
                                 row_bytes * height, &inflated) != LIBDEFLATE_SUCCESS ||
      inflated != row_bytes * height) {
    return false;
  }
  const std::vector<unsigned char> zeros(stride + 1, 0);
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
  const unsigned char* prior = zeros.data();
  for (uint32_t v = 0; v < height; ++v) {
    unsigned char* row = rows.data() + v * row_bytes;
    if (!Unfilter(row[0], prior, stride, row + 1)) return false;  // row[0]: the filter type
    prior = row + 1;
    unsigned char* out = image.ptr(static_cast<int>(v));
    const unsigned char* in = row + 1;
    for (uint32_t u = 0; u < width; ++u, in += 3, out += 3) {
      out[0] = in[2];
      out[1] = in[1];
      out[2] = in[0];
    }
  }
  *bgr = image;
  return true;
}

}  // namespace stereoped::io
