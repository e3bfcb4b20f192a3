// make_test_video SEQUENCE FIRST LAST OUT.avi: an ETH sequence's pairs as one side-by-side video
// (FFV1, lossless, 14 fps), the batch tests' third kind of recording.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <opencv2/core.hpp>
#include <vector>

#include "common/opencv_extras.h"
#include "io/sequence.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: make_test_video SEQUENCE FIRST LAST OUT.avi\n");
    return 2;
  }
  try {
    std::vector<cv::Mat> frames;
    for (const stereoped::io::FramePaths& f :
         stereoped::io::FindFrames(argv[1], std::atoi(argv[2]), std::atoi(argv[3]))) {
      const stereoped::common::StereoImages images = stereoped::io::ReadStereoImages(f);
      cv::Mat both;
      cv::hconcat(images.left, images.right, both);
      frames.push_back(both);
    }
    if (frames.empty() || !stereoped::common::WriteVideoFile(argv[4], "FFV1", 14, frames)) {
      std::fprintf(stderr, "make_test_video: %s not written\n", argv[4]);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_test_video: %s\n", e.what());
    return 1;
  }
  return 0;
}
