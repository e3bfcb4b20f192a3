#pragma once
// PNG and JPEG in memory, over libpng and libjpeg-turbo directly, and 8-bit binary PPM / PGM
// (P6 / P5, the MIT pedestrian crops). OpenCV's imgcodecs module does
// the same through the same two libraries, but linking it loads GDAL, GDCM and OpenEXR, about
// 120 shared libraries, into every process: 0.2 s per start under the sanitizers, 0.1 s in
// Release, for formats stereoped never reads.
//
// Decoding makes the calls cv::imdecode makes (OpenCV 4.6), so the pixels are the same
// (tests/io/image_codec_test.cc compares them), with two differences:
// - EXIF orientation is not applied: a rig's calibration is for the sensor's own pixel layout;
// - a JPEG whose data ends before its last two rows of 8x8 (or 16x16) blocks is an error
//   (OpenCV returns it padded with grey);
// - only these formats: another (BMP, TIFF, WebP) is an error that names the ones read.

#include <opencv2/core.hpp>
#include <string>

namespace stereoped::io {

enum class ImageMode {
  kColor,      // 8-bit BGR (like cv::IMREAD_COLOR): grey replicated, alpha dropped, 16 bit cut to 8
  kGray,       // 8-bit, one channel (cv::IMREAD_GRAYSCALE)
  kUnchanged,  // the file's depth (8 or 16 bit) and channels: 1, 3 (BGR) or 4 (BGRA)
};

// True when `bytes` start like a PNG, a JPEG, or a binary PPM / PGM file.
bool LooksLikePng(const std::string& bytes);
bool LooksLikeJpeg(const std::string& bytes);
bool LooksLikePnm(const std::string& bytes);

// Decodes a whole PNG, JPEG or 8-bit binary PPM / PGM file held in `bytes`. Throws
// std::invalid_argument starting with "<what>: " when it is none of them, or is truncated or
// corrupt.
cv::Mat DecodeImage(const std::string& bytes, ImageMode mode, const std::string& what);

// PNG of an 8-bit image with 1, 3 (BGR) or 4 (BGRA) channels, or a 16-bit one with 1 or 3:
// OpenCV's default settings (sub filter, zlib level 1, RLE). Throws std::invalid_argument for
// another type.
std::string EncodePng(const cv::Mat& image);

// Baseline JPEG of an 8-bit image with 1 or 3 (BGR) channels; `quality` 1-100 (95 is OpenCV's
// default). Throws std::invalid_argument for another type or quality.
std::string EncodeJpeg(const cv::Mat& image, int quality = 95);

}  // namespace stereoped::io
