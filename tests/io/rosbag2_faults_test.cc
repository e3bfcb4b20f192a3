// Untrusted rosbag2 input: CDR whose lengths lie, images whose step x height exceeds their data,
// MCAP files cut at every byte or with a chunk that lies about its size, CameraInfo of zeros.
// Each is an error or a skipped frame that names the file and the record, never a crash; and the
// rig read back from the CameraInfo that io/ros_stereo_output.h writes is the rig.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <set>

#include "io/camera_info_rig.h"
#include "io/cdr_reader.h"
#include "io/mcap_reader.h"
#include "io/rig_io.h"
#include "io/ros2_image_msgs.h"
#include "io/ros_stereo_output.h"
#include "io/rosbag2_reader.h"
#include "io/rosbag2_source.h"
#include "tests/io/cdr_test_writer.h"
#include "tests/stereo/bahnhof_fixture.h"
#include "tests/support/test_data.h"

namespace stereoped::io {
namespace {
using testing::CdrTestWriter;
using testing::ImageCdr;

std::string ReadFileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void WriteFileBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool HasText(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every message of the file, then the summary and footer; the error when there is one.
std::string ReadWholeMcap(const std::string& path) {
  try {
    McapReader r(path);
    McapMessage m;
    while (r.Next(&m)) {
    }
    r.ReadToEnd();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Cdr, StringLengthPastTheMessageIsAnError) {
  CdrTestWriter w;
  w.String("Hello, world! 0", 1000);  // says 1000 bytes, holds 16
  try {
    ParseRos2String(w.bytes().data(), w.bytes().size());
    FAIL() << "no error";
  } catch (const CdrError& e) {
    EXPECT_TRUE(HasText(e.what(), "1000")) << e.what();
    EXPECT_TRUE(HasText(e.what(), "at byte 4")) << e.what();
  }
  CdrTestWriter no_nul;
  no_nul.String("abc", 3);  // "abc" without its NUL in the length
  EXPECT_THROW(ParseRos2String(no_nul.bytes().data(), no_nul.bytes().size() - 1), CdrError);
  const uint8_t short_header[2] = {0, 1};
  EXPECT_THROW(CdrReader(short_header, 2), CdrError);
  const uint8_t xcdr2[8] = {0, 7, 0, 0, 1, 0, 0, 0};
  EXPECT_THROW(CdrReader(xcdr2, 8), CdrError);
}

TEST(Cdr, SequenceCountBeyondTheBytesIsAnErrorBeforeAllocating) {
  CdrTestWriter w;
  w.U32(0xFFFFFFFFu);  // 4 G doubles
  CdrReader r(w.bytes().data(), w.bytes().size());
  EXPECT_THROW(r.SequenceCount("d", 8), CdrError);
}

TEST(Ros2Image, DecodesEveryEncodingLittleAndBigEndian) {
  const std::vector<uint8_t> bgr = {10, 20, 30, 40, 50, 60, 0, 0};  // 2x1 and 2 bytes of padding
  for (bool le : {true, false}) {
    const std::vector<uint8_t> cdr = ImageCdr(5, 7, 2, 1, "bgr8", 8, bgr, le);
    const Ros2Image image = ParseRos2Image(cdr.data(), cdr.size());
    EXPECT_EQ(image.header.sec, 5);
    EXPECT_EQ(image.header.nanosec, 7u);
    const cv::Mat m = Ros2ImageToBgr(image);
    ASSERT_EQ(m.size(), cv::Size(2, 1));
    EXPECT_EQ(m.at<cv::Vec3b>(0, 1), cv::Vec3b(40, 50, 60));
  }
  const std::vector<uint8_t> rgba = {1, 2, 3, 255};
  const std::vector<uint8_t> cdr = ImageCdr(0, 0, 1, 1, "rgba8", 4, rgba);
  EXPECT_EQ(Ros2ImageToBgr(ParseRos2Image(cdr.data(), cdr.size())).at<cv::Vec3b>(0, 0),
            cv::Vec3b(3, 2, 1));
  const std::vector<uint8_t> mono = {9};
  const std::vector<uint8_t> cdr_mono = ImageCdr(0, 0, 1, 1, "mono8", 1, mono);
  EXPECT_EQ(Ros2ImageToBgr(ParseRos2Image(cdr_mono.data(), cdr_mono.size())).at<cv::Vec3b>(0, 0),
            cv::Vec3b(9, 9, 9));
}

// A camera's raw mosaic (ROS's bayer_* encodings name the pattern's first 2x2 block): a red
// scene lights only the red sites, and every demosaiced pixel comes out red, whichever pattern.
TEST(Ros2Image, BayerMosaicsOfARedSceneDemosaicToRed) {
  struct Pattern {
    const char* encoding;
    int red_row, red_col;  // the red site in each 2x2 block
  };
  for (const Pattern& p : {Pattern{"bayer_rggb8", 0, 0}, Pattern{"bayer_bggr8", 1, 1},
                           Pattern{"bayer_gbrg8", 1, 0}, Pattern{"bayer_grbg8", 0, 1}}) {
    std::vector<uint8_t> mosaic(8 * 8, 0);
    for (int y = p.red_row; y < 8; y += 2) {
      for (int x = p.red_col; x < 8; x += 2) mosaic[y * 8 + x] = 200;
    }
    const std::vector<uint8_t> cdr = ImageCdr(0, 0, 8, 8, p.encoding, 8, mosaic);
    const cv::Mat bgr = Ros2ImageToBgr(ParseRos2Image(cdr.data(), cdr.size()));
    ASSERT_EQ(bgr.size(), cv::Size(8, 8)) << p.encoding;
    for (int y = 2; y < 6; ++y) {
      for (int x = 2; x < 6; ++x) {
        EXPECT_EQ(bgr.at<cv::Vec3b>(y, x), cv::Vec3b(0, 0, 200))
            << p.encoding << " at " << x << "," << y;
      }
    }
  }
}

TEST(Ros2Image, StepTimesHeightBeyondTheDataIsRefusedBeforeCopying) {
  const std::vector<uint8_t> data(100, 0);
  // 10x10 bgr8 with step 30 needs 300 bytes; the message holds 100.
  std::vector<uint8_t> cdr = ImageCdr(0, 0, 10, 10, "bgr8", 30, data);
  try {
    Ros2ImageToBgr(ParseRos2Image(cdr.data(), cdr.size()));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(HasText(e.what(), "300")) << e.what();
  }
  // Sides whose product overflows 32 bits, a step shorter than a row.
  cdr = ImageCdr(0, 0, 0xFFFFFFFFu, 0xFFFFFFFFu, "bgr8", 0xFFFFFFFFu, data);
  EXPECT_THROW(Ros2ImageToBgr(ParseRos2Image(cdr.data(), cdr.size())), std::invalid_argument);
  cdr = ImageCdr(0, 0, 10, 1, "bgr8", 29, data);
  EXPECT_THROW(Ros2ImageToBgr(ParseRos2Image(cdr.data(), cdr.size())), std::invalid_argument);
  cdr = ImageCdr(0, 0, 2, 2, "mono16", 4, data);
  try {
    Ros2ImageToBgr(ParseRos2Image(cdr.data(), cdr.size()));
    FAIL() << "no error";
  } catch (const UnsupportedEncoding& e) {
    EXPECT_TRUE(HasText(e.what(), "mono16")) << e.what();
    EXPECT_TRUE(HasText(e.what(), "16 bits")) << e.what();
  }
}

// The record boundaries of an MCAP file (walking the records from byte 8 to the footer).
std::vector<size_t> RecordStarts(const std::string& bytes) {
  std::vector<size_t> starts;
  size_t at = 8;
  while (at + 9 <= bytes.size()) {
    starts.push_back(at);
    uint64_t length = 0;
    for (int i = 7; i >= 0; --i) length = (length << 8) | static_cast<uint8_t>(bytes[at + 1 + i]);
    at += 9 + length;
  }
  return starts;
}

// Cut anywhere, the MCAP files are an error naming the file and a record or byte: every cut in
// the magic, the header and the first chunk's start, three bytes either side of every record
// boundary, and every 13th byte between (each cut a file of its own: about 1,100 of them).
TEST(Mcap, TruncatedAnywhereIsAnErrorNamingTheRecord) {
  const std::string rel = "ros2_rosbag2_fixtures/mcap/cdr_test/cdr_test_0.mcap";
  STEREOPED_REQUIRE_DATA(rel);
  const std::string bytes = ReadFileBytes(testing::DataPath(rel));
  std::set<size_t> cuts;
  for (size_t n = 0; n < 128; ++n) cuts.insert(n);
  for (size_t at : RecordStarts(bytes)) {
    for (size_t n = at - 3; n <= at + 3; ++n) cuts.insert(n);
  }
  for (size_t n = 0; n < bytes.size(); n += 13) cuts.insert(n);
  cuts.insert(bytes.size() - 1);
  const std::string path = testing::MakeTempDir("mcap_cut") + "/cut.mcap";
  for (const size_t n : cuts) {
    if (n >= bytes.size()) continue;
    WriteFileBytes(path, bytes.substr(0, n));
    const std::string error = ReadWholeMcap(path);
    ASSERT_FALSE(error.empty()) << "cut at " << n << " read without an error";
    ASSERT_TRUE(HasText(error, path)) << error;
    ASSERT_TRUE(HasText(error, "byte")) << error;
  }
  EXPECT_GT(cuts.size(), 900u);
  WriteFileBytes(path, bytes);
  EXPECT_EQ(ReadWholeMcap(path), "");
}

// The offset of the first Chunk record (walking the records from byte 8).
size_t FirstChunk(const std::string& bytes) {
  size_t at = 8;
  while (at + 9 <= bytes.size()) {
    uint64_t length = 0;
    for (int i = 7; i >= 0; --i) length = (length << 8) | static_cast<uint8_t>(bytes[at + 1 + i]);
    if (bytes[at] == 0x06) return at;
    at += 9 + length;
  }
  return 0;
}

TEST(Mcap, ChunkWhoseUncompressedSizeLiesIsAnError) {
  for (const char* rel : {"ros2_rosbag2_fixtures/mcap/cdr_test/cdr_test_0.mcap",  // uncompressed
                          "ros2_rosbag2_fixtures/mcap/talker/talker.mcap"}) {     // zstd
    SCOPED_TRACE(rel);
    STEREOPED_REQUIRE_DATA(rel);
    std::string bytes = ReadFileBytes(testing::DataPath(rel));
    const size_t chunk = FirstChunk(bytes);
    ASSERT_GT(chunk, 0u);
    const std::string dir = testing::MakeTempDir("mcap_lie");
    // uncompressed_size is the third u64 of the chunk's content.
    for (const uint64_t lie : {uint64_t{1}, uint64_t{1} << 20, ~uint64_t{0}}) {
      std::string bad = bytes;
      for (int i = 0; i < 8; ++i) bad[chunk + 9 + 16 + i] = static_cast<char>(lie >> (8 * i));
      const std::string path = dir + "/lie.mcap";
      WriteFileBytes(path, bad);
      const std::string error = ReadWholeMcap(path);
      EXPECT_TRUE(HasText(error, path + ": record 2 at byte " + std::to_string(chunk) + " (Chunk)"))
          << error;
    }
  }
}

// A rosbag2 sqlite3 bag written here: the images on /l/image_raw and /r/image_raw, CameraInfo
// beside them.
class SqliteBag {
 public:
  explicit SqliteBag(const std::string& path) : path_(path) {
    EXPECT_EQ(sqlite3_open(path.c_str(), &db_), SQLITE_OK);
    Exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
        "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp "
        "INTEGER NOT NULL, data BLOB NOT NULL);"
        "INSERT INTO topics VALUES (1, '/l/image_raw', 'sensor_msgs/msg/Image', 'cdr', ''),"
        "(2, '/r/image_raw', 'sensor_msgs/msg/Image', 'cdr', ''),"
        "(3, '/l/camera_info', 'sensor_msgs/msg/CameraInfo', 'cdr', ''),"
        "(4, '/r/camera_info', 'sensor_msgs/msg/CameraInfo', 'cdr', '');");
  }
  ~SqliteBag() { sqlite3_close(db_); }
  void Add(int topic, int64_t t_ns, const std::vector<uint8_t>& data) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES (?, ?, ?)", -1,
                       &s, nullptr);
    sqlite3_bind_int(s, 1, topic);
    sqlite3_bind_int64(s, 2, t_ns);
    sqlite3_bind_blob(s, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
  }
  void Exec(const char* sql) {
    EXPECT_EQ(sqlite3_exec(db_, sql, nullptr, nullptr, nullptr), SQLITE_OK);
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

std::vector<uint8_t> Gray(int value) {
  return std::vector<uint8_t>(4 * 3 * 3, static_cast<uint8_t>(value));
}

TEST(Rosbag2Source, BadMessageIsASkippedFrameNamingFileRowAndTopic) {
  const std::string path = testing::MakeTempDir("bag_bad") + "/bad.db3";
  {
    SqliteBag bag(path);
    for (int i = 0; i < 4; ++i) {
      const int64_t t = 1000000000LL + i * 100000000LL;
      const uint32_t ns = static_cast<uint32_t>(i * 100000000);
      // Row 3: 20 data bytes where step x height needs 36; row 5: a frame_id length past the
      // message's end.
      std::vector<uint8_t> left =
          ImageCdr(1, ns, 4, 3, "bgr8", 12, i == 1 ? std::vector<uint8_t>(20, 0) : Gray(i));
      if (i == 2) left[4 + 8] = 0x7F;
      bag.Add(1, t, left);
      bag.Add(2, t + 1,
              ImageCdr(1, static_cast<uint32_t>(i * 100000000), 4, 3, "bgr8", 12, Gray(i)));
    }
  }
  auto source = OpenRosbag2(path, "/l/image_raw", "/r/image_raw");
  std::vector<int> frames;
  std::vector<std::string> reasons;
  common::FrameInfo f;
  common::StereoImages images;
  std::string reason;
  for (common::SourceStatus s;
       (s = source->Next(&f, &images, &reason)) != common::SourceStatus::kEnd;) {
    if (s == common::SourceStatus::kFrame) {
      frames.push_back(f.index);
      EXPECT_EQ(images.left.at<cv::Vec3b>(0, 0)[0], images.right.at<cv::Vec3b>(0, 0)[0]);
    } else {
      reasons.push_back(reason);
    }
  }
  // The two bad left images, then their right partners left without one; frames 0 and 1 read.
  EXPECT_EQ(frames, (std::vector<int>{0, 1}));
  ASSERT_EQ(reasons.size(), 4u);
  EXPECT_TRUE(HasText(reasons[0], path + ": messages row 3 (topic /l/image_raw)")) << reasons[0];
  EXPECT_TRUE(HasText(reasons[0], "step x height")) << reasons[0];
  EXPECT_TRUE(HasText(reasons[1], path + ": messages row 5 (topic /l/image_raw)")) << reasons[1];
  EXPECT_TRUE(HasText(reasons[1], "header.frame_id")) << reasons[1];
  EXPECT_TRUE(HasText(reasons[2], "/r/image_raw image at")) << reasons[2];
  EXPECT_TRUE(HasText(reasons[3], "/r/image_raw image at")) << reasons[3];
}

TEST(Rosbag2Source, SixteenBitEncodingIsAnErrorNamingFileTopicAndEncoding) {
  const std::string path = testing::MakeTempDir("bag_16") + "/wide.db3";
  {
    SqliteBag bag(path);
    bag.Add(1, 1, ImageCdr(1, 0, 2, 2, "mono16", 4, std::vector<uint8_t>(8, 0)));
    bag.Add(2, 2, ImageCdr(1, 0, 2, 2, "mono16", 4, std::vector<uint8_t>(8, 0)));
  }
  auto source = OpenRosbag2(path, "/l/image_raw", "/r/image_raw");
  common::FrameInfo f;
  common::StereoImages images;
  std::string reason;
  try {
    source->Next(&f, &images, &reason);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(HasText(e.what(), path + ": messages row 1 (topic /l/image_raw)")) << e.what();
    EXPECT_TRUE(HasText(e.what(), "mono16")) << e.what();
  }
}

TEST(CameraInfoRig, RoundTripOfTheRigsCameraInfoIsTheRig) {
  STEREOPED_REQUIRE_DATA(testing::kBahnhofCalib);
  const calib::StereoRig rig = testing::BahnhofRig();
  const calib::StereoRig back = RigOfStereoCameraInfo(StereoCameraInfoOfRig(rig), "test");
  EXPECT_FALSE(back.rectified);
  EXPECT_EQ(back.image_size, rig.image_size);
  EXPECT_LT(cv::norm(back.left.K - rig.left.K), 1e-9);
  EXPECT_LT(cv::norm(back.right.K - rig.right.K), 1e-9);
  for (int i = 0; i < rig.left.D.cols; ++i) {
    EXPECT_DOUBLE_EQ(back.left.D.at<double>(i), rig.left.D.at<double>(i));
  }
  EXPECT_LT(cv::norm(back.R - rig.R), 1e-9);
  EXPECT_LT(cv::norm(back.t - rig.t), 1e-9);
}

TEST(CameraInfoRig, RectifiedPairGivesARectifiedRig) {
  CameraInfo l, r;
  l.width = r.width = 1241;
  l.height = r.height = 376;
  l.K = r.K = cv::Matx33d(718.856, 0, 607.1928, 0, 718.856, 185.2157, 0, 0, 1);
  l.R = r.R = cv::Matx33d::eye();
  l.D = r.D = std::vector<double>(5, 0.0);
  l.P = cv::Matx34d(718.856, 0, 607.1928, 0, 0, 718.856, 185.2157, 0, 0, 0, 1, 0);
  r.P = l.P;
  r.P(0, 3) = -386.1448;
  const calib::StereoRig rig = RigOfStereoCameraInfo({l, r}, "kitti");
  EXPECT_TRUE(rig.rectified);
  EXPECT_NEAR(rig.baseline_m(), 386.1448 / 718.856, 1e-12);
  EXPECT_NEAR(rig.t[0], -386.1448 / 718.856, 1e-12);
}

TEST(CameraInfoRig, BadCameraInfoIsAClearError) {
  STEREOPED_REQUIRE_DATA(testing::kBahnhofCalib);
  const StereoCameraInfo good = StereoCameraInfoOfRig(testing::BahnhofRig());
  const auto error = [](const StereoCameraInfo& info) {
    try {
      RigOfStereoCameraInfo(info, "BAG");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  StereoCameraInfo zeros;  // a CameraInfo of zeros, as a driver publishes before calibration
  zeros.left.K = zeros.right.K = cv::Matx33d::zeros();
  zeros.left.R = zeros.right.R = cv::Matx33d::zeros();
  zeros.left.P = zeros.right.P = cv::Matx34d::zeros();
  EXPECT_TRUE(HasText(error(zeros), "BAG: left camera_info: image size 0x0")) << error(zeros);
  StereoCameraInfo nan = good;
  nan.right.K(0, 2) = std::nan("");
  EXPECT_TRUE(HasText(error(nan), "BAG: right camera_info: K, R or P holds NaN")) << error(nan);
  StereoCameraInfo sign = good;
  sign.right.P(0, 3) = -sign.right.P(0, 3);
  EXPECT_TRUE(HasText(error(sign), "right camera_info P[3]")) << error(sign);
  StereoCameraInfo left_offset = good;
  left_offset.left.P(0, 3) = 10;
  EXPECT_TRUE(HasText(error(left_offset), "left camera_info P[3]")) << error(left_offset);
  StereoCameraInfo sizes = good;
  sizes.right.width = 320;
  EXPECT_TRUE(HasText(error(sizes), "sizes differ")) << error(sizes);
  StereoCameraInfo d = good;
  d.left.D.resize(3);
  EXPECT_TRUE(HasText(error(d), "D has 3 numbers")) << error(d);
}

TEST(CameraInfoRig, ZerosInTheBagAreAnErrorNamingTheBag) {
  const std::string path = testing::MakeTempDir("bag_zero_info") + "/zeros.db3";
  {
    SqliteBag bag(path);
    bag.Add(1, 1, ImageCdr(1, 0, 4, 3, "bgr8", 12, Gray(1)));
    bag.Add(2, 2, ImageCdr(1, 0, 4, 3, "bgr8", 12, Gray(1)));
    const double z9[9] = {}, z12[12] = {};
    bag.Add(3, 3, testing::CameraInfoCdr(1, 0, 0, {}, z9, z9, z12));
    bag.Add(4, 4, testing::CameraInfoCdr(1, 0, 0, {}, z9, z9, z12));
  }
  try {
    ReadRosbag2Rig(path, "/l/image_raw", "/r/image_raw");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(HasText(e.what(), path + " camera_info (/l/camera_info + /r/camera_info)"))
        << e.what();
    EXPECT_TRUE(HasText(e.what(), "image size 0x0")) << e.what();
  }
}

}  // namespace
}  // namespace stereoped::io
