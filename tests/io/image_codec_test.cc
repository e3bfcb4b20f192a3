// io/image_codec.h against OpenCV's own codecs: this test alone links imgcodecs, to compare the
// two on a sample of the shared data's PNGs, JPEGs and PPMs, and the PNG variants
// (16-bit, alpha, 1-bit grey) OpenCV can write.

#include "io/image_codec.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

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
    const std::string bytes = ReadTextFile(path);
    ExpectSameAsOpenCv(bytes, path);
    sixteen_bit += DecodeImage(bytes, ImageMode::kUnchanged, path).depth() == CV_16U;
  }
  EXPECT_GE(sixteen_bit, 3) << "the KITTI disparity maps are 16-bit";
}

TEST(ImageCodec, PpmsOfTheDataDecodeAsOpenCvDecodesThem) {
  STEREOPED_REQUIRE_DATA("mit_pedestrian_crops");
  const std::vector<std::string> ppms = FilesEndingIn(testing::DataRoot(), ".ppm");
  ASSERT_GE(ppms.size(), 20u);
  for (size_t i = 0; i < ppms.size(); i += 16) ExpectSameAsOpenCv(ReadTextFile(ppms[i]), ppms[i]);
  // And a grey one, written by OpenCV.
  std::vector<uchar> pgm;
  ASSERT_TRUE(cv::imencode(".pgm", Pattern(19, 23, CV_8UC1), pgm));
  ExpectSameAsOpenCv(Bytes(pgm), "pgm");
  const std::string ppm = ReadTextFile(ppms.front());
  EXPECT_NE(WhatFails(ppm.substr(0, ppm.size() - 1)).find("(the file ends early (truncated))"),
            std::string::npos);
}

TEST(ImageCodec, JpegsOfTheDataDecodeAsOpenCvDecodesThem) {
  STEREOPED_REQUIRE_DATA("opencv_samples");
  const std::vector<std::string> jpgs = FilesEndingIn(testing::DataRoot(), ".jpg");
  ASSERT_GE(jpgs.size(), 20u);
  // Every 16th: the calibration boards, the aloe pair and crops of several datasets.
  for (size_t i = 0; i < jpgs.size(); i += 16) ExpectSameAsOpenCv(ReadTextFile(jpgs[i]), jpgs[i]);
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
  const cv::Mat photo =
      DecodeImage(ReadTextFile(testing::DataPath("eth_bahnhof/stereo_pairs/image_00000001_0.png")),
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
