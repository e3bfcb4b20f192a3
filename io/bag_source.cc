// The ROS 1 bag source (io/frame_source.h: OpenBag), on our own bag reader (io/ros1_bag_reader.h):
// always built, no ROS needed.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/camera_info_rig.h"
#include "io/frame_range.h"
#include "io/frame_source.h"
#include "io/image_codec.h"
#include "io/ros1_bag_reader.h"
#include "io/ros2_image_msgs.h"
#include "io/ros_stereo_output.h"
#include "io/stamp_pairing.h"

namespace stereoped::io {
namespace {

// The message types read, by name and by their definitions' MD5 (sensor_msgs' message_traits):
// a type of that name with other fields is not read as it.
struct MessageType {
  const char* name;
  const char* md5;
};
constexpr MessageType kImage{"sensor_msgs/Image", "060021388200f6f0f447d0fcd9c64743"};
constexpr MessageType kCompressedImage{"sensor_msgs/CompressedImage",
                                       "8f7a12909da2c9d3332d540a0977563f"};
constexpr MessageType kCameraInfo{"sensor_msgs/CameraInfo", "c9a58c1b0b154e0e6da7578cb991d214"};

bool IsType(const Ros1Connection& c, const MessageType& t) {
  return c.type == t.name && c.md5sum == t.md5;
}

std::string TypeOf(const Ros1Connection& c) { return c.type + " (md5 " + c.md5sum + ")"; }

std::unique_ptr<Ros1BagReader> OpenReader(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": no such file");
  }
  return std::make_unique<Ros1BagReader>(path);
}

// The image of one message (the bytes of a message on connection `c`) as 8-bit BGR; empty with
// `why` set when it cannot be used. Throws UnsupportedEncoding for an encoding not taken.
cv::Mat Decode(const Ros1Connection& c, const std::vector<uint8_t>& bytes, double* stamp_s,
               std::string* why) {
  const bool compressed = IsType(c, kCompressedImage);
  if (!compressed && !IsType(c, kImage)) {
    *why = "message type " + TypeOf(c) + ", expected sensor_msgs/Image or " +
           "sensor_msgs/CompressedImage";
    return {};
  }
  try {
    if (compressed) {
      const Ros2CompressedImage image = ParseRos1CompressedImage(bytes.data(), bytes.size());
      *stamp_s = image.header.stamp_s();
      return Ros2CompressedImageToBgr(image);
    }
    const Ros2Image raw = ParseRos1Image(bytes.data(), bytes.size());
    *stamp_s = raw.header.stamp_s();
    return Ros2ImageToBgr(raw);
  } catch (const UnsupportedEncoding&) {
    throw;  // every image of the topic would be skipped: the caller stops with an error
  } catch (const std::invalid_argument& e) {  // CdrError, a size that does not fit, bad data
    *why = e.what();
  }
  return {};
}

class BagSource : public common::FrameSource {
 public:
  BagSource(std::string path, std::string left, std::string right, double tolerance_s, int first,
            int last)
      : path_(std::move(path)),
        left_(std::move(left)),
        right_(std::move(right)),
        first_(first),
        last_(last),
        pairing_({path_, left_, right_, tolerance_s, first, last}),
        bag_(OpenReader(path_)) {
    const std::set<std::string> topics = bag_->topics();
    for (const std::string& t : {left_, right_}) {
      if (topics.count(t) == 0) {
        std::string have;
        for (const std::string& x : topics) have += (have.empty() ? "" : ", ") + x;
        throw std::invalid_argument(path_ + ": no topic " + t + " in the bag (it has: " +
                                    (have.empty() ? "no topics at all" : have) + ")");
      }
    }
    if (left_ == right_) throw std::invalid_argument(path_ + ": the two topics are the same");
    messages_ = bag_->Messages({left_, right_});
    if (messages_.empty()) {
      throw std::invalid_argument(path_ + ": topics " + left_ + " and " + right_ +
                                  " hold no messages");
    }
    // The bag's index knows how many images each topic holds: at most that many pairs.
    int left_count = 0;
    for (const Ros1MessageRef& m : messages_) left_count += Topic(m) == left_;
    pairs_ = std::min(left_count, static_cast<int>(messages_.size()) - left_count);
    if (pairs_ > 0 && first_ >= pairs_) {
      std::vector<int> present(pairs_);
      for (int i = 0; i < pairs_; ++i) present[i] = i;
      ThrowNoFramesInRange(path_, {first_, last_}, present);
    }
    Rewind();
  }

  // The pairs the index promises in the range (an image without a partner makes it fewer).
  int size() const override {
    const int end = last_ >= 0 ? std::min(pairs_ - 1, last_) : pairs_ - 1;
    return std::max(0, end - first_ + 1);
  }

  std::string Describe() const override {
    return "ROS bag " + path_ + " (" + left_ + " + " + right_ + ")";
  }

  common::SourceStatus Next(common::FrameInfo* frame, common::StereoImages* images,
                            std::string* reason) override {
    return pairing_.Next([this] { return Pull(); }, frame, images, reason);
  }

  bool Rewind() override {
    next_ = 0;
    pairing_.Reset();
    return true;
  }

 private:
  const std::string& Topic(const Ros1MessageRef& m) const {
    return bag_->connections().at(m.conn).topic;
  }

  // The bag's next image of either topic, or the message that could not be used.
  PulledImage Pull() {
    PulledImage p;
    if (next_ >= messages_.size()) return p;
    const Ros1MessageRef& m = messages_[next_++];
    const std::string& topic = Topic(m);
    std::string why;
    try {
      p.image.image = Decode(bag_->connections().at(m.conn), bag_->Read(m), &p.image.stamp_s, &why);
    } catch (const UnsupportedEncoding& e) {
      throw std::invalid_argument(path_ + ": " + topic + ": " + e.what());
    } catch (const std::invalid_argument& e) {  // a chunk or record that does not fit
      why = e.what();
    }
    if (p.image.image.empty()) {
      p.kind = PulledImage::Kind::kBad;
      p.time_s = m.time_s();
      p.why = path_ + ": " + topic + " message at " + std::to_string(p.time_s) + " s: " + why;
      return p;
    }
    p.kind = topic == left_ ? PulledImage::Kind::kLeft : PulledImage::Kind::kRight;
    return p;
  }

  std::string path_, left_, right_;
  int first_, last_;
  StampPairing pairing_;
  int pairs_ = 0;
  std::unique_ptr<Ros1BagReader> bag_;
  std::vector<Ros1MessageRef> messages_;  // both topics, in time order
  size_t next_ = 0;
};

}  // namespace

std::unique_ptr<common::FrameSource> OpenBag(const std::string& path, const std::string& left_topic,
                                             const std::string& right_topic, double tolerance_s,
                                             int first, int last) {
  if (!(tolerance_s >= 0)) throw std::invalid_argument("bag stamp tolerance must be >= 0 s");
  return std::make_unique<BagSource>(path, left_topic, right_topic, tolerance_s, first, last);
}

calib::StereoRig ReadBagRig(const std::string& path, const std::string& left_topic,
                            const std::string& right_topic) {
  const std::unique_ptr<Ros1BagReader> bag = OpenReader(path);
  const std::string left = CameraInfoTopic(left_topic);
  const std::string right = CameraInfoTopic(right_topic);
  if (left == right) {
    throw std::invalid_argument(path + ": " + left_topic + " and " + right_topic +
                                " share one camera_info topic (" + left +
                                "); give the rig with --calib");
  }
  std::optional<CameraInfo> l, r;
  for (const Ros1MessageRef& m : bag->Messages({left, right})) {
    const Ros1Connection& c = bag->connections().at(m.conn);
    std::optional<CameraInfo>& slot = c.topic == left ? l : r;
    if (slot) continue;
    if (!IsType(c, kCameraInfo)) {
      throw std::invalid_argument(path + ": topic " + c.topic + " holds " + TypeOf(c) +
                                  ", expected sensor_msgs/CameraInfo");
    }
    try {
      const std::vector<uint8_t> bytes = bag->Read(m);
      slot = ParseRos1CameraInfo(bytes.data(), bytes.size()).info;
    } catch (const std::invalid_argument& e) {  // CdrError, a chunk that does not fit
      throw std::invalid_argument(path + ": topic " + c.topic + ": " + e.what());
    }
    if (l && r) break;
  }
  if (!l || !r) {
    throw std::invalid_argument(path + ": no sensor_msgs/CameraInfo on " + (l ? right : left) +
                                " (the rig comes from --calib, or from the camera_info topics "
                                "beside the image topics)");
  }
  return RigOfStereoCameraInfo({*l, *r}, path + " camera_info (" + left + " + " + right + ")");
}

}  // namespace stereoped::io
