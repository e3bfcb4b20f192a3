// stereoped_node on a live ROS graph: a ROS master on 127.0.0.1 (rosmaster --core, a free port),
// the node as its own process, and this test playing a bag it writes (Bahnhof pairs, stamped)
// onto the node's input topics. The node must publish, for every pair, the detections.jsonl
// object its frame logic gives for the same images, and the markers.

#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <signal.h>
#include <spawn.h>
#include <std_msgs/String.h>
#include <sys/wait.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "io/sequence.h"
#include "ros_node/node_logic.h"
#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawnp

namespace stereoped::ros_node {
namespace {
using stereoped::testing::DataPath;
using stereoped::testing::kBahnhofCalib;
using stereoped::testing::kBahnhofPairs;
using stereoped::testing::MakeTempDir;

// A child process, stopped (SIGINT, then SIGKILL) when it goes out of scope.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawnp(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Child() {
    if (pid_ <= 0) return;
    kill(pid_, SIGINT);
    for (int i = 0; i < 50; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  bool started() const { return pid_ > 0; }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_ = -1;
};

template <typename Done>
bool WaitFor(double seconds, const Done& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

TEST(StereopedNode, PublishesEveryPairOfAPlayedBag) {
  STEREOPED_REQUIRE_DATA(kBahnhofCalib);
  if (std::system("command -v rosmaster >/dev/null 2>&1") != 0) {
    if (stereoped::testing::RunningInCi()) FAIL() << "rosmaster is missing (python3-rosmaster)";
    GTEST_SKIP() << "rosmaster is missing (apt-get install python3-rosmaster)";
  }
  const std::string dir = MakeTempDir("ros");
  // Our own master on a port of our own, and logs in the temp folder, not in ~/.ros.
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  const std::string master = "http://127.0.0.1:" + std::to_string(port);
  setenv("ROS_MASTER_URI", master.c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  setenv("ROS_HOME", dir.c_str(), 1);
  setenv("ROS_LOG_DIR", dir.c_str(), 1);
  const Child rosmaster({"rosmaster", "--core", "-p", std::to_string(port)});
  ASSERT_TRUE(rosmaster.started()) << "rosmaster (python3-rosmaster) cannot be started";
  int argc = 1;
  char name[] = "stereoped_node_test";
  char* argv[] = {name, nullptr};
  ros::init(argc, argv, "stereoped_node_test", ros::init_options::NoSigintHandler);
  ASSERT_TRUE(WaitFor(20, [] { return ros::master::check(); })) << "no master at " << master;

  const Child node({STEREOPED_NODE_EXE, "_rig:=" + DataPath(kBahnhofCalib), "__name:=stereoped",
                    "left/image_raw:=/cam/left", "right/image_raw:=/cam/right"});
  ASSERT_TRUE(node.started());
  ros::NodeHandle nh;
  std::vector<std::string> json;
  std::vector<visualization_msgs::MarkerArray> markers;
  const ros::Subscriber json_sub = nh.subscribe<std_msgs::String>(
      "/stereoped/detections_json", 10,
      [&](const std_msgs::String::ConstPtr& m) { json.push_back(m->data); });
  const ros::Subscriber marker_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "/stereoped/detections", 10,
      [&](const visualization_msgs::MarkerArray::ConstPtr& m) { markers.push_back(*m); });
  ros::Publisher left = nh.advertise<sensor_msgs::Image>("/cam/left", 10);
  ros::Publisher right = nh.advertise<sensor_msgs::Image>("/cam/right", 10);

  // The bag: three Bahnhof pairs, 0.1 s apart, as a camera driver would record them.
  const std::string bag_path = dir + "/bahnhof.bag";
  const std::vector<io::FramePaths> frames = io::FindFrames(DataPath(kBahnhofPairs), 1, 3);
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    for (const io::FramePaths& f : frames) {
      const common::StereoImages images = io::ReadStereoImages(f);
      std_msgs::Header h;
      h.stamp = ros::Time(1000.0 + 0.1 * f.index);
      h.seq = static_cast<uint32_t>(f.index);
      bag.write("/cam/left", h.stamp, *cv_bridge::CvImage(h, "bgr8", images.left).toImageMsg());
      bag.write("/cam/right", h.stamp, *cv_bridge::CvImage(h, "bgr8", images.right).toImageMsg());
    }
  }
  // What the node must say for each pair: its frame logic on the same messages.
  NodeOptions options;
  options.rig_file = DataPath(kBahnhofCalib);
  options.publish_image = false;
  NodeLogic expected_logic(options);
  std::vector<nlohmann::json> expected;

  ASSERT_TRUE(WaitFor(60,
                      [&] {
                        return left.getNumSubscribers() > 0 && right.getNumSubscribers() > 0 &&
                               json_sub.getNumPublishers() > 0 && marker_sub.getNumPublishers() > 0;
                      }))
      << "the node did not connect (running: " << node.running() << ")";

  // Play the bag: each pair in stamp order, paced so that the node's queue never overflows.
  std::map<double, std::pair<sensor_msgs::Image, sensor_msgs::Image>> pairs;
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      const sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
      ASSERT_NE(image, nullptr);
      auto& pair = pairs[image->header.stamp.toSec()];
      (m.getTopic() == "/cam/left" ? pair.first : pair.second) = *image;
    }
  }
  ASSERT_EQ(pairs.size(), frames.size());
  for (const auto& [stamp, pair] : pairs) {
    left.publish(pair.first);
    right.publish(pair.second);
    expected.push_back(
        nlohmann::json::parse(expected_logic.Process(pair.first, pair.second).json.data));
    const size_t want = expected.size();
    ASSERT_TRUE(WaitFor(30, [&] { return json.size() >= want; }))
        << "no output for the pair at " << stamp << " (node running: " << node.running() << ")";
  }
  ASSERT_TRUE(WaitFor(10, [&] { return markers.size() >= frames.size(); }));
  ASSERT_EQ(json.size(), frames.size());
  int people = 0;
  for (size_t i = 0; i < json.size(); ++i) {
    const nlohmann::json got = nlohmann::json::parse(json[i]);
    EXPECT_DOUBLE_EQ(got["timestamp_s"].get<double>(), 1000.0 + 0.1 * frames[i].index);
    EXPECT_EQ(got["detections"], expected[i]["detections"]) << "pair " << i;
    // Per person a body and a label, and a velocity arrow when it has a track (tracking on).
    EXPECT_EQ(markers[i].markers.size(), 1 + 3 * got["detections"].size()) << "pair " << i;
    people += static_cast<int>(got["detections"].size());
  }
  EXPECT_GE(people, 6);
  ros::shutdown();
}

}  // namespace
}  // namespace stereoped::ros_node
