// `stereoped hog-detect`: OpenCV's stock HOG people detector on the raw left images, the
// appearance-only peer the evaluation compares the depth detector with.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/subcommand.h"
#include "io/idl.h"
#include "io/image_file.h"
#include "io/output_files.h"
#include "io/sequence.h"
#include "pipeline/timing.h"
#include "reports/hog_people.h"

namespace stereoped::app {
using namespace stereoped::io;        // NOLINT(google-build-using-namespace)
using namespace stereoped::pipeline;  // NOLINT(google-build-using-namespace)
using namespace stereoped::reports;   // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;
namespace {

struct HogArgs {
  std::string sequence;
  std::string out;
  int first = 0;
  int last = -1;
  HogPeopleOptions hog;
  int threads = 1;
  std::string log_level = "info";
};

// Only the left image is needed, so a missing right image is no reason to skip a frame.
int DetectFrames(const HogArgs& args) {
  const HogPeopleDetector detector(args.hog);
  const std::vector<FramePaths> frames = FindFrames(args.sequence, args.first, args.last);
  PrepareOutputDir(args.out);
  spdlog::info("sequence {}: {} frames ({}..{}); HOG upscale {}, hit threshold {}", args.sequence,
               frames.size(), frames.front().index, frames.back().index, args.hog.upscale,
               args.hog.hit_threshold);
  TimingRecorder timing({"read", "hog"});
  std::vector<eval::FrameBoxes> detections;
  int skipped = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const FramePaths& frame = frames[i];
    const auto read_start = std::chrono::steady_clock::now();
    cv::Mat left;
    try {
      left = io::ReadImage(frame.left);
    } catch (const std::invalid_argument& e) {
      spdlog::error("frame {} skipped: {}", frame.index, e.what());
      ++skipped;
      continue;
    }
    // A skipped frame gets no timing row, so the means are over processed frames only.
    timing.BeginFrame(frame.annotation_name);
    timing.Add("read", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                 read_start)
                           .count());
    eval::FrameBoxes out;
    out.name = frame.annotation_name;
    {
      ScopedStageTimer t(&timing, "hog");
      out.boxes = detector.Detect(left);
    }
    timing.EndFrame();
    spdlog::info("[{}/{}] frame {}: {} boxes, {:.0f} ms", i + 1, frames.size(), frame.index,
                 out.boxes.size(), timing.LastFrameTotalMs());
    detections.push_back(std::move(out));
  }
  if (detections.empty()) {
    spdlog::error("no frame of {} could be read; nothing written", args.sequence);
    return kExitError;
  }
  const fs::path out_dir(args.out);
  WriteFileAtomically((out_dir / "detections.idl").string(), IdlText(detections, true));
  WriteFileAtomically((out_dir / "timing.csv").string(), timing.Csv());
  WriteFileAtomically((out_dir / "timing.json").string(), timing.Json());
  std::cout << timing.Table();
  std::cout << "outputs in " << fs::absolute(out_dir).string()
            << ": detections.idl timing.csv timing.json\n";
  if (skipped > 0) std::cout << "skipped " << skipped << " unreadable frame(s)\n";
  return skipped > 0 ? kExitFramesSkipped : kExitOk;
}

}  // namespace

int RunHogDetect(int argc, char** argv) {
  CLI::App cli{
      "Detect people with OpenCV's stock HOG detector (getDefaultPeopleDetector) on the raw left\n"
      "images of a sequence: the appearance-only peer for `stereoped eval`. The image is\n"
      "upscaled so that people smaller than the detector's 64x128 window (person ~96 px) are\n"
      "found; boxes are mapped back to the original image and shrunk from the window to the\n"
      "person inside it. Score = 1 / (1 + exp(-SVM margin)), in (0, 1), monotone in the margin.\n"
      "Writes into --out: detections.idl (ETH format, frames named left/image_%08d_0.png as in\n"
      "the ETH annotations), timing.csv and timing.json.",
      "stereoped hog-detect"};
  HogArgs args;
  cli.add_option("--sequence", args.sequence,
                 "folder of image_%08d_0.png left images (or with left/ and right/)")
      ->required();
  cli.add_option("--out", args.out, "output folder (created if missing)")->required();
  cli.add_option("--first", args.first, "first frame index")->check(CLI::NonNegativeNumber);
  cli.add_option("--last", args.last, "last frame index (default: all)");
  cli.add_option("--upscale", args.hog.upscale,
                 "image enlargement before detection (default 2: people down to ~48 px)")
      ->check(CLI::Range(0.25, 8.0));
  cli.add_option("--hit-threshold", args.hog.hit_threshold,
                 "SVM margin a window needs (default -0.3; OpenCV's own default is 0)");
  cli.add_option("--group-threshold", args.hog.group_threshold,
                 "cv::groupRectangles threshold (default 2, OpenCV's; 0: raw windows)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--person-height-fraction", args.hog.person_height_fraction,
                 "output box height / window height (default 0.75: the person is ~96 of the 128 "
                 "px; 1 and --person-aspect-ratio 0.5 give the bare window)")
      ->check(CLI::Range(0.05, 1.0));
  cli.add_option("--person-aspect-ratio", args.hog.person_aspect_ratio,
                 "output box width / height (default 0.41)")
      ->check(CLI::Range(0.05, 2.0));
  cli.add_option("--threads", args.threads,
                 "OpenCV worker threads (default 1: speed is quoted for one core)")
      ->check(CLI::Range(1, 64));
  AddLogLevelOption(cli, &args.log_level);
  return ParseAndRun(cli, argc, argv, args.log_level, args.threads,
                     [&] { return DetectFrames(args); });
}

}  // namespace stereoped::app
