// The ROS 1 bag source on a bag written here with rosbag_storage (no ROS master): Bahnhof pairs as
// sensor_msgs/Image (left, bgr8) and sensor_msgs/CompressedImage (right, PNG), one left image
// without a partner, and the bad inputs a user hits. Pairs come back bit-identical, so the
// pipeline's detections on them equal the folder's.

#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/frame_source.h"
#include "io/image_codec.h"
#include "io/image_file.h"
#include "io/ros2_image_msgs.h"
#include "tests/stereo/bahnhof_fixture.h"
#include "tests/support/test_data.h"

namespace stereoped::io {
namespace {

using stereoped::testing::BahnhofImage;
using stereoped::testing::MakeTempDir;

sensor_msgs::Image RawMessage(const cv::Mat& bgr, double stamp) {
  sensor_msgs::Image m;
  m.header.stamp = ros::Time(stamp);
  m.width = bgr.cols;
  m.height = bgr.rows;
  m.encoding = "bgr8";
  m.step = bgr.cols * 3;
  m.data.assign(bgr.data, bgr.data + bgr.total() * 3);
  return m;
}

sensor_msgs::CompressedImage PngMessage(const cv::Mat& bgr, double stamp) {
  sensor_msgs::CompressedImage m;
  m.header.stamp = ros::Time(stamp);
  m.format = "png";
  const std::string png = io::EncodePng(bgr);
  m.data.assign(png.begin(), png.end());
  return m;
}

using stereoped::testing::InvalidArgumentOf;

TEST(BagSource, PairsByStampAndSkipsTheUnmatched) {
  STEREOPED_REQUIRE_DATA(stereoped::testing::kBahnhofCalib);
  const std::string bag_path = MakeTempDir("bag") + "/bahnhof.bag";
  std::vector<cv::Mat> left, right;
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    for (int f = 0; f < 3; ++f) {
      left.push_back(io::ReadImage(BahnhofImage(f, 0)));
      right.push_back(io::ReadImage(BahnhofImage(f, 1)));
      const double t = 100.0 + 0.1 * f;
      // The right image 2 ms after the left one, as two unsynchronised drivers stamp them.
      bag.write("/stereo/left/image_raw", ros::Time(t), RawMessage(left.back(), t));
      bag.write("/stereo/right/image_raw/compressed", ros::Time(t + 0.002),
                PngMessage(right.back(), t + 0.002));
      if (f == 0) {  // a left image whose right one was dropped
        bag.write("/stereo/left/image_raw", ros::Time(t + 0.05), RawMessage(left.back(), t + 0.05));
      }
    }
  }
  auto source = OpenBag(bag_path, "/stereo/left/image_raw", "/stereo/right/image_raw/compressed");
  common::FrameInfo info;
  common::StereoImages images;
  std::string reason;
  int frames = 0, skipped = 0;
  for (common::SourceStatus s;
       (s = source->Next(&info, &images, &reason)) != common::SourceStatus::kEnd;) {
    if (s == common::SourceStatus::kSkip) {
      ++skipped;
      EXPECT_NE(reason.find("has no partner within"), std::string::npos) << reason;
      EXPECT_NE(reason.find(bag_path), std::string::npos) << reason;
      // Named by the pair it fell before (frame 1) and its own stamp, not by the last pair.
      EXPECT_EQ(info.index, 1);
      EXPECT_NEAR(info.timestamp_s, 100.05, 1e-6);
      continue;
    }
    ASSERT_LT(frames, 3);
    EXPECT_EQ(info.index, frames);
    EXPECT_TRUE(info.source_time);
    EXPECT_NEAR(info.timestamp_s, 100.0 + 0.1 * frames, 1e-6);
    EXPECT_EQ(cv::norm(images.left, left[frames], cv::NORM_INF), 0) << "frame " << frames;
    EXPECT_EQ(cv::norm(images.right, right[frames], cv::NORM_INF), 0) << "frame " << frames;
    ++frames;
  }
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(skipped, 1);
  // A tolerance below the 2 ms offset pairs nothing.
  auto strict =
      OpenBag(bag_path, "/stereo/left/image_raw", "/stereo/right/image_raw/compressed", 0.001);
  int strict_frames = 0;
  for (common::SourceStatus s;
       (s = strict->Next(&info, &images, &reason)) != common::SourceStatus::kEnd;) {
    strict_frames += s == common::SourceStatus::kFrame;
  }
  EXPECT_EQ(strict_frames, 0);
  // Rewind (--repeat) starts over; first/last select by pair index.
  EXPECT_TRUE(source->Rewind());
  EXPECT_EQ(source->Next(&info, &images, &reason), common::SourceStatus::kFrame);
  EXPECT_EQ(info.index, 0);
  auto second = OpenBag(bag_path, "/stereo/left/image_raw", "/stereo/right/image_raw/compressed",
                        0.005, 1, 1);
  while (second->Next(&info, &images, &reason) == common::SourceStatus::kSkip) {
  }
  EXPECT_EQ(info.index, 1);
  EXPECT_EQ(cv::norm(images.left, left[1], cv::NORM_INF), 0);
}

TEST(BagSource, BadBagsNameTheFileAndTheProblem) {
  const std::string dir = MakeTempDir("bad-bags");
  EXPECT_NE(InvalidArgumentOf([&] {
              OpenBag(dir + "/none.bag", "/l", "/r");
            }).find(dir + "/none.bag: no such file"),
            std::string::npos);
  stereoped::testing::WriteText(dir + "/text.bag", "not a bag at all");
  EXPECT_NE(InvalidArgumentOf([&] {
              OpenBag(dir + "/text.bag", "/l", "/r");
            }).find(dir + "/text.bag: not a readable ROS 1 bag"),
            std::string::npos);
  { rosbag::Bag empty(dir + "/empty.bag", rosbag::bagmode::Write); }
  EXPECT_NE(InvalidArgumentOf([&] {
              OpenBag(dir + "/empty.bag", "/l", "/r");
            }).find("no topic /l in the bag (it has: no topics at all)"),
            std::string::npos);
  {
    rosbag::Bag bag(dir + "/one.bag", rosbag::bagmode::Write);
    bag.write("/cam/left", ros::Time(1.0), RawMessage(cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), 1.0));
  }
  const std::string msg =
      InvalidArgumentOf([&] { OpenBag(dir + "/one.bag", "/cam/left", "/cam/right"); });
  EXPECT_NE(msg.find("no topic /cam/right in the bag (it has: /cam/left)"), std::string::npos)
      << msg;
}

// A message in ROS 1's serialization, by roscpp: what a bag stores.
template <class M>
std::vector<uint8_t> Serialized(const M& m) {
  std::vector<uint8_t> bytes(ros::serialization::serializationLength(m));
  ros::serialization::OStream out(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::serialize(out, m);
  return bytes;
}

std::string CdrErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const CdrError& e) {
    return e.what();
  }
  return "no error";
}

// The bag source reads its messages' bytes with our checked parser, not roscpp's instantiate:
// it reads what roscpp writes, field for field, and a length that does not fit is an error
// naming the field before anything is allocated (roscpp would size the array first).
TEST(BagSource, ReadsRoscppsBytesAndRefusesLengthsThatDoNotFit) {
  sensor_msgs::Image image = RawMessage(cv::Mat(2, 3, CV_8UC3, cv::Scalar(1, 2, 3)), 1.25);
  image.header.seq = 7;
  image.header.frame_id = "stereo_left";
  image.step = 10;           // a padded row
  image.data.assign(20, 9);  // two rows of 10 bytes
  const std::vector<uint8_t> image_bytes = Serialized(image);
  const Ros2Image parsed = ParseRos1Image(image_bytes.data(), image_bytes.size());
  EXPECT_EQ(parsed.header.frame_id, "stereo_left");
  EXPECT_DOUBLE_EQ(parsed.header.stamp_s(), 1.25);
  EXPECT_EQ(parsed.width, 3u);
  EXPECT_EQ(parsed.height, 2u);
  EXPECT_EQ(parsed.encoding, "bgr8");
  EXPECT_EQ(parsed.step, 10u);
  ASSERT_EQ(parsed.size, 20u);
  EXPECT_EQ(std::memcmp(parsed.data, image.data.data(), 20), 0);
  const cv::Mat bgr = Ros2ImageToBgr(parsed);
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 2), cv::Vec3b(9, 9, 9));

  sensor_msgs::CompressedImage png = PngMessage(cv::Mat(2, 2, CV_8UC3, cv::Scalar(4, 5, 6)), 2.0);
  const std::vector<uint8_t> png_bytes = Serialized(png);
  const Ros2CompressedImage parsed_png =
      ParseRos1CompressedImage(png_bytes.data(), png_bytes.size());
  EXPECT_EQ(parsed_png.format, "png");
  EXPECT_EQ(Ros2CompressedImageToBgr(parsed_png).at<cv::Vec3b>(1, 1), cv::Vec3b(4, 5, 6));

  sensor_msgs::CameraInfo info;
  info.width = 640;
  info.height = 480;
  info.distortion_model = "plumb_bob";
  info.D = {-0.1, 0.01, 0.001, 0.002, 0.0};
  for (int i = 0; i < 9; ++i) info.K[i] = i + 0.5;
  for (int i = 0; i < 9; ++i) info.R[i] = -i;
  for (int i = 0; i < 12; ++i) info.P[i] = 10 * i;
  info.roi.do_rectify = true;
  const std::vector<uint8_t> info_bytes = Serialized(info);
  const CameraInfo c = ParseRos1CameraInfo(info_bytes.data(), info_bytes.size()).info;
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.distortion_model, "plumb_bob");
  EXPECT_EQ(c.D, info.D);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(c.K.val[i], info.K[i]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(c.R.val[i], info.R[i]);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(c.P.val[i], info.P[i]);

  // The image's data length (the u32 before its bytes) set to 4 GB - 16.
  std::vector<uint8_t> long_data = image_bytes;
  const size_t data_length_at = long_data.size() - 20 - 4;
  const uint32_t huge = 0xFFFFFFF0u;
  std::memcpy(long_data.data() + data_length_at, &huge, 4);
  EXPECT_NE(CdrErrorOf([&] { ParseRos1Image(long_data.data(), long_data.size()); })
                .find("ROS 1 message: data at byte " + std::to_string(data_length_at + 4) + " of " +
                      std::to_string(long_data.size()) + ": a sequence of 4294967280"),
            std::string::npos);
  // CameraInfo's D count set so that 8 bytes each overflow 32 bits (roscpp copies 8 bytes of a
  // 2^29 + 1 element array).
  std::vector<uint8_t> long_d = info_bytes;
  const size_t d_count_at = 12 + 4 + info.header.frame_id.size() + 8 + 4 + 9;
  uint32_t count = 0;
  std::memcpy(&count, long_d.data() + d_count_at, 4);
  ASSERT_EQ(count, 5u);  // the offset is D's count
  const uint32_t wraps = (1u << 29) + 1;
  std::memcpy(long_d.data() + d_count_at, &wraps, 4);
  EXPECT_NE(CdrErrorOf([&] {
              ParseRos1CameraInfo(long_d.data(), long_d.size());
            }).find("ROS 1 message: d at byte"),
            std::string::npos);
  // Cut anywhere, each message is an error, never a crash or a read past its end (CameraInfo's
  // last 25 bytes, binning and roi, are not read: a rig needs none of them).
  for (const std::vector<uint8_t>* bytes : {&image_bytes, &png_bytes, &info_bytes}) {
    const size_t unread = bytes == &info_bytes ? 25 : 0;
    for (size_t n = 0; n + unread < bytes->size(); ++n) {
      const std::vector<uint8_t> cut(bytes->begin(), bytes->begin() + n);
      EXPECT_NE(CdrErrorOf([&] {
                  if (bytes == &image_bytes) ParseRos1Image(cut.data(), cut.size());
                  if (bytes == &png_bytes) ParseRos1CompressedImage(cut.data(), cut.size());
                  if (bytes == &info_bytes) ParseRos1CameraInfo(cut.data(), cut.size());
                }),
                "no error")
          << n << " of " << bytes->size() << " bytes";
    }
  }
}

// An image message whose step does not fit its data is a skipped frame that names the topic and
// the sizes; the next pair is read.
TEST(BagSource, AnImageThatDoesNotFitItsDataIsASkippedFrame) {
  const std::string bag_path = MakeTempDir("bag-bad-image") + "/bad.bag";
  const cv::Mat bgr(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    sensor_msgs::Image bad = RawMessage(bgr, 1.0);
    bad.step = 100;  // 4 rows of 100 bytes, from 48 bytes
    bag.write("/l", ros::Time(1.0), bad);
    bag.write("/r", ros::Time(1.0), RawMessage(bgr, 1.0));
    bag.write("/l", ros::Time(2.0), RawMessage(bgr, 2.0));
    bag.write("/r", ros::Time(2.0), RawMessage(bgr, 2.0));
  }
  auto source = OpenBag(bag_path, "/l", "/r");
  common::FrameInfo info;
  common::StereoImages images;
  std::string reason;
  std::vector<std::string> reasons;
  int frames = 0;
  for (common::SourceStatus s;
       (s = source->Next(&info, &images, &reason)) != common::SourceStatus::kEnd;) {
    if (s == common::SourceStatus::kSkip) reasons.push_back(reason);
    if (s == common::SourceStatus::kFrame) ++frames;
  }
  EXPECT_EQ(frames, 1);
  ASSERT_FALSE(reasons.empty());
  EXPECT_NE(reasons.front().find(bag_path + ": /l message at 1"), std::string::npos)
      << reasons.front();
  EXPECT_NE(reasons.front().find("step x height = 400 bytes, the message holds 48"),
            std::string::npos)
      << reasons.front();
}

// A 16-bit topic would skip every pair: the source stops with an error naming the bag, the topic
// and the encoding, as a rosbag2 bag's does.
TEST(BagSource, SixteenBitEncodingIsAnErrorNamingFileTopicAndEncoding) {
  const std::string bag_path = MakeTempDir("bag-16") + "/wide.bag";
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    sensor_msgs::Image wide;
    wide.header.stamp = ros::Time(1.0);
    wide.width = 2;
    wide.height = 2;
    wide.encoding = "mono16";
    wide.step = 4;
    wide.data.assign(8, 0);
    bag.write("/l", ros::Time(1.0), wide);
    bag.write("/r", ros::Time(1.01), wide);  // after the left one in the bag's order
  }
  auto source = OpenBag(bag_path, "/l", "/r");
  common::FrameInfo info;
  common::StereoImages images;
  std::string reason;
  const std::string msg = InvalidArgumentOf([&] { source->Next(&info, &images, &reason); });
  EXPECT_NE(msg.find(bag_path + ": /l: encoding 'mono16'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace stereoped::io
