#include <csignal>
#include <cstring>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "common/memory_reuse.h"
#include "stereoped_version.h"

namespace stereoped::app {
namespace {

struct Command {
  const char* name;
  const char* summary;
  std::function<int(int, char**)> run;
};

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"run", "detect pedestrians in a stereo sequence (rectify, SGBM, ground, detector)", RunRun},
      {"calibrate", "calibrate a stereo rig from chessboard pairs: rig file and quality report",
       RunCalibrate},
      {"eval",
       "score detections against .idl annotations: recall/FPPI, log-average miss rate, plots",
       RunEval},
      {"hog-detect", "OpenCV's stock HOG people detector on the raw left images (the peer)",
       RunHogDetect},
      {"peer-detect", "NanoDet-m, a small COCO CNN (ONNX), on the raw left images (the CNN peer)",
       RunPeerDetect},
      {"train-verifier",
       "train the jointDeep appearance verifier (INRIA/MIT people vs the frame loop's negatives)",
       RunTrainVerifier},
      {"stereo-eval", "score the disparity stage on KITTI-format ground truth: bad-N px, EPE, maps",
       RunStereoEval},
      {"train-templates", "train depth upper-body templates (single|weighted|orientation|distance)",
       RunTrainTemplates},
      {"fit-decision", "fit the fused decision rule (depth + appearance) on runs' candidates",
       RunFitDecision},
      {"compare", "every variant and the peers on annotated frames: one report, plots, timing",
       RunCompare},
      {"convert", "a folder of pairs into a side-by-side video and/or a ROS 1 bag (CameraInfo)",
       RunConvert},
      {"batch", "many recordings from a manifest: commands for parallel/Slurm, pooled report",
       RunBatch},
  };
  return kCommands;
}

void PrintUsage(std::ostream& out) {
  out << "stereoped: real-time pedestrian detection for moving stereo rigs\n\n"
         "usage: stereoped <command> [options]     (stereoped <command> --help for its options)\n"
         "       stereoped --version\n\n"
         "commands:\n";
  for (const Command& c : Commands()) {
    out << "  " << c.name << std::string(18 - std::strlen(c.name), ' ') << c.summary << "\n";
  }
  out << "\nexit codes: 0 ok, 1 bad input/calibration/config/output, 2 bad command line,\n"
         "            3 finished but some frames were skipped, 130 run stopped by Ctrl-C or\n"
         "            SIGTERM (after a complete frame; every output file complete)\n";
}

}  // namespace

int Main(int argc, char** argv) {
  common::KeepLargeBlocksForReuse();  // per-frame buffers reuse warm pages (common/memory_reuse.h)
  // A file-size limit (ulimit -f, a scheduler's) then fails the write with EFBIG, which names the
  // file, instead of killing the process with SIGXFSZ and a half-written line.
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) {
    PrintUsage(std::cerr);
    return kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return kExitOk;
  }
  if (name == "--version" || name == "-V" || name == "version") {
    std::cout << "stereoped " << STEREOPED_VERSION_DESCRIBE << "\n";
    return kExitOk;
  }
  for (const Command& c : Commands()) {
    if (name == c.name) return c.run(argc - 1, argv + 1);
  }
  std::cerr << "stereoped: unknown command '" << name << "'\n\n";
  PrintUsage(std::cerr);
  return kExitUsage;
}

}  // namespace stereoped::app
