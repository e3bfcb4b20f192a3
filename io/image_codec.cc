#include "io/image_codec.h"

// stdio before jpeglib, which uses FILE without including it; jerror after jpeglib.
// clang-format off
#include <csetjmp>
#include <cstdio>
#include <jpeglib.h>
#include <jerror.h>
#include <png.h>
#include <zlib.h>
// clang-format on

#include <cstring>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "io/png_fast_path.h"

// The decoders below longjmp out of libpng and libjpeg on an error. Between each setjmp and its
// longjmp only plain data lives on the stack: the objects with destructors (the image, the row
// pointers) belong to the caller's frame and are reached through pointers.

namespace stereoped::io {
namespace {

// Larger images are refused before anything is allocated (a 20-megapixel 16-bit RGB image is
// 120 MB): a damaged header can claim 2^31 x 2^31 pixels.
constexpr double kMaxImageBytes = 1024.0 * 1024.0 * 1024.0;
constexpr const char* kTooLarge = "larger than the 1 GiB stereoped decodes";

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the 16-bit PNG paths swap to little-endian samples, as OpenCV does on this host");

// ---- PNG ---------------------------------------------------------------------------------

struct PngStream {
  const unsigned char* data = nullptr;  // reading
  size_t size = 0;
  size_t pos = 0;
  std::string* out = nullptr;  // writing
  char error[256] = {};
};

void PngReadBytes(png_structp png, png_bytep dst, png_size_t n) {
  auto* s = static_cast<PngStream*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "the file ends early (truncated)");
  std::memcpy(dst, s->data + s->pos, n);
  s->pos += n;
}

void PngWriteBytes(png_structp png, png_bytep src, png_size_t n) {
  try {
    static_cast<PngStream*>(png_get_io_ptr(png))->out->append(reinterpret_cast<char*>(src), n);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");  // no exception through libpng's C frames
  }
}

void PngFlush(png_structp /*png*/) {}

[[noreturn]] void PngError(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngStream*>(png_get_error_ptr(png));
  std::snprintf(s->error, sizeof s->error, "%s", message);
  png_longjmp(png, 1);
}

// libpng's warnings (e.g. "iCCP: known incorrect sRGB profile", which many cameras write) are
// about metadata stereoped does not use: they would reach stderr once per image, outside the log.
void PngWarning(png_structp /*png*/, png_const_charp /*message*/) {}

struct PngReadHandles {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngReadHandles() { png_destroy_read_struct(&png, &info, nullptr); }
};

// The calls OpenCV 4.6's PngDecoder makes for the same flags.
bool DecodePngInto(PngReadHandles* h, PngStream* s, ImageMode mode, cv::Mat* image,
                   std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(h->png))) return false;
  png_set_read_fn(h->png, s, PngReadBytes);
  png_read_info(h->png, h->info);
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  png_get_IHDR(h->png, h->info, &width, &height, &bit_depth, &color_type, nullptr, nullptr,
               nullptr);
  int channels = 1;
  if (color_type == PNG_COLOR_TYPE_RGB || color_type == PNG_COLOR_TYPE_PALETTE) {
    png_bytep trans = nullptr;
    int num_trans = 0;
    png_color_16p trans_values = nullptr;
    png_get_tRNS(h->png, h->info, &trans, &num_trans, &trans_values);
    channels = num_trans > 0 ? 4 : 3;
  } else if (color_type == PNG_COLOR_TYPE_GRAY_ALPHA || color_type == PNG_COLOR_TYPE_RGB_ALPHA) {
    channels = 4;
  }
  int depth = bit_depth == 16 ? CV_16U : CV_8U;
  if (mode != ImageMode::kUnchanged) {
    depth = CV_8U;
    channels = mode == ImageMode::kColor ? 3 : 1;
  }
  if (static_cast<double>(width) * height * channels * (depth == CV_16U ? 2 : 1) > kMaxImageBytes) {
    png_error(h->png, kTooLarge);
  }
  image->create(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(depth, channels));
  if (depth == CV_8U && bit_depth == 16) {
    png_set_strip_16(h->png);
  } else {
    png_set_swap(h->png);  // PNG's 16-bit samples are big-endian; this host is not
  }
  if (channels < 4) {
    png_set_strip_alpha(h->png);
  } else {
    png_set_tRNS_to_alpha(h->png);
  }
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(h->png);
  const bool colour_file = (color_type & PNG_COLOR_MASK_COLOR) != 0;
  if (!colour_file && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(h->png);
  if (colour_file && channels > 1) {
    png_set_bgr(h->png);
  } else if (channels > 1) {
    png_set_gray_to_rgb(h->png);
  } else if (colour_file) {
    png_set_rgb_to_gray(h->png, 1, 0.299, 0.587);  // OpenCV's weights
  }
  png_set_interlace_handling(h->png);
  png_read_update_info(h->png, h->info);
  if (png_get_rowbytes(h->png, h->info) != image->cols * image->elemSize()) {
    png_error(h->png, "an unexpected row size after the colour conversion");
  }
  rows->resize(height);
  for (png_uint_32 y = 0; y < height; ++y) (*rows)[y] = image->ptr(static_cast<int>(y));
  png_read_image(h->png, rows->data());
  png_read_end(h->png, nullptr);
  return true;
}

cv::Mat DecodePng(const std::string& bytes, ImageMode mode, const std::string& what) {
  if (mode != ImageMode::kGray) {
    cv::Mat bgr;  // 8-bit RGB without transparency: BGR in either mode, as libpng gives it
    if (DecodeRgb8Png(bytes, kMaxImageBytes, &bgr)) return bgr;
  }
  PngStream s;
  s.data = reinterpret_cast<const unsigned char*>(bytes.data());
  s.size = bytes.size();
  PngReadHandles h;
  h.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, PngError, PngWarning);
  if (h.png != nullptr) h.info = png_create_info_struct(h.png);
  if (h.png == nullptr || h.info == nullptr)
    throw std::invalid_argument(what + ": cannot be decoded (libpng cannot start)");
  cv::Mat image;
  std::vector<png_bytep> rows;
  if (!DecodePngInto(&h, &s, mode, &image, &rows)) {
    throw std::invalid_argument(what + ": cannot be decoded as a PNG image (" + s.error + ")");
  }
  return image;
}

struct PngWriteHandles {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriteHandles() { png_destroy_write_struct(&png, &info); }
};

// OpenCV 4.6's PngEncoder with its default parameters.
bool EncodePngInto(PngWriteHandles* h, PngStream* s, const cv::Mat& image) {
  if (setjmp(png_jmpbuf(h->png))) return false;
  png_set_write_fn(h->png, s, PngWriteBytes, PngFlush);
  png_set_filter(h->png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(h->png, Z_BEST_SPEED);
  png_set_compression_strategy(h->png, Z_RLE);
  const int channels = image.channels();
  const int color_type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                         : channels == 3 ? PNG_COLOR_TYPE_RGB
                                         : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(h->png, h->info, image.cols, image.rows, image.depth() == CV_16U ? 16 : 8,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(h->png, h->info);
  if (channels > 1) png_set_bgr(h->png);
  if (image.depth() == CV_16U) png_set_swap(h->png);
  for (int y = 0; y < image.rows; ++y) png_write_row(h->png, image.ptr(y));
  png_write_end(h->png, h->info);
  return true;
}

// ---- JPEG --------------------------------------------------------------------------------

struct JpegError {
  jpeg_error_mgr mgr;  // first: libjpeg hands back a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
  bool ended_early = false;
  JDIMENSION ended_at_row = 0;  // rows decoded when the data ran out
};

[[noreturn]] void JpegErrorExit(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

// Warnings are not printed; the one that matters, data that ends before the image does, makes
// the decode fail rather than return the image padded with grey (DecodeJpegInto).
void JpegMessage(j_common_ptr c, int level) {
  if (level < 0 && c->err->msg_code == JWRN_JPEG_EOF && c->is_decompressor) {
    auto* e = reinterpret_cast<JpegError*>(c->err);
    if (!e->ended_early) e->ended_at_row = reinterpret_cast<j_decompress_ptr>(c)->output_scanline;
    e->ended_early = true;
  }
}

// jpeg_create_* runs after the setjmp (it can fail too); jpeg_destroy_* of a struct never
// created is a no-op (its memory manager is null).
struct JpegDecompress {
  jpeg_decompress_struct info{};
  JpegError error;
  JpegDecompress() {
    info.err = jpeg_std_error(&error.mgr);
    error.mgr.error_exit = JpegErrorExit;
    error.mgr.emit_message = JpegMessage;
  }
  ~JpegDecompress() { jpeg_destroy_decompress(&info); }
};

// The calls OpenCV 4.6's JpegDecoder makes for the same flags (JDCT_ISLOW, libjpeg's default).
bool DecodeJpegInto(JpegDecompress* d, const std::string& bytes, ImageMode mode, cv::Mat* image) {
  if (setjmp(d->error.jump)) return false;
  jpeg_create_decompress(&d->info);
  jpeg_mem_src(&d->info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&d->info, TRUE);
  if (d->info.num_components == 4) {
    std::snprintf(d->error.message, sizeof d->error.message,
                  "a CMYK JPEG; stereoped reads RGB and grey ones");
    return false;
  }
  const int channels =
      mode == ImageMode::kColor || (mode == ImageMode::kUnchanged && d->info.num_components > 1)
          ? 3
          : 1;
  if (static_cast<double>(d->info.image_width) * d->info.image_height * channels > kMaxImageBytes) {
    std::snprintf(d->error.message, sizeof d->error.message, "%s", kTooLarge);
    return false;
  }
  d->info.out_color_space = channels == 3 ? JCS_EXT_BGR : JCS_GRAYSCALE;
  d->info.out_color_components = channels;
  jpeg_start_decompress(&d->info);
  image->create(static_cast<int>(d->info.output_height), static_cast<int>(d->info.output_width),
                CV_8UC(channels));
  while (d->info.output_scanline < d->info.output_height) {
    JSAMPROW row = image->ptr(static_cast<int>(d->info.output_scanline));
    jpeg_read_scanlines(&d->info, &row, 1);
  }
  // The decoder reads ahead (the entropy decoder by bits, the upsampler by a row of blocks), so
  // a file that lacks only its end marker runs out while the last two rows of blocks are put
  // out: that image is whole. Running out earlier, rows are missing.
  const JDIMENSION block_rows = static_cast<JDIMENSION>(d->info.max_v_samp_factor) * DCTSIZE;
  if (d->error.ended_early && d->error.ended_at_row + 2 * block_rows < d->info.output_height) {
    std::snprintf(d->error.message, sizeof d->error.message, "the file ends early (truncated)");
    return false;
  }
  jpeg_finish_decompress(&d->info);
  return true;
}

cv::Mat DecodeJpeg(const std::string& bytes, ImageMode mode, const std::string& what) {
  JpegDecompress d;
  cv::Mat image;
  if (!DecodeJpegInto(&d, bytes, mode, &image)) {
    throw std::invalid_argument(what + ": cannot be decoded as a JPEG image (" + d.error.message +
                                ")");
  }
  return image;
}

// The compressed bytes go to `out` through a fixed block, so that nothing libjpeg frees or
// reallocates is owned here.
struct JpegCompress {
  jpeg_compress_struct info{};
  JpegError error;
  jpeg_destination_mgr destination{};
  unsigned char block[65536];
  std::string* out = nullptr;
  JpegCompress() {
    info.err = jpeg_std_error(&error.mgr);
    error.mgr.error_exit = JpegErrorExit;
    error.mgr.emit_message = JpegMessage;
    info.client_data = this;
    destination.init_destination = [](j_compress_ptr ci) {
      auto* self = static_cast<JpegCompress*>(ci->client_data);
      self->destination.next_output_byte = self->block;
      self->destination.free_in_buffer = sizeof self->block;
    };
    destination.empty_output_buffer = [](j_compress_ptr ci) -> boolean {
      auto* self = static_cast<JpegCompress*>(ci->client_data);
      if (!self->Append(sizeof self->block)) ERREXIT(ci, JERR_OUT_OF_MEMORY);
      self->destination.next_output_byte = self->block;
      self->destination.free_in_buffer = sizeof self->block;
      return TRUE;
    };
    destination.term_destination = [](j_compress_ptr ci) {
      auto* self = static_cast<JpegCompress*>(ci->client_data);
      if (!self->Append(sizeof self->block - self->destination.free_in_buffer)) {
        ERREXIT(ci, JERR_OUT_OF_MEMORY);
      }
    };
  }
  ~JpegCompress() { jpeg_destroy_compress(&info); }
  bool Append(size_t n) {
    try {
      out->append(reinterpret_cast<const char*>(block), n);
      return true;
    } catch (const std::bad_alloc&) {
      return false;  // no exception through libjpeg's C frames
    }
  }
};

bool EncodeJpegInto(JpegCompress* c, const cv::Mat& image, int quality) {
  if (setjmp(c->error.jump)) return false;
  jpeg_create_compress(&c->info);
  c->info.client_data = c;
  c->info.dest = &c->destination;
  c->info.image_width = static_cast<JDIMENSION>(image.cols);
  c->info.image_height = static_cast<JDIMENSION>(image.rows);
  c->info.input_components = image.channels();
  c->info.in_color_space = image.channels() == 3 ? JCS_EXT_BGR : JCS_GRAYSCALE;
  jpeg_set_defaults(&c->info);
  jpeg_set_quality(&c->info, quality, TRUE);
  jpeg_start_compress(&c->info, TRUE);
  while (c->info.next_scanline < c->info.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr(static_cast<int>(c->info.next_scanline)));
    jpeg_write_scanlines(&c->info, &row, 1);
  }
  jpeg_finish_compress(&c->info);
  return true;
}

// ---- PPM / PGM (binary, 8-bit) -----------------------------------------------------------

// The next header number, skipping white space and # comments; -1 when there is none.
long PnmNumber(const std::string& bytes, size_t* pos) {
  while (*pos < bytes.size()) {
    const char c = bytes[*pos];
    if (c == '#') {
      while (*pos < bytes.size() && bytes[*pos] != '\n' && bytes[*pos] != '\r') ++*pos;
    } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++*pos;
    } else {
      break;
    }
  }
  long value = -1;
  while (*pos < bytes.size() && bytes[*pos] >= '0' && bytes[*pos] <= '9') {
    if (value > 100'000'000) return -1;  // no image is that large: a damaged header
    value = (value < 0 ? 0 : value * 10) + (bytes[*pos] - '0');
    ++*pos;
  }
  return value;
}

// Like OpenCV's PxMDecoder: RGB samples to BGR, and to grey with OpenCV's fixed-point weights
// (icvCvt_BGR2Gray_8u_C3C1R: 0.299 R + 0.587 G + 0.114 B in 1/16384 steps, rounded).
cv::Mat DecodePnm(const std::string& bytes, ImageMode mode, const std::string& what) {
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument(what + ": cannot be decoded as a PPM/PGM image (" + why + ")");
  };
  const int file_channels = bytes[1] == '6' ? 3 : 1;
  size_t pos = 2;
  const long width = PnmNumber(bytes, &pos);
  const long height = PnmNumber(bytes, &pos);
  const long maxval = PnmNumber(bytes, &pos);
  if (width <= 0 || height <= 0 || maxval <= 0 || pos >= bytes.size() ||
      std::string(" \t\r\n").find(bytes[pos]) == std::string::npos) {
    throw fail("a damaged header");
  }
  if (maxval != 255) {
    throw fail("maximum value " + std::to_string(maxval) + "; stereoped reads 8-bit ones (255)");
  }
  ++pos;  // the one white space character before the samples
  if (static_cast<double>(width) * height * 3 > kMaxImageBytes) throw fail(kTooLarge);
  const size_t samples = static_cast<size_t>(width) * height * file_channels;
  if (bytes.size() - pos < samples) throw fail("the file ends early (truncated)");
  const cv::Mat file(static_cast<int>(height), static_cast<int>(width), CV_8UC(file_channels),
                     const_cast<char*>(bytes.data() + pos));
  const int channels =
      mode == ImageMode::kColor || (mode == ImageMode::kUnchanged && file_channels == 3) ? 3 : 1;
  cv::Mat image;
  if (file_channels == channels) {
    if (channels == 3) {
      cv::cvtColor(file, image, cv::COLOR_RGB2BGR);
    } else {
      image = file.clone();
    }
  } else if (file_channels == 1) {
    cv::cvtColor(file, image, cv::COLOR_GRAY2BGR);
  } else {
    image.create(file.size(), CV_8UC1);
    constexpr int kR = 4899, kG = 9617, kB = 16384 - kR - kG;
    for (int y = 0; y < image.rows; ++y) {
      const unsigned char* in = file.ptr<unsigned char>(y);
      unsigned char* out = image.ptr<unsigned char>(y);
      for (int x = 0; x < image.cols; ++x) {
        out[x] = static_cast<unsigned char>(
            (in[3 * x] * kR + in[3 * x + 1] * kG + in[3 * x + 2] * kB + (1 << 13)) >> 14);
      }
    }
  }
  return image;
}

}  // namespace

bool LooksLikePnm(const std::string& bytes) {
  return bytes.size() >= 3 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6') &&
         (bytes[2] == ' ' || bytes[2] == '\n' || bytes[2] == '\r' || bytes[2] == '\t' ||
          bytes[2] == '#');
}

bool LooksLikePng(const std::string& bytes) {
  return bytes.size() >= 8 &&
         png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) == 0;
}

bool LooksLikeJpeg(const std::string& bytes) {
  return bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
         static_cast<unsigned char>(bytes[1]) == 0xD8 &&
         static_cast<unsigned char>(bytes[2]) == 0xFF;
}

cv::Mat DecodeImage(const std::string& bytes, ImageMode mode, const std::string& what) {
  try {
    if (LooksLikePng(bytes)) return DecodePng(bytes, mode, what);
    if (LooksLikeJpeg(bytes)) return DecodeJpeg(bytes, mode, what);
    if (LooksLikePnm(bytes)) return DecodePnm(bytes, mode, what);
  } catch (const cv::Exception& e) {  // the image's memory (at most kMaxImageBytes)
    throw std::invalid_argument(what + ": cannot be decoded as an image (" + e.err + ")");
  }
  throw std::invalid_argument(what +
                              ": cannot be decoded as an image (not a PNG, JPEG, PPM or PGM)");
}

std::string EncodePng(const cv::Mat& image) {
  const int channels = image.channels();
  const bool eight_bit =
      image.depth() == CV_8U && (channels == 1 || channels == 3 || channels == 4);
  const bool sixteen_bit = image.depth() == CV_16U && (channels == 1 || channels == 3);
  if (image.empty() || (!eight_bit && !sixteen_bit)) {
    throw std::invalid_argument(
        "EncodePng: expects a non-empty 8-bit image with 1, 3 or 4 "
        "channels or a 16-bit one with 1 or 3");
  }
  std::string bytes;
  PngStream s;
  s.out = &bytes;
  PngWriteHandles h;
  h.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s, PngError, PngWarning);
  if (h.png != nullptr) h.info = png_create_info_struct(h.png);
  if (h.png == nullptr || h.info == nullptr) throw std::runtime_error("libpng cannot start");
  if (!EncodePngInto(&h, &s, image)) {
    throw std::runtime_error(std::string("PNG encoding failed (") + s.error + ")");
  }
  return bytes;
}

std::string EncodeJpeg(const cv::Mat& image, int quality) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("EncodeJpeg: expects a non-empty 8-bit image with 1 or 3 channels");
  }
  if (quality < 1 || quality > 100) {
    throw std::invalid_argument("EncodeJpeg: quality " + std::to_string(quality) +
                                " is outside 1-100");
  }
  std::string bytes;
  const auto c = std::make_unique<JpegCompress>();  // its 64 KB block is not for the stack
  c->out = &bytes;
  if (!EncodeJpegInto(c.get(), image, quality)) {
    throw std::runtime_error(std::string("JPEG encoding failed (") + c->error.message + ")");
  }
  return bytes;
}

}  // namespace stereoped::io
