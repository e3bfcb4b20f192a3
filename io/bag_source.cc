// The ROS 1 bag source (io/frame_source.h: OpenBag). Built when rosbag_storage is found;
// otherwise io/bag_source_unavailable.cc says so.

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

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
#include "io/ros2_image_msgs.h"
#include "io/ros_stereo_output.h"
#include "io/stamp_pairing.h"

namespace stereoped::io {
namespace {

// The message's bytes as the bag stores them (ROS 1's serialization), read by our own checked
// parser (io/ros2_image_msgs.h) rather than by rosbag's instantiate: roscpp sizes every array by
// its length field before it checks the bytes are there, so a corrupt length would allocate up
// to 4 GB, and CameraInfo's double arrays overflow its byte count. The images are converted as
// a rosbag2 bag's are (no cv_bridge, which brings OpenCV's imgcodecs, GDAL and about 110 more
// libraries into every start of the program).
// A message longer than `max_bytes` (its record's length field is trusted by rosbag) is refused
// before anything is allocated.
std::vector<uint8_t> MessageBytes(const rosbag::MessageInstance& m, uint32_t max_bytes) {
  const uint32_t size = m.size();
  if (size > max_bytes) {
    throw std::invalid_argument("a " + m.getDataType() + " message of " + std::to_string(size) +
                                " bytes, more than the " + std::to_string(max_bytes) +
                                " taken (a corrupt record?)");
  }
  std::vector<uint8_t> bytes(size);
  ros::serialization::OStream stream(bytes.data(), static_cast<uint32_t>(bytes.size()));
  m.write(stream);
  return bytes;
}

// The largest image message taken: a 16384 x 16384 BGRA image and its header.
constexpr uint32_t kMaxImageMessageBytes = (1u << 30) + (1u << 16);
// The largest CameraInfo: its fixed fields, a frame id, a model name and 16 distortion terms.
constexpr uint32_t kMaxCameraInfoBytes = 1u << 16;

// `m` is of message type T: its name and its definition's MD5 (a type of that name with other
// fields is not read as T).
template <class T>
bool IsType(const rosbag::MessageInstance& m) {
  return m.getDataType() == ros::message_traits::DataType<T>::value() &&
         m.getMD5Sum() == ros::message_traits::MD5Sum<T>::value();
}

// The image of one message as 8-bit BGR; empty with `why` set when it cannot be used.
cv::Mat Decode(const rosbag::MessageInstance& m, double* stamp_s, std::string* why) {
  const bool compressed = IsType<sensor_msgs::CompressedImage>(m);
  if (!compressed && !IsType<sensor_msgs::Image>(m)) {
    *why = "message type " + m.getDataType() + " (md5 " + m.getMD5Sum() +
           "), expected sensor_msgs/Image or sensor_msgs/CompressedImage";
    return {};
  }
  const std::vector<uint8_t> bytes = MessageBytes(m, kMaxImageMessageBytes);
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
        pairing_({path_, left_, right_, tolerance_s, first, last}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path_, ec)) {
      throw std::invalid_argument(path_ + ": no such file");
    }
    try {
      bag_.open(path_, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      throw std::invalid_argument(path_ + ": not a readable ROS 1 bag (" + e.what() + ")");
    }
    std::set<std::string> topics;
    {
      rosbag::View all(bag_);
      for (const rosbag::ConnectionInfo* c : all.getConnections()) topics.insert(c->topic);
    }
    for (const std::string& t : {left_, right_}) {
      if (topics.count(t) == 0) {
        std::string have;
        for (const std::string& x : topics) have += (have.empty() ? "" : ", ") + x;
        throw std::invalid_argument(path_ + ": no topic " + t + " in the bag (it has: " +
                                    (have.empty() ? "no topics at all" : have) + ")");
      }
    }
    if (left_ == right_) throw std::invalid_argument(path_ + ": the two topics are the same");
    // The bag's index knows how many images each topic holds: at most that many pairs.
    pairs_ = static_cast<int>(std::min(rosbag::View(bag_, rosbag::TopicQuery(left_)).size(),
                                       rosbag::View(bag_, rosbag::TopicQuery(right_)).size()));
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
    view_ = std::make_unique<rosbag::View>(
        bag_, rosbag::TopicQuery(std::vector<std::string>{left_, right_}));
    if (view_->size() == 0) {
      throw std::invalid_argument(path_ + ": topics " + left_ + " and " + right_ +
                                  " hold no messages");
    }
    it_ = view_->begin();
    pairing_.Reset();
    return true;
  }

 private:
  // The bag's next image of either topic, or the message that could not be used.
  PulledImage Pull() {
    PulledImage p;
    if (it_ == view_->end()) return p;
    const rosbag::MessageInstance m = *it_;
    ++it_;
    std::string why;
    try {
      p.image.image = Decode(m, &p.image.stamp_s, &why);
    } catch (const UnsupportedEncoding& e) {
      throw std::invalid_argument(path_ + ": " + m.getTopic() + ": " + e.what());
    } catch (const std::exception& e) {  // rosbag's reading of a corrupt message
      why = e.what();
    }
    if (p.image.image.empty()) {
      p.kind = PulledImage::Kind::kBad;
      p.time_s = m.getTime().toSec();
      p.why =
          path_ + ": " + m.getTopic() + " message at " + std::to_string(p.time_s) + " s: " + why;
      return p;
    }
    p.kind = m.getTopic() == left_ ? PulledImage::Kind::kLeft : PulledImage::Kind::kRight;
    return p;
  }

  std::string path_, left_, right_;
  int first_, last_;
  StampPairing pairing_;
  int pairs_ = 0;
  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
};

}  // namespace

bool BagSupportBuiltIn() { return true; }

std::unique_ptr<common::FrameSource> OpenBag(const std::string& path, const std::string& left_topic,
                                             const std::string& right_topic, double tolerance_s,
                                             int first, int last) {
  if (!(tolerance_s >= 0)) throw std::invalid_argument("bag stamp tolerance must be >= 0 s");
  return std::make_unique<BagSource>(path, left_topic, right_topic, tolerance_s, first, last);
}

calib::StereoRig ReadBagRig(const std::string& path, const std::string& left_topic,
                            const std::string& right_topic) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(path + ": no such file");
  }
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::invalid_argument(path + ": not a readable ROS 1 bag (" + e.what() + ")");
  }
  const std::string left = CameraInfoTopic(left_topic);
  const std::string right = CameraInfoTopic(right_topic);
  if (left == right) {
    throw std::invalid_argument(path + ": " + left_topic + " and " + right_topic +
                                " share one camera_info topic (" + left +
                                "); give the rig with --calib");
  }
  std::optional<CameraInfo> l, r;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{left, right}))) {
    std::optional<CameraInfo>& slot = m.getTopic() == left ? l : r;
    if (slot) continue;
    if (!IsType<sensor_msgs::CameraInfo>(m)) {
      throw std::invalid_argument(path + ": topic " + m.getTopic() + " holds " + m.getDataType() +
                                  " (md5 " + m.getMD5Sum() + "), expected sensor_msgs/CameraInfo");
    }
    CameraInfo c;
    try {
      const std::vector<uint8_t> bytes = MessageBytes(m, kMaxCameraInfoBytes);
      c = ParseRos1CameraInfo(bytes.data(), bytes.size()).info;
    } catch (const std::invalid_argument& e) {  // CdrError, a message too long
      throw std::invalid_argument(path + ": topic " + m.getTopic() + ": " + e.what());
    }
    slot = c;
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
