// `stereoped train-templates`: depth upper-body templates from annotated frames, through this
// project's own front-end (so the templates match its depth), and the score calibration.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <spdlog/spdlog.h>

#include "app/commands.h"
#include "app/evaluation.h"
#include "app/frame_pipeline.h"
#include "app/idl.h"
#include "app/logging.h"
#include "app/output_files.h"
#include "app/pipeline_config.h"
#include "app/sequence.h"
#include "calib/rig_io.h"
#include "detector/depth_window.h"
#include "detector/score_calibration.h"
#include "detector/template_bank_io.h"
#include "detector/template_training.h"

namespace stereoped::app {
namespace {

struct TrainArgs {
  std::string sequence, calib, annotations, kind = "weighted", out, config;
  int first = 1, last = -1;
  double min_height_px = 60;
  double min_valid_fraction = 0.3;
  int k = 0;
  std::vector<double> ranges;
  std::string log_level = "info";
};

// Frames of the sequence that have an annotation line, with their boxes.
struct AnnotatedFrame {
  FramePaths paths;
  std::vector<IdlBox> boxes;
};

int Train(const TrainArgs& args, const std::string& command_line) {
  PipelineConfig config = args.config.empty() ? PipelineConfig{} : LoadPipelineConfig(args.config);
  calib::StereoRig rig = calib::ReadStereoRig(args.calib);
  std::map<std::string, std::vector<IdlBox>> annotations;
  for (IdlFrame& f : ReadIdlFile(args.annotations)) annotations[f.name] = std::move(f.boxes);
  std::vector<AnnotatedFrame> frames;
  for (const FramePaths& p : FindFrames(args.sequence, args.first, args.last)) {
    const auto it = annotations.find(p.annotation_name);
    if (it != annotations.end()) frames.push_back({p, it->second});
  }
  if (frames.empty()) {
    throw std::invalid_argument(args.annotations + ": annotates none of the frames of " + args.sequence);
  }
  detector::TemplateTrainingOptions training;
  training.kind = detector::TemplateKindFromName(args.kind);
  training.k = args.k;
  if (!args.ranges.empty()) {
    training.range_edges_m = {0.0};
    for (double r : args.ranges) training.range_edges_m.push_back(r);
    training.range_edges_m.push_back(std::numeric_limits<double>::infinity());
  }
  training.Check();

  // 1. Crops of the annotated upper bodies from our own depth.
  const detector::DepthWindowOptions& window_options = config.detector.window;
  const int size = window_options.template_size_px;
  std::vector<detector::TrainingSample> samples;
  std::vector<double> aspects;
  std::unique_ptr<FramePipeline> pipeline;
  int skipped_small = 0, skipped_depth = 0;
  TimingRecorder timing(FramePipeline::StageNames());
  for (const AnnotatedFrame& frame : frames) {
    const StereoImages images = ReadStereoImages(frame.paths);
    if (!pipeline) {
      calib::CheckImageSize(rig, images.left.size(), frame.paths.left);
      if (rig.image_size.empty()) rig.image_size = images.left.size();
      pipeline = std::make_unique<FramePipeline>(config, rig, std::nullopt);
    }
    const FrameOutput& out = pipeline->Process(images, &timing);
    for (const IdlBox& box : frame.boxes) {
      if (box.box.height < args.min_height_px) {
        ++skipped_small;
        continue;
      }
      aspects.push_back(box.box.width / box.box.height);
      const cv::Rect2d rect = pipeline->rectifier().BoxRawToRectified(box.box);
      const cv::Rect2d window = detector::WindowForPerson(rect.x + rect.width / 2, rect.y,
                                                          rect.height, window_options);
      const cv::Mat crop = detector::NormalisedWindow(out.depth.depth_m, window, size, window_options);
      if (crop.empty() || cv::countNonZero(crop) < args.min_valid_fraction * size * size) {
        ++skipped_depth;
        continue;
      }
      const double c = window_options.centre_fraction * window.width;
      const float depth = detector::MedianNonZero(
          out.depth.depth_m, cv::Rect(static_cast<int>(window.x + (window.width - c) / 2),
                                      static_cast<int>(window.y + (window.height - c) / 2),
                                      std::max(1, static_cast<int>(c)), std::max(1, static_cast<int>(c))));
      samples.push_back({crop, depth});
      cv::Mat mirrored;
      cv::flip(crop, mirrored, 1);  // a person facing the other way
      samples.push_back({mirrored, depth});
    }
  }
  spdlog::info("{} crops from {} people in {} frames ({} below {} px, {} without depth), mirrored",
               samples.size(), samples.size() / 2, frames.size(), skipped_small, args.min_height_px,
               skipped_depth);
  if (samples.empty()) throw std::invalid_argument(args.annotations + ": no usable annotated person");

  detector::TemplateTrainingReport report;
  detector::TemplateBank bank = detector::TrainTemplateBank(samples, training, &report);
  std::nth_element(aspects.begin(), aspects.begin() + aspects.size() / 2, aspects.end());
  bank.full_body_aspect = aspects[aspects.size() / 2];

  // 2. Score calibration: run the detector with the new templates over the same frames and fit
  // P(person | distance) on what it finds (ranking, and so the curves, do not change).
  PipelineConfig calibration_config = config;
  calibration_config.verifier.th_hard = 0.0;
  calibration_config.verifier.kind = "none";  // calibrate the depth score alone
  calibration_config.detector.min_score = 0.0;
  FramePipeline detector_pipeline(calibration_config, rig, bank);
  std::vector<double> distances;
  std::vector<bool> is_person;
  EvaluationOptions match_options;
  match_options.min_height_px = args.min_height_px;
  for (const AnnotatedFrame& frame : frames) {
    const FrameOutput& out = detector_pipeline.Process(ReadStereoImages(frame.paths), &timing);
    std::vector<IdlBox> boxes;
    for (const FrameDetection& d : out.detections) boxes.push_back({d.full_body_raw, d.detection.score, true});
    const FrameMatchResult match = MatchFrame(frame.boxes, boxes, match_options);
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (match.detections[i] == DetectionMatch::kIgnored) continue;
      distances.push_back(out.detections[i].detection.distance);
      is_person.push_back(match.detections[i] == DetectionMatch::kTruePositive);
    }
  }
  bank.calibration = detector::FitScoreCalibration(distances, is_person);
  const int positives = static_cast<int>(std::count(is_person.begin(), is_person.end(), true));
  std::ostringstream cal;
  cal << "score calibration on " << distances.size() << " detections (" << positives
      << " people): score = 1 / (1 + exp(-(" << bank.calibration.bias << " + " << bank.calibration.slope
      << " * distance)))" << (bank.calibration.fitted ? "" : " [not fitted: default kept]");
  report.lines.push_back(cal.str());
  report.lines.push_back("full-body aspect (median w/h of the annotations): " +
                         std::to_string(bank.full_body_aspect));
  bank.training_config = command_line + "\n" + PipelineConfigToYaml(config);
  bank.Check(args.out);

  WriteFileAtomically(args.out, detector::TemplateBankText(bank));
  std::cout << "trained a " << args.kind << " bank from " << samples.size() << " crops:\n";
  for (const detector::DepthTemplate& t : bank.templates) {
    std::cout << "  template '" << t.label << "': " << t.samples << " samples\n";
  }
  for (const std::string& line : report.lines) std::cout << "  " << line << "\n";
  std::cout << "written to " << args.out << "\n";
  return kExitOk;
}

}  // namespace

int RunTrainTemplates(int argc, char** argv) {
  CLI::App cli{
      "Train depth upper-body templates from annotated frames.\n"
      "Runs this project's own front-end (rectification, SGBM, ground plane) on every annotated\n"
      "frame, crops each annotated person's upper body from the depth, normalises it to the\n"
      "template size (mirrored as augmentation), trains the bank of the chosen kind, fits the\n"
      "score calibration on the detector's own output, and writes one bank file.",
      "stereoped train-templates"};
  TrainArgs args;
  cli.add_option("--sequence", args.sequence, "folder of the stereo pairs")->required();
  cli.add_option("--calib", args.calib, "rig calibration (as for `run`)")->required();
  cli.add_option("--annotations", args.annotations, "ETH .idl ground truth (raw left image)")->required();
  cli.add_option("--kind", args.kind, "single | weighted | orientation | distance")
      ->check(CLI::IsMember({"single", "weighted", "orientation", "distance"}))
      ->capture_default_str();
  cli.add_option("--out", args.out, "bank file to write")->required();
  cli.add_option("--config", args.config, "YAML configuration (as for `run`)");
  cli.add_option("--first", args.first, "first frame index")->capture_default_str();
  cli.add_option("--last", args.last, "last frame index (default: all)");
  cli.add_option("--min-height", args.min_height_px, "people shorter than this (px) are not used")
      ->capture_default_str();
  cli.add_option("--k", args.k, "orientation: number of templates (0 = by silhouette score)")
      ->capture_default_str();
  cli.add_option("--ranges", args.ranges, "distance: inner range edges in m (default 4 7)");
  cli.add_option("--log-level", args.log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  SetUpLogging(args.log_level);
  cv::setNumThreads(1);
  std::string command_line = "stereoped";
  for (int i = 0; i < argc; ++i) command_line += std::string(" ") + argv[i];
  try {
    return Train(args, command_line);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitError;
  }
}

}  // namespace stereoped::app
