// write_test_bag SEQUENCE FIRST LAST OUT.bag LEFT_TOPIC RIGHT_TOPIC: an ETH sequence's pairs as a
// camera driver records them (sensor_msgs/Image bgr8, stamps 1000 s + 0.1 s per frame index),
// for the tests that play a bag to the installed node with `rosbag play`.

#include <cv_bridge/cv_bridge.h>
#include <rosbag/bag.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "io/sequence.h"

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr,
                 "usage: write_test_bag SEQUENCE FIRST LAST OUT.bag LEFT_TOPIC RIGHT_TOPIC\n");
    return 2;
  }
  try {
    const std::vector<stereoped::io::FramePaths> frames =
        stereoped::io::FindFrames(argv[1], std::atoi(argv[2]), std::atoi(argv[3]));
    rosbag::Bag bag(argv[4], rosbag::bagmode::Write);
    for (const stereoped::io::FramePaths& f : frames) {
      const stereoped::common::StereoImages images = stereoped::io::ReadStereoImages(f);
      std_msgs::Header h;
      h.stamp = ros::Time(1000.0 + 0.1 * f.index);
      h.seq = static_cast<uint32_t>(f.index);
      bag.write(argv[5], h.stamp, *cv_bridge::CvImage(h, "bgr8", images.left).toImageMsg());
      bag.write(argv[6], h.stamp, *cv_bridge::CvImage(h, "bgr8", images.right).toImageMsg());
    }
    std::printf("%zu pairs written to %s\n", frames.size(), argv[4]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_test_bag: %s\n", e.what());
    return 1;
  }
  return 0;
}
