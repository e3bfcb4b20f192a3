// io/ros1_bag_reader.h on bags rosbag_storage wrote (tests/fuzz/corpus/ros1_bag/two_pairs*.bag:
// two pairs of 4x2 images, mono8 left and bayer_rggb8 right, each camera's CameraInfo, and a
// CompressedImage on /l; written plain, lz4 and bz2), and on broken ones: each a named error,
// never a crash or an allocation of what a length field claims.

#include "io/ros1_bag_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/frame_source.h"
#include "io/ros2_image_msgs.h"
#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

namespace stereoped::io {
namespace {

const std::string kDir = STEREOPED_ROS1_BAGS_DIR;

// `bytes` as DIR/NAME; its path.
std::string Write(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  testing::WriteText(path, bytes);
  return path;
}

TEST(Ros1BagReader, ReadsRosbagsBagsInEveryCompression) {
  std::vector<std::vector<uint8_t>> first_messages;
  for (const char* name :
       {"two_pairs.bag", "two_pairs_lz4.bag", "two_pairs_bz2.bag", "two_pairs_chunk_each.bag"}) {
    SCOPED_TRACE(name);
    Ros1BagReader bag(kDir + "/" + name);
    EXPECT_EQ(bag.topics(), (std::set<std::string>{"/l", "/l/camera_info", "/l/image_raw",
                                                   "/r/camera_info", "/r/image_raw"}));
    const std::vector<Ros1MessageRef> images = bag.Messages({"/l/image_raw", "/r/image_raw"});
    ASSERT_EQ(images.size(), 4u);
    // Time order; the second pair was written right image first, and equal times come back in
    // file order (not by connection, where the left one is connection 0).
    const char* order[] = {"/l/image_raw", "/r/image_raw", "/r/image_raw", "/l/image_raw"};
    for (size_t i = 0; i < images.size(); ++i) {
      const Ros1MessageRef& m = images[i];
      EXPECT_EQ(m.sec, 1 + i / 2);
      const std::string& topic = bag.connections().at(m.conn).topic;
      EXPECT_EQ(topic, order[i]) << i;
      EXPECT_EQ(bag.connections().at(m.conn).type, "sensor_msgs/Image");
      const std::vector<uint8_t> bytes = bag.Read(m);
      const Ros2Image image = ParseRos1Image(bytes.data(), bytes.size());
      EXPECT_EQ(image.width, 4u);
      EXPECT_EQ(image.height, 2u);
      EXPECT_EQ(image.encoding, topic == "/l/image_raw" ? "mono8" : "bayer_rggb8");
      ASSERT_EQ(image.size, 8u);
      EXPECT_EQ(image.data[0], 7 * (i / 2));
      if (i == 0) first_messages.push_back(bytes);
    }
  }
  ASSERT_EQ(first_messages.size(), 4u);
  for (size_t i = 1; i < first_messages.size(); ++i)
    EXPECT_EQ(first_messages[0], first_messages[i]);
}

TEST(Ros1BagReader, TheSourceAndTheRigOfABagRosbagWrote) {
  // One chunk per message: the reader moves from chunk to chunk.
  auto source = OpenBag(kDir + "/two_pairs_chunk_each.bag", "/l/image_raw", "/r/image_raw");
  EXPECT_EQ(source->size(), 2);
  common::FrameInfo info;
  common::StereoImages images;
  std::string reason;
  int frames = 0;
  for (common::SourceStatus s;
       (s = source->Next(&info, &images, &reason)) != common::SourceStatus::kEnd;) {
    ASSERT_EQ(s, common::SourceStatus::kFrame) << reason;
    EXPECT_EQ(images.left.size(), cv::Size(4, 2));
    EXPECT_NEAR(info.timestamp_s, 1.0 + frames, 1e-9);
    ++frames;
  }
  EXPECT_EQ(frames, 2);
  const calib::StereoRig rig =
      ReadBagRig(kDir + "/two_pairs_bz2.bag", "/l/image_raw", "/r/image_raw");
  EXPECT_EQ(rig.image_size, cv::Size(4, 2));
  EXPECT_NEAR(rig.baseline_m(), 0.1, 1e-9);  // P(0,3) = -fx B = -0.5 with fx 5
}

// The fuzzer's first finding with rosbag_storage: a connection record whose header length says
// 2.3 GB made it allocate that much. Our reader names the record and allocates nothing.
TEST(Ros1BagReader, AHeaderLengthBeyondTheFileIsNamedNotAllocated) {
  const std::string path = kDir + "/oom-rosbag-storage-connection-header";
  const std::string msg = testing::InvalidArgumentOf([&] { Ros1BagReader bag(path); });
  EXPECT_NE(msg.find(path + ": not a readable ROS 1 bag (at byte "), std::string::npos) << msg;
  EXPECT_NE(msg.find("a record header of"), std::string::npos) << msg;
}

// Found in review: chunk records nested inside one another's data, all ending where one index
// record starts, made every chunk read the same index again (entries quadratic in the file:
// 6000 x 40000 from 1 MB). The chunks must come one after another.
TEST(Ros1BagReader, NestedChunksAreRefused) {
  const std::string path = kDir + "/nested-chunks";
  const std::string msg = testing::InvalidArgumentOf([&] { Ros1BagReader bag(path); });
  EXPECT_NE(msg.find("lies inside the chunk or index before it"), std::string::npos) << msg;
}

TEST(Ros1BagReader, BrokenBagsAreNamedErrors) {
  const std::string dir = testing::MakeTempDir("ros1-bags");
  const std::string good = testing::ReadText(kDir + "/two_pairs_lz4.bag");
  ASSERT_GT(good.size(), 1000u);
  EXPECT_NE(testing::InvalidArgumentOf([&] {
              Ros1BagReader bag(Write(dir, "text.bag", "not a bag, only a line of text"));
            }).find("does not start with '#ROSBAG V2.0'"),
            std::string::npos);
  // A recording killed before its index: the bag header's index_pos is 0.
  std::string unindexed = good;
  const size_t index_pos_field = unindexed.find("index_pos=");
  ASSERT_NE(index_pos_field, std::string::npos);
  std::memset(&unindexed[index_pos_field + std::strlen("index_pos=")], 0, 8);
  EXPECT_NE(testing::InvalidArgumentOf([&] {
              Ros1BagReader bag(Write(dir, "unindexed.bag", unindexed));
            }).find("run `rosbag reindex` on it"),
            std::string::npos);
  // Cut anywhere: an error at opening, or when a message is read; never a crash.
  for (size_t n = 0; n < good.size(); n += 97) {
    const std::string path = Write(dir, "cut.bag", good.substr(0, n));
    const std::string msg = testing::InvalidArgumentOf([&] {
      Ros1BagReader bag(path);
      for (const Ros1MessageRef& m : bag.Messages(bag.topics())) bag.Read(m);
    });
    EXPECT_NE(msg.find(path), std::string::npos) << n << " bytes: " << msg;
  }
  // Bytes of the chunk's compressed data changed: the bag opens (its index is intact), and
  // reading a message is an error naming the chunk, the same error every time it is read.
  std::string flipped = good;
  const size_t compression_field = flipped.find("compression=lz4");
  ASSERT_NE(compression_field, std::string::npos);
  for (size_t i = 200; i < 260; ++i) flipped[compression_field + i] ^= 0x5a;
  const std::string flipped_path = Write(dir, "flipped.bag", flipped);
  Ros1BagReader flipped_bag(flipped_path);
  const std::vector<Ros1MessageRef> in_chunk = flipped_bag.Messages(flipped_bag.topics());
  ASSERT_GE(in_chunk.size(), 2u);
  const std::string first = testing::InvalidArgumentOf([&] { flipped_bag.Read(in_chunk[0]); });
  EXPECT_NE(first.find(flipped_path + ": the chunk at byte"), std::string::npos) << first;
  EXPECT_NE(first.find("lz4"), std::string::npos) << first;
  EXPECT_EQ(testing::InvalidArgumentOf([&] { flipped_bag.Read(in_chunk[1]); }), first);
  // A chunk whose uncompressed size lies.
  std::string lying = good;
  const size_t size_field = lying.find("size=");
  ASSERT_NE(size_field, std::string::npos);
  ASSERT_LT(size_field, compression_field + 100) << "the chunk header's size field";
  lying[size_field + std::strlen("size=") + 3] = '\x7f';  // about 2 GB
  const std::string path = Write(dir, "lying.bag", lying);
  Ros1BagReader bag(path);
  const std::vector<Ros1MessageRef> all = bag.Messages(bag.topics());
  ASSERT_FALSE(all.empty());
  const std::string msg = testing::InvalidArgumentOf([&] { bag.Read(all.front()); });
  EXPECT_NE(msg.find(path + ": the chunk at byte"), std::string::npos) << msg;
  EXPECT_NE(msg.find("more than the 1073741824 taken"), std::string::npos) << msg;
}

}  // namespace
}  // namespace stereoped::io
