// `stereoped run`: the frame loop over a sequence, writing detections, timing and pictures.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "app/commands.h"
#include "io/data_dirs.h"
#include "app/subcommand.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/frame_record.h"
#include "io/output_files.h"
#include "pipeline/pipeline_config.h"
#include "io/sequence.h"
#include "pipeline/timing.h"
#include "reports/visualization.h"
#include "io/idl.h"
#include "eval/miss_attribution.h"
#include "io/rig_io.h"
#include "io/template_bank_io.h"

namespace stereoped::app {
using namespace stereoped::calib;  // NOLINT(google-build-using-namespace)
using namespace stereoped::stereo;  // NOLINT(google-build-using-namespace)
using namespace stereoped::groundplane;  // NOLINT(google-build-using-namespace)
using namespace stereoped::detector;  // NOLINT(google-build-using-namespace)
using namespace stereoped::verifier;  // NOLINT(google-build-using-namespace)
using namespace stereoped::io;  // NOLINT(google-build-using-namespace)
using namespace stereoped::pipeline;  // NOLINT(google-build-using-namespace)
using namespace stereoped::eval;  // NOLINT(google-build-using-namespace)
using namespace stereoped::reports;  // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;
namespace {


struct RunArgs {
  std::string sequence;
  std::string calib;
  std::string out;
  std::string config;
  int first = 0;
  int last = -1;
  bool save_depth = false;
  bool save_labels = false;
  std::string ground;  // overrides the config's ground.mode when set
  std::string templates;         // empty: the installed weighted bank

  std::string verifier;  // overrides the config's verifier.kind when set
  std::string verifier_weights;  // empty: the installed jointDeep weights
  bool save_detections = false;
  std::string log_level = "info";
  int threads = 1;
  int repeat = 1;  // passes over the frames (long runs)
  std::string annotations;  // with it, misses.csv says where each missed person was lost
  double min_height_px = 50.0;
};

std::string FramePngName(const FramePaths& frame, const char* kind) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%08d.png", kind, frame.index);
  return name;
}

int RunFrames(RunArgs args) {
  // The installed data (io::ProjectDataDir) unless the command line names other files.
  if (args.templates.empty()) args.templates = io::ProjectDataDir() + "/templates/weighted.yaml";
  if (args.verifier_weights.empty()) {
    args.verifier_weights = io::ProjectDataDir() + "/verifier/jointdeep.weights";
  }
  PipelineConfig config = args.config.empty() ? PipelineConfig{} : LoadPipelineConfig(args.config);
  if (!args.ground.empty()) config.ground.mode = args.ground;
  if (!args.verifier.empty()) config.verifier.kind = verifier::ParseVerifierKind(args.verifier);
  calib::StereoRig rig = io::ReadStereoRig(args.calib);
  detector::TemplateBank bank = io::ReadAnyTemplateBank(args.templates);
  const std::vector<FramePaths> frames = FindFrames(args.sequence, args.first, args.last);
  std::map<std::string, std::vector<IdlBox>> annotated;
  if (!args.annotations.empty()) {
    for (IdlFrame& f : ReadIdlFile(args.annotations)) annotated[f.name] = std::move(f.boxes);
  }
  EvaluationOptions miss_matching;
  miss_matching.min_height_px = args.min_height_px;
  std::vector<Miss> misses;
  std::vector<int> unannotated;
  PrepareOutputDir(args.out);
  spdlog::info("sequence {}: {} frames ({}..{}), calibration {}", args.sequence, frames.size(),
               frames.front().index, frames.back().index, args.calib);

  std::unique_ptr<FramePipeline> pipeline;
  TimingRecorder timing(FramePipeline::StageNames());
  std::ostringstream jsonl;
  std::vector<IdlFrame> idl;
  int skipped = 0;
  const auto start = std::chrono::steady_clock::now();
  // With --repeat, later passes only time the frames: the detection files and pictures hold
  // the first pass (an .idl names a frame once), timing.csv a row per processed frame.
  const size_t total = frames.size() * static_cast<size_t>(args.repeat);
  for (size_t i = 0; i < total; ++i) {
    const FramePaths& frame = frames[i % frames.size()];
    const bool first_pass = i < frames.size();
    StereoImages images;
    try {
      images = ReadStereoImages(frame);
    } catch (const std::invalid_argument& e) {
      spdlog::error("frame {} skipped: {}", frame.index, e.what());
      ++skipped;
      continue;
    }
    if (!pipeline) {
      // The rig learns its image size from the first readable frame when the file lacks it.
      calib::CheckImageSize(rig, images.left.size(), frame.left);
      if (rig.image_size.empty()) rig.image_size = images.left.size();
      pipeline = std::make_unique<FramePipeline>(config, rig, bank, args.verifier_weights);
      spdlog::info("rectified: f = {:.1f} px, baseline = {:.3f} m, {}x{}",
                   pipeline->rectifier().geometry().f_px,
                   pipeline->rectifier().geometry().baseline_m, rig.image_size.width,
                   rig.image_size.height);
    } else if (images.left.size() != rig.image_size) {
      spdlog::error("frame {} skipped: {}: image is {}x{}, the sequence is {}x{}", frame.index,
                    frame.left, images.left.cols, images.left.rows, rig.image_size.width,
                    rig.image_size.height);
      ++skipped;
      continue;
    }
    timing.BeginFrame(frame.annotation_name);
    const FrameOutput& out = pipeline->Process(images, &timing);
    timing.EndFrame();

    if (!first_pass) {
      spdlog::debug("[{}/{}] frame {}: {:.1f} ms", i + 1, total, frame.index, timing.LastFrameTotalMs());
      continue;
    }
    if (!args.annotations.empty()) {
      const auto it = annotated.find(frame.annotation_name);
      if (it == annotated.end()) {
        unannotated.push_back(frame.index);
      } else {
        const std::vector<Miss> m =
            AttributeMisses(frame.index, it->second, out, pipeline->rectifier(), miss_matching);
        misses.insert(misses.end(), m.begin(), m.end());
      }
    }
    const nlohmann::json record = FrameRecord(frame, out);
    jsonl << record.dump() << "\n";
    IdlFrame idl_frame;
    idl_frame.name = frame.annotation_name;
    for (const FrameDetection& d : out.detections) {
      idl_frame.boxes.push_back({d.full_body_raw, d.detection.score, true});
    }
    idl.push_back(idl_frame);
    if (args.save_detections) {
      WritePngAtomically((fs::path(args.out) / FramePngName(frame, "detections")).string(),
                         DrawDetections(images.left, out.detections, out.rois_raw));
    }
    if (args.save_depth) {
      WritePngAtomically((fs::path(args.out) / FramePngName(frame, "disparity")).string(),
                         ColorizeDisparity(out.disparity.disparity_px,
                                           config.disparity.num_disparities_px));
    }
    if (args.save_labels) {
      WritePngAtomically((fs::path(args.out) / FramePngName(frame, "labels")).string(),
                         DrawStructureLabels(out.rectified.left, out.labels.pixel_labels,
                                             out.labels.stride));
    }
    spdlog::info("[{}/{}] frame {}: {:.1f} ms, {} people, {} ROIs, ground {} ({:.2f} m, pitch "
                 "{:.1f}, roll {:.1f} deg)",
                 i + 1, frames.size(), frame.index, timing.LastFrameTotalMs(),
                 out.detections.size(), out.rois.rois.size(), out.ground.status,
                 out.ground.plane.d, out.ground.plane.pitch_deg(), out.ground.plane.roll_deg());
  }
  if (!pipeline) {
    spdlog::error("no frame of {} could be read; nothing written", args.sequence);
    return kExitError;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const fs::path out_dir(args.out);
  WriteFileAtomically((out_dir / "config.yaml").string(), PipelineConfigToYaml(config));
  WriteFileAtomically((out_dir / "detections.jsonl").string(), jsonl.str());
  WriteFileAtomically((out_dir / "detections.idl").string(), IdlText(idl, true));
  WriteFileAtomically((out_dir / "timing.csv").string(), timing.Csv());
  WriteFileAtomically((out_dir / "timing.json").string(), timing.Json());
  if (!args.annotations.empty()) {
    WriteFileAtomically((out_dir / "misses.csv").string(), MissesCsv(misses));
    if (!unannotated.empty()) {
      spdlog::warn("{}: {} frame(s) have no annotation line (first: {}); misses.csv covers the "
                   "others", args.annotations, unannotated.size(), unannotated.front());
    }
    const std::vector<int> counts = CountMisses(misses);
    std::string by_stage;
    for (int s = 0; s < kLostAtCount; ++s) {
      if (counts[s] > 0) by_stage += fmt::format(" {} {}", LostAtName(static_cast<LostAt>(s)), counts[s]);
    }
    spdlog::info("{} missed people >= {} px (misses.csv){}{}", misses.size(), args.min_height_px,
                 misses.empty() ? "" : ", lost at:", by_stage);
  }
  std::cout << timing.Table();
  std::cout << "processed " << timing.frame_count() << " frames in " << wall_s << " s";
  if (skipped > 0) std::cout << ", skipped " << skipped << " unreadable frame(s)";
  std::cout << "\noutputs in " << fs::absolute(out_dir).string()
            << ": detections.idl detections.jsonl timing.csv timing.json config.yaml"
            << (args.save_depth ? " disparity_*.png" : "") << (args.save_labels ? " labels_*.png" : "")
            << (args.save_detections ? " detections_*.png" : "")
            << (args.annotations.empty() ? "" : " misses.csv")
            << "\n";
  return skipped > 0 ? kExitFramesSkipped : kExitOk;
}

}  // namespace

int RunRun(int argc, char** argv) {
  CLI::App cli{
      "Detect pedestrians in a stereo sequence.\n"
      "Reads raw ETH-style pairs (image_%08d_0.png left, image_%08d_1.png right, in one folder\n"
      "or in left/ and right/), rectifies them with the rig calibration, computes SGBM disparity\n"
      "and depth, estimates the ground plane, labels structures, finds ROIs, matches depth\n"
      "upper-body templates, and writes into --out: detections.idl (ETH format, full-body boxes\n"
      "in the raw left image, with scores), detections.jsonl (per frame: ground plane, boxes,\n"
      "scores, 3D positions), timing.csv, timing.json (per stage mean/median/p95/max ms) and\n"
      "config.yaml (the effective configuration).",
      "stereoped run"};
  RunArgs args;
  cli.add_option("--sequence", args.sequence, "folder of the stereo pairs")->required();
  cli.add_option("--calib", args.calib,
                 "rig calibration: OpenCV .yaml (from `stereoped calibrate`), ETH .proto.txt, or "
                 "ETH cam1.cal (with cam2.cal beside it)")
      ->required();
  cli.add_option("--out", args.out, "output folder (created if missing)")->required();
  cli.add_option("--config", args.config, "YAML configuration; see config.yaml of any run");
  cli.add_option("--first", args.first, "first frame index")->check(CLI::NonNegativeNumber);
  cli.add_option("--last", args.last, "last frame index (default: all)");
  cli.add_flag("--save-depth", args.save_depth, "write a colour-mapped disparity PNG per frame");
  cli.add_flag("--save-labels", args.save_labels,
               "write the structure labels over the rectified left image, a PNG per frame");
  cli.add_option("--templates", args.templates,
                 "template bank (from `stereoped train-templates`, or the RWTH "
                 "upper_body_template.yaml; default: the installed templates/weighted.yaml)");
  cli.add_option("--verifier", args.verifier,
                 "appearance verifier (scores the candidates the decision rule sends it, and the "
                 "depth-guided proposals): jointdeep, hog (OpenCV's people detector) or none; "
                 "overrides the config")
      ->check(CLI::IsMember({"jointdeep", "hog", "none"}));
  cli.add_option("--verifier-weights", args.verifier_weights,
                 "jointDeep weights file (default: the installed verifier/jointdeep.weights)");
  cli.add_flag("--save-detections", args.save_detections,
               "draw the detections on the raw left image, a PNG per frame");
  cli.add_option("--ground", args.ground,
                 "ground plane: fixed (robot; the config's plane) or estimated (helmet; RANSAC + "
                 "Ceres every frame); overrides the config")
      ->check(CLI::IsMember({"fixed", "estimated"}));
  cli.add_option("--threads", args.threads,
                 "OpenCV worker threads (default 1: the real-time budget is one core)")
      ->check(CLI::Range(1, 64));
  cli.add_option("--repeat", args.repeat,
                 "passes over the frames (long runs: timing.csv gets a row per processed frame; "
                 "the detection files and pictures hold the first pass)")
      ->check(CLI::Range(1, 1000000));
  cli.add_option("--annotations", args.annotations,
                 "ground truth (.idl, raw left-image boxes): also write misses.csv, one row per "
                 "annotated person >= --min-height whom no detection matches (IoU >= 0.5), with "
                 "the stage that lost them (depth, labeling, roi, detector, th_hard, verifier, box)");
  cli.add_option("--min-height", args.min_height_px,
                 "with --annotations: people lower than this (px) are ignored, as in eval")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  AddLogLevelOption(cli, &args.log_level);
  return ParseAndRun(cli, argc, argv, args.log_level, args.threads, [&] { return RunFrames(args); });
}

}  // namespace stereoped::app
