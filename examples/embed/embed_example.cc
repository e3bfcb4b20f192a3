// Embeds the detector: reads an ETH-style sequence (image_%08d_0.png / _1.png) and prints one
// line per detection, "frame x1 y1 x2 y2 score" (boxes in the raw left image).

#include <cstdio>
#include <exception>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "stereoped/stereoped.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: embed_example SEQUENCE_DIR CALIB_FILE\n");
    return 2;
  }
  try {
    stereoped::Detector detector = stereoped::Detector::FromRigFile(argv[2]);
    for (int frame = 0;; ++frame) {
      char left[64], right[64];
      std::snprintf(left, sizeof(left), "image_%08d_0.png", frame);
      std::snprintf(right, sizeof(right), "image_%08d_1.png", frame);
      const std::filesystem::path dir(argv[1]);
      if (!std::filesystem::exists(dir / left)) {
        if (frame == 0) continue;  // sequences may start at 1
        break;
      }
      const stereoped::FrameResult r = detector.Process(
          cv::imread((dir / left).string()), cv::imread((dir / right).string()), frame / 14.0);
      for (const stereoped::Person& p : r.people) {
        std::printf("%d %.1f %.1f %.1f %.1f %.3f\n", frame, p.box.x, p.box.y, p.box.x + p.box.width,
                    p.box.y + p.box.height, p.score);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_example: %s\n", e.what());
    return 1;
  }
  return 0;
}
