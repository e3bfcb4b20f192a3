// The MCAP writer and the ROS 2 message encoders of `run --mcap`, read back by this project's own
// readers (io/mcap_reader.h, io/cdr_reader.h, io/ros2_image_msgs.h): every record, count, CRC and
// field; what a killed writer leaves; the schema texts laid out as rosbag2 lays them out.
// tests/ros2/outside_mcap_test.sh reads a whole run with an outside reader and decoder.

#include "io/mcap_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "io/cdr_reader.h"
#include "io/cdr_writer.h"
#include "io/mcap_reader.h"
#include "io/ros2_image_msgs.h"
#include "io/ros2_output_msgs.h"
#include "tests/support/test_data.h"

namespace stereoped::io {
namespace {

std::vector<uint8_t> Payload(int n, int seed) {
  std::vector<uint8_t> p(n);
  for (int i = 0; i < n; ++i) p[i] = static_cast<uint8_t>(seed * 31 + i * 7);
  return p;
}

struct Sent {
  uint16_t channel;
  uint64_t time_ns;
  std::vector<uint8_t> data;
};

TEST(McapWriter, EveryRecordReadsBackWithItsCountsAndCrcs) {
  const std::string path = testing::MakeTempDir("mcap_writer") + "/run.mcap";
  std::vector<Sent> sent;
  uint16_t image = 0, text = 0;
  {
    McapWriterOptions options;
    options.library = "stereoped test";
    options.chunk_bytes = 4096;  // several chunks without a Flush, one more at each Flush
    McapWriter w(path, options);
    const uint16_t s1 = w.AddSchema("sensor_msgs/msg/Image", "ros2msg", "uint8[] data\n");
    const uint16_t s2 = w.AddSchema("std_msgs/msg/String", "ros2msg", "string data\n");
    EXPECT_EQ(s1, 1);
    EXPECT_EQ(s2, 2);
    image = w.AddChannel("/left/image", "cdr", s1, {{"offered_qos_profiles", "[]"}});
    text = w.AddChannel("/timing", "cdr", s2);
    w.AddChannel("/never", "cdr", s2);  // a channel without messages
    for (int frame = 0; frame < 12; ++frame) {
      const uint64_t t = 1700000000000000000ULL + frame * 100000000ULL;
      sent.push_back({image, t, Payload(1000 + 37 * frame, frame)});
      sent.push_back({text, t, Payload(20, 100 + frame)});
      for (int k = 0; k < 2; ++k) {
        w.Write(sent[sent.size() - 2 + k].channel, t, t + 1, sent[sent.size() - 2 + k].data.data(),
                sent[sent.size() - 2 + k].data.size());
      }
      if (frame % 4 == 3) w.Flush();
    }
    EXPECT_EQ(w.message_count(), 24u);
    w.Close();
    EXPECT_FALSE(w.is_open());
  }
  McapReader r(path);
  EXPECT_EQ(r.profile(), "ros2");
  EXPECT_EQ(r.library(), "stereoped test");
  // Known from the summary before the first message.
  ASSERT_EQ(r.channels().size(), 3u);
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).name, "sensor_msgs/msg/Image");
  EXPECT_EQ(r.schemas().at(1).encoding, "ros2msg");
  EXPECT_EQ(r.schemas().at(2).data, "string data\n");
  EXPECT_EQ(r.channels().at(image).topic, "/left/image");
  EXPECT_EQ(r.channels().at(image).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(image).schema_id, 1);
  EXPECT_EQ(r.channels().at(image).metadata.at("offered_qos_profiles"), "[]");
  ASSERT_TRUE(r.statistics().has_value());
  const McapStatistics& s = *r.statistics();
  EXPECT_EQ(s.message_count, 24u);
  EXPECT_EQ(s.schema_count, 2);
  EXPECT_EQ(s.channel_count, 3u);
  EXPECT_EQ(s.message_start_time_ns, sent.front().time_ns);
  EXPECT_EQ(s.message_end_time_ns, sent.back().time_ns);
  EXPECT_EQ(s.channel_message_counts.size(), 2u);  // not the channel without messages
  EXPECT_EQ(s.channel_message_counts.at(image), 12u);
  EXPECT_EQ(s.channel_message_counts.at(text), 12u);

  McapMessage m;
  size_t i = 0;
  std::map<uint16_t, uint32_t> sequence;
  while (r.Next(&m)) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(m.channel_id, sent[i].channel) << m.where;
    EXPECT_EQ(m.sequence, sequence[m.channel_id]++) << m.where;
    EXPECT_EQ(m.log_time_ns, sent[i].time_ns);
    EXPECT_EQ(m.publish_time_ns, sent[i].time_ns + 1);
    ASSERT_EQ(m.size, sent[i].data.size());
    EXPECT_TRUE(std::equal(m.data, m.data + m.size, sent[i].data.begin())) << m.where;
    ++i;
  }
  EXPECT_EQ(i, sent.size());
  r.ReadToEnd();  // the summary's CRC, the closing magic
  const auto& counts = r.record_counts();
  const uint64_t chunks = counts.at(static_cast<uint8_t>(McapOp::kChunk));
  EXPECT_EQ(s.chunk_count, chunks);
  EXPECT_GE(chunks, 6u);  // 4096-byte chunks: more than the 3 Flushes make
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kChunkIndex)), chunks);
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kMessage)), 24u);
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kDataEnd)), 1u);
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kFooter)), 1u);
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kStatistics)), 1u);
  // In the chunks and again in the summary.
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kSchema)), 4u);
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kChannel)), 6u);
  // Groups: schemas, channels, statistics, chunk indexes.
  EXPECT_EQ(counts.at(static_cast<uint8_t>(McapOp::kSummaryOffset)), 4u);
  // One index per channel per chunk it has messages in: at least one per chunk.
  EXPECT_GE(counts.at(static_cast<uint8_t>(McapOp::kMessageIndex)), chunks);
}

TEST(McapWriter, AKilledWriterLeavesItsFlushedMessagesReadable) {
  const std::string dir = testing::MakeTempDir("mcap_killed");
  const std::string path = dir + "/run.mcap", copy = dir + "/killed.mcap";
  McapWriter w(path);
  const uint16_t c = w.AddChannel("/t", "cdr", w.AddSchema("std_msgs/msg/String", "ros2msg", ""));
  for (int i = 0; i < 5; ++i) {
    const std::vector<uint8_t> p = Payload(10, i);
    w.Write(c, 1000 + i, 1000 + i, p.data(), p.size());
    w.Flush();
  }
  const std::vector<uint8_t> lost = Payload(10, 9);
  w.Write(c, 2000, 2000, lost.data(), lost.size());  // in the chunk under way: not on disk yet
  std::filesystem::copy_file(path, copy);            // what kill -9 would leave
  McapReader r(copy);
  EXPECT_FALSE(r.statistics().has_value());  // no footer: no summary
  McapMessage m;
  int read = 0;
  std::string error;
  try {
    while (r.Next(&m)) {
      EXPECT_EQ(m.log_time_ns, 1000u + read);
      ++read;
    }
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  EXPECT_EQ(read, 5);
  EXPECT_NE(error.find("no DataEnd"), std::string::npos) << error;
}

TEST(McapWriter, UnknownChannelAndBadOptionsAreErrors) {
  const std::string path = testing::MakeTempDir("mcap_bad") + "/bad.mcap";
  McapWriter w(path);
  const uint8_t b = 0;
  EXPECT_THROW(w.Write(3, 0, 0, &b, 1), std::invalid_argument);
  EXPECT_THROW(w.AddChannel("/x", "cdr", 7), std::invalid_argument);
  McapWriterOptions o;
  o.chunk_bytes = 10;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  EXPECT_THROW(McapWriter("/nonexistent/folder/x.mcap"), std::runtime_error);
}

TEST(McapWriter, DestroyedWithoutCloseLeavesACompleteFile) {
  const std::string path = testing::MakeTempDir("mcap_unwound") + "/run.mcap";
  {
    McapWriter w(path);
    const uint16_t c = w.AddChannel("/t", "cdr", 0);
    const uint8_t b = 7;
    w.Write(c, 5, 5, &b, 1);
  }  // as when an exception unwinds the run
  McapReader r(path);
  ASSERT_TRUE(r.statistics().has_value());
  EXPECT_EQ(r.statistics()->message_count, 1u);
  McapMessage m;
  ASSERT_TRUE(r.Next(&m));
  EXPECT_EQ(m.data[0], 7);
  EXPECT_FALSE(r.Next(&m));
  r.ReadToEnd();
}

TEST(CdrWriter, AlignsFromAfterTheHeaderAndWritesStringsWithTheirNul) {
  CdrWriter w;
  w.U8(1);
  w.U32(0x01020304);  // aligned to 4 after the header: 3 padding bytes
  w.String("ab");
  w.F64(1.5);  // payload offset 12 -> 16
  const std::vector<uint8_t>& b = w.bytes();
  const std::vector<uint8_t> want = {0, 1, 0, 0, 1, 0, 0, 0, 4, 3, 2, 1, 3, 0, 0, 0, 'a', 'b', 0};
  ASSERT_EQ(b.size(), 4u + 16u + 8u);
  EXPECT_TRUE(std::equal(want.begin(), want.end(), b.begin()));
  CdrReader r(b.data(), b.size());
  EXPECT_EQ(r.U8("u8"), 1);
  EXPECT_EQ(r.U32("u32"), 0x01020304u);
  EXPECT_EQ(r.String("s"), "ab");
  EXPECT_EQ(r.F64("f64"), 1.5);
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(Ros2OutputMsgs, ImagesRoundTripThroughTheReaders) {
  cv::Mat bgr(3, 5, CV_8UC3);
  cv::randu(bgr, 0, 255);
  const cv::Mat view = cv::Mat(bgr, cv::Rect(1, 0, 3, 3));  // not continuous: rows copied
  const Ros2Header h = Ros2HeaderAt(1700000000123456789LL, "cam");
  EXPECT_EQ(h.sec, 1700000000);
  EXPECT_EQ(h.nanosec, 123456789u);
  const std::vector<uint8_t> image = EncodeRos2Image(h, view);
  const Ros2Image parsed = ParseRos2Image(image.data(), image.size());
  EXPECT_EQ(parsed.header.frame_id, "cam");
  EXPECT_EQ(parsed.header.sec, 1700000000);
  EXPECT_EQ(parsed.encoding, "bgr8");
  EXPECT_EQ(parsed.step, 9u);
  EXPECT_EQ(cv::norm(Ros2ImageToBgr(parsed), view, cv::NORM_INF), 0.0);
  cv::Mat gray(4, 2, CV_8UC1, cv::Scalar(9));
  const std::vector<uint8_t> mono = EncodeRos2Image(h, gray);
  EXPECT_EQ(ParseRos2Image(mono.data(), mono.size()).encoding, "mono8");
  EXPECT_THROW(EncodeRos2Image(h, cv::Mat(2, 2, CV_16UC1)), std::invalid_argument);

  const std::vector<uint8_t> png = EncodeRos2CompressedImage(h, "png", "\x89PNG....");
  const Ros2CompressedImage c = ParseRos2CompressedImage(png.data(), png.size());
  EXPECT_EQ(c.format, "png");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(c.data), c.size), "\x89PNG....");
  const std::vector<uint8_t> s = EncodeRos2String("{\"read\": 1.5}");
  EXPECT_EQ(ParseRos2String(s.data(), s.size()), "{\"read\": 1.5}");
}

void ExpectPose(CdrReader* r, const Ros2Pose& p) {
  EXPECT_EQ(r->F64("x"), p.position.x);
  EXPECT_EQ(r->F64("y"), p.position.y);
  EXPECT_EQ(r->F64("z"), p.position.z);
  EXPECT_EQ(r->F64("qx"), p.orientation.x);
  EXPECT_EQ(r->F64("qy"), p.orientation.y);
  EXPECT_EQ(r->F64("qz"), p.orientation.z);
  EXPECT_EQ(r->F64("qw"), p.orientation.w);
}

TEST(Ros2OutputMsgs, Detection2DArrayHasVisionMsgs4Layout) {
  const Ros2Header h = Ros2HeaderAt(1000000005, "cam");
  Ros2Detection2D d;
  d.header = h;
  d.results.push_back({"person", 0.75, {}});
  d.center_x = 320.5;
  d.center_y = 240.25;
  d.size_x = 40;
  d.size_y = 100;
  d.id = "7";
  const std::vector<uint8_t> b = EncodeRos2Detection2DArray(h, {d, d});
  CdrReader r(b.data(), b.size());
  EXPECT_EQ(r.I32("sec"), 1);
  EXPECT_EQ(r.U32("nanosec"), 5u);
  EXPECT_EQ(r.String("frame_id"), "cam");
  ASSERT_EQ(r.SequenceCount("detections", 100), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(r.I32("sec"), 1);
    r.U32("nanosec");
    EXPECT_EQ(r.String("frame_id"), "cam");
    ASSERT_EQ(r.SequenceCount("results", 8), 1u);
    EXPECT_EQ(r.String("class_id"), "person");
    if (k == 0) {
      EXPECT_EQ(r.offset(), 4u + 51u);  // the research notes' example: score at 56
    }
    EXPECT_EQ(r.F64("score"), 0.75);
    ExpectPose(&r, Ros2Pose{});
    for (int i = 0; i < 36; ++i) EXPECT_EQ(r.F64("covariance"), 0.0);
    EXPECT_EQ(r.F64("center.x"), 320.5);
    EXPECT_EQ(r.F64("center.y"), 240.25);
    EXPECT_EQ(r.F64("theta"), 0.0);
    EXPECT_EQ(r.F64("size_x"), 40.0);
    EXPECT_EQ(r.F64("size_y"), 100.0);
    EXPECT_EQ(r.String("id"), "7");
  }
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(Ros2OutputMsgs, Detection3DArrayMarkersAndTransforms) {
  const Ros2Header h = Ros2HeaderAt(2000000000, "stereoped_camera");
  Ros2Detection3D d;
  d.header = h;
  d.results.push_back({"person", 0.5, {}});
  d.center.position = {1, 0.5, 8};
  d.center.orientation = {0.1, 0.2, 0.3, 0.9};
  d.size = {0.5, 1.8, 0.5};
  d.id = "3";
  const std::vector<uint8_t> b3 = EncodeRos2Detection3DArray(h, {d});
  CdrReader r(b3.data(), b3.size());
  r.I32("sec");
  r.U32("nanosec");
  r.String("frame_id");
  ASSERT_EQ(r.SequenceCount("detections", 100), 1u);
  r.I32("sec");
  r.U32("nanosec");
  EXPECT_EQ(r.String("frame_id"), "stereoped_camera");
  ASSERT_EQ(r.SequenceCount("results", 8), 1u);
  EXPECT_EQ(r.String("class_id"), "person");
  EXPECT_EQ(r.F64("score"), 0.5);
  ExpectPose(&r, Ros2Pose{});
  for (int i = 0; i < 36; ++i) r.F64("covariance");
  ExpectPose(&r, d.center);
  EXPECT_EQ(r.F64("size.x"), 0.5);
  EXPECT_EQ(r.F64("size.y"), 1.8);
  EXPECT_EQ(r.F64("size.z"), 0.5);
  EXPECT_EQ(r.String("id"), "3");
  EXPECT_EQ(r.remaining(), 0u);

  Ros2Marker m;
  m.header = h;
  m.ns = "people";
  m.id = 3;
  m.type = Ros2MarkerType::kArrow;
  m.scale = {0.05, 0.1, 0.1};
  m.r = 1;
  m.points = {{1, 2, 3}, {4, 5, 6}};
  m.text = "3";
  const std::vector<uint8_t> bm = EncodeRos2MarkerArray({m});
  CdrReader k(bm.data(), bm.size());
  ASSERT_EQ(k.SequenceCount("markers", 100), 1u);
  k.I32("sec");
  k.U32("nanosec");
  EXPECT_EQ(k.String("frame_id"), "stereoped_camera");
  EXPECT_EQ(k.String("ns"), "people");
  EXPECT_EQ(k.I32("id"), 3);
  EXPECT_EQ(k.I32("type"), 0);
  EXPECT_EQ(k.I32("action"), 0);
  ExpectPose(&k, Ros2Pose{});
  EXPECT_EQ(k.F64("scale.x"), 0.05);
  k.F64("scale.y");
  k.F64("scale.z");
  EXPECT_EQ(k.U32("color.r"), 0x3f800000u);  // 1.0f
  EXPECT_EQ(k.U32("color.g"), 0u);
  k.U32("color.b");
  EXPECT_EQ(k.U32("color.a"), 0x3f800000u);
  EXPECT_EQ(k.I32("lifetime.sec"), 0);
  k.U32("lifetime.nanosec");
  EXPECT_EQ(k.U8("frame_locked"), 0);
  ASSERT_EQ(k.SequenceCount("points", 24), 2u);
  for (double v = 1; v <= 6; ++v) EXPECT_EQ(k.F64("point"), v);
  EXPECT_EQ(k.SequenceCount("colors", 16), 0u);
  EXPECT_EQ(k.String("texture_resource"), "");
  k.I32("texture sec");
  k.U32("texture nanosec");
  EXPECT_EQ(k.String("texture frame_id"), "");
  EXPECT_EQ(k.String("texture format"), "");
  EXPECT_EQ(k.SequenceCount("texture data", 1), 0u);
  EXPECT_EQ(k.SequenceCount("uv_coordinates", 8), 0u);
  EXPECT_EQ(k.String("text"), "3");
  EXPECT_EQ(k.String("mesh_resource"), "");
  EXPECT_EQ(k.String("mesh_file.filename"), "");
  EXPECT_EQ(k.SequenceCount("mesh_file.data", 1), 0u);
  EXPECT_EQ(k.U8("mesh_use_embedded_materials"), 0);
  EXPECT_EQ(k.remaining(), 0u);

  Ros2Transform t;
  t.header = h;
  t.child_frame_id = "stereoped_ground";
  t.translation = {0, 1.2, 0};
  t.rotation = {0.5, -0.5, 0.5, 0.5};
  const std::vector<uint8_t> bt = EncodeRos2TFMessage({t});
  CdrReader f(bt.data(), bt.size());
  ASSERT_EQ(f.SequenceCount("transforms", 80), 1u);
  EXPECT_EQ(f.I32("sec"), 2);
  f.U32("nanosec");
  EXPECT_EQ(f.String("frame_id"), "stereoped_camera");
  EXPECT_EQ(f.String("child_frame_id"), "stereoped_ground");
  ExpectPose(&f, {t.translation, t.rotation});
  EXPECT_EQ(f.remaining(), 0u);
}

std::vector<std::string> SectionNames(const std::string& text) {
  std::vector<std::string> names;
  const std::string mark = std::string(80, '=') + "\nMSG: ";
  for (size_t at = text.find(mark); at != std::string::npos; at = text.find(mark, at + 1)) {
    const size_t start = at + mark.size();
    names.push_back(text.substr(start, text.find('\n', start) - start));
  }
  return names;
}

TEST(Ros2OutputMsgs, SchemaTextsListEveryDependencyOnceInRosbag2Order) {
  const std::string text = Ros2SchemaText("vision_msgs/msg/Detection2DArray");
  // rosbag2: depth first, each type's dependencies in alphabetical order.
  const std::vector<std::string> want = {"std_msgs/Header",
                                         "builtin_interfaces/Time",
                                         "vision_msgs/Detection2D",
                                         "vision_msgs/BoundingBox2D",
                                         "vision_msgs/Pose2D",
                                         "vision_msgs/Point2D",
                                         "vision_msgs/ObjectHypothesisWithPose",
                                         "geometry_msgs/PoseWithCovariance",
                                         "geometry_msgs/Pose",
                                         "geometry_msgs/Point",
                                         "geometry_msgs/Quaternion",
                                         "vision_msgs/ObjectHypothesis"};
  EXPECT_EQ(SectionNames(text), want);
  EXPECT_EQ(
      text.rfind("std_msgs/Header header\nDetection2D[] detections\n\n" + std::string(80, '=') +
                     "\nMSG: std_msgs/Header\n"
                     "builtin_interfaces/Time stamp\nstring frame_id\n\n",
                 0),
      0u);
  const std::vector<std::string> marker =
      SectionNames(Ros2SchemaText("visualization_msgs/msg/MarkerArray"));
  const std::vector<std::string> want_marker = {
      "visualization_msgs/Marker",   "builtin_interfaces/Duration",
      "geometry_msgs/Point",         "geometry_msgs/Pose",
      "geometry_msgs/Quaternion",    "geometry_msgs/Vector3",
      "sensor_msgs/CompressedImage", "std_msgs/Header",
      "builtin_interfaces/Time",     "std_msgs/ColorRGBA",
      "visualization_msgs/MeshFile", "visualization_msgs/UVCoordinate"};
  EXPECT_EQ(marker, want_marker);
  EXPECT_EQ(SectionNames(Ros2SchemaText("std_msgs/msg/String")).size(), 0u);
  EXPECT_EQ(SectionNames(Ros2SchemaText("tf2_msgs/msg/TFMessage")),
            (std::vector<std::string>{"geometry_msgs/TransformStamped", "geometry_msgs/Transform",
                                      "geometry_msgs/Quaternion", "geometry_msgs/Vector3",
                                      "std_msgs/Header", "builtin_interfaces/Time"}));
  EXPECT_THROW(Ros2SchemaText("nav_msgs/msg/Odometry"), std::invalid_argument);
}

}  // namespace
}  // namespace stereoped::io
