// io/image_codec.h against OpenCV's own codecs: this test alone links imgcodecs, to compare the
// two on a sample of the shared data's PNGs, JPEGs and PPMs, and the PNG variants
// (16-bit, alpha, 1-bit grey) OpenCV can write.

#include "io/image_codec.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/text_file.h"
#include "io/rig_io.h"
#include "tests/support/test_data.h"

namespace stereoped::io {
namespace {
namespace fs = std::filesystem;

std::string Bytes(const std::vector<uchar>& v) { return std::string(v.begin(), v.end()); }

int CvFlags(ImageMode mode) {
  switch (mode) {
    case ImageMode::kColor:
      return cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION;
    case ImageMode::kGray:
      return cv::IMREAD_GRAYSCALE | cv::IMREAD_IGNORE_ORIENTATION;
    case ImageMode::kUnchanged:
      return cv::IMREAD_UNCHANGED;
  }
  return cv::IMREAD_COLOR;
}

// Same type, size and every value as cv::imdecode, in all three modes.
void ExpectSameAsOpenCv(const std::string& bytes, const std::string& what) {
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  for (const ImageMode mode : {ImageMode::kColor, ImageMode::kGray, ImageMode::kUnchanged}) {
    const cv::Mat theirs = cv::imdecode(raw, CvFlags(mode));
    ASSERT_FALSE(theirs.empty()) << what;
    const cv::Mat ours = DecodeImage(bytes, mode, what);
    ASSERT_EQ(ours.type(), theirs.type()) << what << " mode " << static_cast<int>(mode);
    ASSERT_EQ(ours.size(), theirs.size()) << what;
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0)
        << what << " mode " << static_cast<int>(mode);
  }
}

std::vector<std::string> FilesEndingIn(const std::string& root, const std::string& ext) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file() && e.path().extension() == ext) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

cv::Mat Pattern(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  cv::randu(m, 0, type == CV_16UC1 || type == CV_16UC3 || type == CV_16UC4 ? 65536 : 256);
  return m;
}

std::string WhatFails(const std::string& bytes) {
  try {
    DecodeImage(bytes, ImageMode::kColor, "x.img");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(ImageCodec, PngsOfTheDataDecodeAsOpenCvDecodesThem) {
  STEREOPED_REQUIRE_DATA("eth_bahnhof/stereo_pairs");
  const std::vector<std::string> pngs = FilesEndingIn(testing::DataRoot(), ".png");
  ASSERT_GE(pngs.size(), 50u);
  int sixteen_bit = 0;
  // Every 4th, sorted by path: each dataset's frames, and KITTI's 16-bit disparity maps.
  for (size_t i = 0; i < pngs.size(); i += 4) {
    const std::string& path = pngs[i];
    const std::string bytes = common::ReadTextFile(path);
    ExpectSameAsOpenCv(bytes, path);
    sixteen_bit += DecodeImage(bytes, ImageMode::kUnchanged, path).depth() == CV_16U;
  }
  EXPECT_GE(sixteen_bit, 3) << "the KITTI disparity maps are 16-bit";
}

TEST(ImageCodec, PpmsOfTheDataDecodeAsOpenCvDecodesThem) {
  STEREOPED_REQUIRE_DATA("mit_pedestrian_crops");
  const std::vector<std::string> ppms = FilesEndingIn(testing::DataRoot(), ".ppm");
  ASSERT_GE(ppms.size(), 20u);
  for (size_t i = 0; i < ppms.size(); i += 16)
    ExpectSameAsOpenCv(common::ReadTextFile(ppms[i]), ppms[i]);
  // And a grey one, written by OpenCV.
  std::vector<uchar> pgm;
  ASSERT_TRUE(cv::imencode(".pgm", Pattern(19, 23, CV_8UC1), pgm));
  ExpectSameAsOpenCv(Bytes(pgm), "pgm");
  const std::string ppm = common::ReadTextFile(ppms.front());
  EXPECT_NE(WhatFails(ppm.substr(0, ppm.size() - 1)).find("(the file ends early (truncated))"),
            std::string::npos);
}

TEST(ImageCodec, JpegsOfTheDataDecodeAsOpenCvDecodesThem) {
  STEREOPED_REQUIRE_DATA("opencv_samples");
  const std::vector<std::string> jpgs = FilesEndingIn(testing::DataRoot(), ".jpg");
  ASSERT_GE(jpgs.size(), 20u);
  // Every 16th: the calibration boards, the aloe pair and crops of several datasets.
  for (size_t i = 0; i < jpgs.size(); i += 16)
    ExpectSameAsOpenCv(common::ReadTextFile(jpgs[i]), jpgs[i]);
}

TEST(ImageCodec, PngVariantsDecodeAsOpenCvDecodesThem) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    std::vector<uchar> png;
    ASSERT_TRUE(cv::imencode(".png", Pattern(37, 53, type), png));
    ExpectSameAsOpenCv(Bytes(png), "type " + std::to_string(type));
  }
  // 1-bit grey (OpenCV writes it on request; grey + alpha, palettes and interlacing it cannot
  // write, so only the real files above cover what the data holds of them).
  std::vector<uchar> bilevel;
  cv::Mat bits = Pattern(16, 24, CV_8UC1) > 128;
  ASSERT_TRUE(cv::imencode(".png", bits, bilevel, {cv::IMWRITE_PNG_BILEVEL, 1}));
  ExpectSameAsOpenCv(Bytes(bilevel), "1-bit grey");
  EXPECT_EQ(cv::norm(DecodeImage(Bytes(bilevel), ImageMode::kGray, "1-bit"), bits, cv::NORM_INF),
            0.0);
}

// A PNG chunk: length, type, data, CRC.
std::string Chunk(const std::string& type, const std::string& data) {
  std::string out;
  for (const int shift : {24, 16, 8, 0}) out += static_cast<char>((data.size() >> shift) & 0xff);
  const std::string body = type + data;
  out += body;
  const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size());
  for (const int shift : {24, 16, 8, 0}) out += static_cast<char>((crc >> shift) & 0xff);
  return out;
}

// An 8-bit RGB PNG of `bgr` with row v filtered by type v % 5 (none, sub, up, average, Paeth),
// its data split into IDAT chunks of `chunk` bytes, and an ancillary chunk before them.
std::string PngWithEveryFilter(const cv::Mat& bgr, size_t chunk) {
  const int w = bgr.cols, h = bgr.rows, stride = 3 * w;
  std::string header;
  for (const uint32_t v : {static_cast<uint32_t>(w), static_cast<uint32_t>(h)}) {
    for (const int shift : {24, 16, 8, 0}) header += static_cast<char>((v >> shift) & 0xff);
  }
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, not interlaced
  std::vector<uint8_t> prior(stride, 0), raw;
  for (int v = 0; v < h; ++v) {
    std::vector<uint8_t> rgb(stride);
    for (int u = 0; u < w; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      rgb[3 * u] = p[2];
      rgb[3 * u + 1] = p[1];
      rgb[3 * u + 2] = p[0];
    }
    const int filter = v % 5;
    raw.push_back(static_cast<uint8_t>(filter));
    for (int k = 0; k < stride; ++k) {
      const int a = k >= 3 ? rgb[k - 3] : 0, b = prior[k], c = k >= 3 ? prior[k - 3] : 0;
      const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
      const int predictor[5] = {0, a, b, (a + b) / 2, pa <= pb && pa <= pc ? a : pb <= pc ? b : c};
      raw.push_back(static_cast<uint8_t>(rgb[k] - predictor[filter]));
    }
    prior = rgb;
  }
  uLongf size = compressBound(raw.size());
  std::string deflated(size, '\0');
  EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(deflated.data()), &size, raw.data(), raw.size(), 6),
            Z_OK);
  deflated.resize(size);
  std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + Chunk("IHDR", header) +
                    Chunk("tEXt", std::string("Comment\0every filter", 20));
  for (size_t at = 0; at < deflated.size(); at += chunk) {
    png += Chunk("IDAT", deflated.substr(at, chunk));
  }
  return png + Chunk("IEND", "");
}

// The 8-bit RGB files the frame loop reads take a faster path (io/png_fast_path.h): every filter
// type, widths that leave the last pixel at the row's end, data across many IDAT chunks; and
// what it finds amiss goes to libpng, which says what is wrong, as before.
TEST(ImageCodec, RgbPngsWithEveryFilterDecodeAsOpenCvDecodesThem) {
  for (const cv::Size size :
       {cv::Size(37, 23), cv::Size(1, 7), cv::Size(2, 5), cv::Size(640, 11)}) {
    const cv::Mat image = Pattern(size.height, size.width, CV_8UC3);
    for (const size_t chunk : {size_t{7}, size_t{1} << 20}) {
      ExpectSameAsOpenCv(
          PngWithEveryFilter(image, chunk),
          "every filter " + std::to_string(size.width) + "x" + std::to_string(size.height));
    }
    // Smooth content, where the predictors matter more than the noise.
    cv::Mat smooth;
    cv::GaussianBlur(image, smooth, cv::Size(5, 5), 3);
    const std::string png = PngWithEveryFilter(smooth, 4096);
    EXPECT_EQ(cv::norm(DecodeImage(png, ImageMode::kColor, "smooth"), smooth, cv::NORM_INF), 0.0);
  }
  const std::string good = PngWithEveryFilter(Pattern(23, 37, CV_8UC3), 64);
  const size_t data = good.find("IDAT") + 4;
  std::string bad_crc = good;
  bad_crc[data + 10] = static_cast<char>(bad_crc[data + 10] ^ 0x40);
  EXPECT_NE(WhatFails(bad_crc).find("cannot be decoded as a PNG image"), std::string::npos);
  EXPECT_NE(WhatFails(good.substr(0, good.size() - 30)).find("cannot be decoded"),
            std::string::npos)
      << "truncated";
}

TEST(ImageCodec, EncodedPngsReadBackExactlyInOpenCv) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
    const cv::Mat image = Pattern(29, 41, type);
    const std::string png = EncodePng(image);
    const cv::Mat back =
        cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8U, const_cast<char*>(png.data())),
                     cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), type);
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << type;
  }
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_32F)), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_16UC4)), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat()), std::invalid_argument);
}

TEST(ImageCodec, EncodedJpegsAreNearTheImageAndReadLikeOpenCv) {
  STEREOPED_REQUIRE_DATA("eth_bahnhof/stereo_pairs/image_00000001_0.png");
  const cv::Mat photo = DecodeImage(
      common::ReadTextFile(testing::DataPath("eth_bahnhof/stereo_pairs/image_00000001_0.png")),
      ImageMode::kColor, "bahnhof");
  for (const cv::Mat& image : {photo, [&] {
                                 cv::Mat g;
                                 cv::extractChannel(photo, g, 1);
                                 return g;
                               }()}) {
    const std::string jpg = EncodeJpeg(image, 95);
    ASSERT_TRUE(LooksLikeJpeg(jpg));
    ExpectSameAsOpenCv(jpg, "encoded jpeg");
    // Quality 95 on a real photograph: a mean error of about one grey level.
    const cv::Mat back = DecodeImage(jpg, ImageMode::kUnchanged, "encoded jpeg");
    ASSERT_EQ(back.type(), image.type());
    EXPECT_LT(
        cv::norm(back, image, cv::NORM_L1) / static_cast<double>(image.total() * image.channels()),
        2.0);
  }
  EXPECT_THROW(EncodeJpeg(photo, 0), std::invalid_argument);
  EXPECT_THROW(EncodeJpeg(cv::Mat(4, 4, CV_16UC1), 90), std::invalid_argument);
}

// A PNG whose IHDR claims width x height, with a correct CRC so that only the size is wrong.
std::string PngClaiming(std::string png, uint32_t width, uint32_t height) {
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<char>(width >> (24 - 8 * i));
    png[20 + i] = static_cast<char>(height >> (24 - 8 * i));
  }
  const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17);
  for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
  return png;
}

TEST(ImageCodec, DamagedFilesAreErrorsThatSayWhat) {
  const std::string png = EncodePng(Pattern(64, 64, CV_8UC3));
  const std::string jpg = EncodeJpeg(Pattern(64, 64, CV_8UC3), 90);
  EXPECT_EQ(WhatFails(png.substr(0, png.size() / 2)),
            "x.img: cannot be decoded as a PNG image (the file ends early (truncated))");
  EXPECT_EQ(WhatFails(jpg.substr(0, jpg.size() / 2)),
            "x.img: cannot be decoded as a JPEG image (the file ends early (truncated))");
  EXPECT_EQ(WhatFails("GIF89a......"),
            "x.img: cannot be decoded as an image (not a PNG, JPEG, PPM or PGM)");
  EXPECT_EQ(WhatFails(""), "x.img: cannot be decoded as an image (not a PNG, JPEG, PPM or PGM)");
  // A JPEG without only its end marker is whole (the decoder reads ahead of the last blocks).
  ASSERT_EQ(jpg.substr(jpg.size() - 2), "\xff\xd9");
  EXPECT_EQ(cv::norm(DecodeImage(jpg.substr(0, jpg.size() - 2), ImageMode::kColor, "no EOI"),
                     DecodeImage(jpg, ImageMode::kColor, "whole"), cv::NORM_INF),
            0.0);
  // PPM headers: a number too long for any image, a sample glued to the maximum value.
  EXPECT_NE(WhatFails("P6 123456789012 2 255\n" + std::string(64, 'x')).find("a damaged header"),
            std::string::npos);
  EXPECT_NE(WhatFails("P6 2 2 255x" + std::string(12, 'x')).find("a damaged header"),
            std::string::npos);
  EXPECT_EQ(WhatFails("P6 2 2 # a comment\r255\n" + std::string(12, 'x')), "no error");
  // A flipped byte in the image data: zlib's or the chunk's check fails.
  std::string flipped = png;
  flipped[png.size() / 2] = static_cast<char>(flipped[png.size() / 2] ^ 0x5a);
  EXPECT_NE(WhatFails(flipped).find("x.img: cannot be decoded as a PNG image ("), std::string::npos)
      << WhatFails(flipped);
  // A header claiming 60000 x 60000 RGB (10 GB) is refused before any allocation.
  EXPECT_NE(WhatFails(PngClaiming(png, 60000, 60000)).find("larger than the 1 GiB"),
            std::string::npos)
      << WhatFails(PngClaiming(png, 60000, 60000));
  EXPECT_EQ(WhatFails(PngClaiming(png, 64, 64)), "no error") << "the CRC helper itself";
}

}  // namespace
}  // namespace stereoped::io
