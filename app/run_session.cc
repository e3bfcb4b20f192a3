#include "app/run_session.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <optional>

#include "app/commands.h"
#include "app/run_folder.h"
#include "app/run_health.h"
#include "app/run_mcap.h"
#include "app/run_resume.h"
#include "app/run_source.h"
#include "app/subcommand.h"
#include "common/text_file.h"
#include "detector/template_bank_io.h"
#include "io/data_dirs.h"
#include "io/idl.h"
#include "io/image_codec.h"
#include "io/output_files.h"
#include "io/pose_file.h"
#include "io/rig_io.h"
#include "io/rosbag2_source.h"
#include "pipeline/config_fields.h"
#include "pipeline/detection_drawing.h"
#include "pipeline/frame_loop.h"
#include "pipeline/frame_record.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/prefetching_source.h"
#include "pipeline/timing.h"
#include "reports/miss_attribution.h"
#include "reports/track_drawing.h"
#include "reports/visualization.h"
#include "stereo/matcher_resolution.h"
#include "stereoped_version.h"

namespace stereoped::app {
namespace fs = std::filesystem;
using common::FrameInfo;
using common::StereoImages;
using io::WriteFileAtomically;
using io::WritePngAtomically;
using pipeline::FrameOutput;
using pipeline::PipelineConfig;
namespace {

// SIGINT / SIGTERM ask the loop to stop after the current frame.
std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }

class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string FramePngName(const FrameInfo& frame, const char* kind) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%08d.png", kind, frame.index);
  return name;
}

std::string LocalTime(std::time_t t) {
  char s[32];
  std::strftime(s, sizeof(s), "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
  return s;
}

// Size and modification time of an input, for run.json.
nlohmann::json InputJson(const std::string& path) {
  std::error_code ec;
  nlohmann::json j = {{"path", fs::absolute(path, ec).string()}};
  if (fs::is_regular_file(path, ec)) {
    j["bytes"] = fs::file_size(path, ec);
    const auto mtime = fs::last_write_time(path, ec);
    const auto sys = std::chrono::time_point_cast<std::chrono::seconds>(
        mtime - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
    j["modified"] = LocalTime(std::chrono::system_clock::to_time_t(sys));
  }
  return j;
}

// Frames whose timing rows a run keeps for timing.json's medians and p95: beyond, a regular
// subsample (pipeline::TimingRecorder), so that a run of hours holds as much as one of minutes
// (18 columns of 8 bytes: 0.3 MB, taken at the start). Means and maxima are over every frame.
constexpr size_t kTimingSampleRows = 2048;

// The files a run streams, a line per frame as it is done, and what it gathers for the end.
struct RunOutputs {
  // `append`: continue the files of the run in `folder` (run --resume), headers and all.
  RunOutputs(const RunFolder& folder, const std::vector<std::string>& stages, bool tracking,
             bool append)
      : stages(stages),
        timing(stages, kTimingSampleRows),
        jsonl(folder.Path("detections.jsonl"), Mode(append)),
        idl(folder.Path("detections.idl"), Mode(append)),
        timing_csv(folder.Path("timing.csv"), Mode(append)) {
    if (!append) timing_csv.WriteLine(timing.CsvHeader());
    // Tracking: a row per track per frame, the overlays' trails and the bird's-eye plot.
    if (tracking) {
      tracks_csv.emplace(folder.Path("tracks.csv"), Mode(append));
      if (!append) tracks_csv->WriteLine(pipeline::TracksCsvHeader());
    }
  }
  static LineFile::Mode Mode(bool append) {
    return append ? LineFile::Mode::kAppend : LineFile::Mode::kNew;
  }
  std::vector<std::string> stages;
  pipeline::TimingRecorder timing;
  LineFile jsonl, idl, timing_csv;
  std::optional<LineFile> tracks_csv;
  std::unique_ptr<RunMcap> mcap;  // run --mcap
  pipeline::TrackHistory history;
  std::vector<reports::Miss> misses;
  std::vector<int> unannotated;
  int idl_lines = 0;
};

// run.json's text. A path or message that is not UTF-8 (a Latin-1 file name) is written with
// U+FFFD for its bad bytes rather than failing the run with nlohmann's type_error 316 (--resume
// and --replay of that run then name the path they cannot find).
std::string RunJsonText(const nlohmann::json& run) {
  return run.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// `out` holds a run that did not finish (run.json says running, interrupted or failed) and left
// frames.
bool Interrupted(const std::string& out) {
  std::error_code ec;
  const fs::path run_json = fs::path(out) / "run.json";
  if (out.empty() || !fs::is_regular_file(run_json, ec) ||
      !fs::is_regular_file(fs::path(out) / "detections.jsonl", ec)) {
    return false;
  }
  try {
    const std::string status =
        nlohmann::json::parse(common::ReadTextFile(run_json.string())).value("status", "");
    return status == "running" || status == "interrupted" || status == "failed";
  } catch (const std::exception&) {
    return false;
  }
}

// One `stereoped run`, step by step: the constructor reads and checks every input (nothing is
// written before it succeeds), Run starts the outputs, runs the frame loop (WriteFrame for each
// frame, RecordGeometry once the pipeline is built) and ends with Finish.
class RunSession {
 public:
  RunSession(RunArgs args, std::string command_line)
      : args_(std::move(args)), command_line_(std::move(command_line)) {
    if (args_.continue_interrupted && args_.resume.empty() && Interrupted(args_.out)) {
      spdlog::info("{} holds an interrupted run: continuing it (--continue-interrupted)",
                   args_.out);
      RunArgs resume;
      resume.resume = args_.out;
      resume.log_level = args_.log_level;
      args_ = resume;
    }
    if (!args_.resume.empty()) {
      const bool other = !args_.out.empty() || !args_.replay.empty() || !args_.sequence.empty() ||
                         !args_.video.empty() || !args_.left_video.empty() ||
                         !args_.right_video.empty() || args_.camera >= 0 ||
                         args_.left_camera >= 0 || args_.right_camera >= 0 || !args_.bag.empty() ||
                         !args_.mcap.empty();
      if (other) {
        throw CLI::ValidationError("--resume",
                                   "takes the run's folder alone: its source, --out and options "
                                   "come from its run.json (no --out, --mcap, source or "
                                   "--replay)");
      }
    } else if (args_.out.empty()) {
      throw CLI::RequiredError("--out");
    }
    if (!args_.replay.empty()) {
      const std::string replay = args_.replay;
      args_ = ArgsFromRunJson(replay, args_);
      spdlog::info("replaying {}", replay);
    }
    if (!args_.resume.empty()) ReadResumedRun();
    // The installed data (io::ProjectDataDir) unless the command line names other files.
    if (args_.templates.empty()) {
      args_.templates = io::ProjectDataDir() + "/templates/weighted.yaml";
    }
    if (args_.verifier_weights.empty()) {
      args_.verifier_weights = io::ProjectDataDir() + "/verifier/jointdeep.weights";
    }
    ResolveConfig();
    OpenInputs();
  }

  // The exit code: kExitOk, kExitFramesSkipped, kExitInterrupted or kExitError. An error after
  // the first frame was kept (a full disk, an unwritable picture, memory) is recorded in run.json
  // as status "failed" with its message, then thrown on.
  int Run();

 private:
  // The frame loop and Finish.
  int RunFrames();
  // run.json says "failed" and why, if it can still be written (on a full disk it may not: it
  // then keeps "running", which --resume continues as well).
  void RecordFailure(const std::string& why) noexcept;
  // run --resume: the arguments and configuration of the run in that folder, which must not
  // have finished.
  void ReadResumedRun();
  // The configuration: the replayed or given file over the defaults, then the command line's
  // overrides.
  void ResolveConfig();
  // The source (with poses and a reader thread when asked), the rig, the bank, the annotations
  // and the frame loop.
  void OpenInputs();
  // The output folder, run.json's start, config.yaml and the streamed files.
  void StartOutputs();
  // The first pair's rig check: a rig that does not fit stops the run before anything of it is
  // written, unless --ignore-rig-check.
  void CheckRigOnce(const StereoImages& images);
  // One processed frame's lines, rows and pictures; a frame a resumed run had done already
  // only feeds what the run gathers for its end (tracks, misses, health).
  void WriteFrame(const FrameInfo& frame, const StereoImages& images, const FrameOutput& out,
                  bool done_before);
  // What the pipeline chose on the first frame (rectified camera, matcher, ground range): logged,
  // and kept for run.json.
  void RecordGeometry(const pipeline::FramePipeline& p, const calib::StereoRig& sized);
  // Closes the streamed files, writes the end-of-run ones and the summary.
  int Finish(int skipped, bool interrupted, double wall_s, double reader_ms, int reader_frames);

  RunArgs args_;
  std::string command_line_;
  PipelineConfig config_;
  std::unique_ptr<common::FrameSource> source_;
  bool rig_from_bag_ = false;  // no --calib: the bag's CameraInfo pair
  std::string rig_source_;     // where the rig came from, for the log and run.json
  std::map<std::string, std::vector<common::ScoredBox>> annotated_;
  std::unique_ptr<pipeline::FrameLoop> loop_;
  std::unique_ptr<RunHealth> health_;
  // Declared before the files it holds: destroyed after them.
  std::unique_ptr<RunFolder> folder_;
  std::unique_ptr<RunOutputs> outputs_;
  nlohmann::json run_;
  std::string frames_total_;
  eval::EvaluationOptions miss_matching_;
  // run --resume: where the earlier run stopped.
  ResumePoint resume_;
  std::string resumed_started_;
  // The pass under way: its first one writes the frames; counters of its log lines.
  bool first_pass_ = true;
  bool frame_done_before_ = false;
  size_t done_in_pass_ = 0, skipped_in_pass_ = 0;
};

void RunSession::ReadResumedRun() {
  const std::string out = args_.resume;
  const std::string recorded = (fs::path(out) / "run.json").string();
  std::error_code ec;
  if (!fs::is_regular_file(recorded, ec)) {
    throw std::invalid_argument(out + ": no run.json: not a run folder, nothing to resume");
  }
  nlohmann::json run;
  try {
    run = nlohmann::json::parse(common::ReadTextFile(recorded));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(recorded + ": not a stereoped run.json (" + e.what() + ")");
  }
  const std::string status = run.value("status", "");
  if (status == "finished") {
    throw std::invalid_argument(recorded + ": the run finished (" +
                                std::to_string(run.value("frames_done", 0)) +
                                " frames): nothing to resume");
  }
  const std::string mcap = run.contains("args") ? run["args"].value("mcap", "") : "";
  if (!mcap.empty()) {
    // An MCAP file is written whole (its summary and footer at the end): it is not continued.
    throw std::invalid_argument(recorded + ": the run wrote " + mcap +
                                " (--mcap), which cannot be resumed: run it again");
  }
  RunArgs caller = args_;
  caller.out = out;
  args_ = ArgsFromRunJson(recorded, caller);
  args_.resume = out;
  if (args_.repeat != 1) {
    throw std::invalid_argument(recorded + ": a run with --repeat " + std::to_string(args_.repeat) +
                                " cannot be resumed");
  }
  resumed_started_ = run.value("started", "");
  spdlog::info("resuming the run in {} ({}, started {})", out,
               status.empty() ? "status unknown" : status, resumed_started_);
}

void RunSession::ResolveConfig() {
  // Everything that can fail on input is read and checked before the output folder is touched.
  config_ = !args_.config_text.empty()
                ? pipeline::ParsePipelineConfig(args_.config_text, args_.replay + " (config)",
                                                pipeline::DefaultPipelineConfig())
                : ConfigOrDefaults(args_.config);
  if (!args_.ground.empty()) config_.ground.mode = groundplane::ParseGroundMode(args_.ground);
  if (config_.ground.mode == groundplane::GroundMode::kFixed) {
    const std::string text = !args_.config_text.empty() ? args_.config_text
                             : args_.config.empty()     ? std::string()
                                                        : common::ReadTextFile(args_.config);
    if (!pipeline::YamlSetsField(text, "ground", "camera_height_m")) {
      spdlog::warn(
          "fixed ground plane without a camera height: using the default {:.2f} m, pitch {:.1f}, "
          "roll {:.1f} deg; set ground.camera_height_m (and pitch_deg, roll_deg) in --config to "
          "the rig's (a KITTI car's camera is at 1.65 m, the ETH platform's at ~0.96 m)",
          config_.ground.camera_height_m, config_.ground.pitch_deg, config_.ground.roll_deg);
    }
  }
  if (!args_.verifier.empty()) {
    config_.verifier.kind = verifier::ParseVerifierKind(args_.verifier);
  }
  if (args_.no_tracking) config_.tracking.enabled = false;
  if (!args_.tracks_report.empty()) {
    config_.tracking.report = pipeline::ParseTrackReport(args_.tracks_report);
  }
}

void RunSession::OpenInputs() {
  source_ = OpenRunSource(args_);
  if (!args_.poses.empty()) {
    source_ = io::WithPoses(std::move(source_), io::ReadPoseFile(args_.poses));
  }
  if (args_.threads >= 3) {
    // A third thread reads and decodes ahead; with two, the caller's thread reads between the
    // back-ends (FrameLoopOptions::overlap_front_end), which keeps both cores busy already.
    source_ = pipeline::Prefetch(std::move(source_));
  }
  // OpenCV's workers within a stage get the threads beyond the frame loop's.
  if (args_.threads >= 2) cv::setNumThreads(std::max(1, args_.threads - 2));
  // The rig: --calib, else the calibration beside the frames (KITTI's calib.txt), else a bag's
  // CameraInfo pair.
  rig_from_bag_ = args_.calib.empty() && !args_.bag.empty();
  if (args_.calib.empty() && !rig_from_bag_) {
    args_.calib = source_->CalibrationHint();
    if (args_.calib.empty()) {
      throw CLI::ValidationError("--calib", "is required: " + source_->Describe() +
                                                " comes with no calibration (calib.txt)");
    }
    spdlog::info("calibration {} (found beside the frames)", args_.calib);
  }
  const calib::StereoRig rig =
      !rig_from_bag_ ? io::ReadStereoRig(args_.calib)
      : io::IsRosbag2Path(args_.bag)
          ? io::ReadRosbag2Rig(args_.bag, args_.left_topic, args_.right_topic)
          : io::ReadBagRig(args_.bag, args_.left_topic, args_.right_topic);
  rig_source_ = rig.source;
  if (rig_from_bag_) {
    spdlog::info("rig from the bag's CameraInfo: {} ({}, baseline {:.4f} m, {}x{})", rig.source,
                 rig.rectified ? "rectified" : "raw", rig.baseline_m(), rig.image_size.width,
                 rig.image_size.height);
  }
  detector::TemplateBank bank = detector::ReadAnyTemplateBank(args_.templates);
  if (!args_.annotations.empty()) {
    for (common::FrameBoxes& f : io::ReadIdlFile(args_.annotations)) {
      annotated_[f.name] = std::move(f.boxes);
    }
  }
  pipeline::FrameLoopOptions loop_options;
  loop_options.overlap_front_end = args_.threads >= 2;
  loop_ = std::make_unique<pipeline::FrameLoop>(config_, rig, std::move(bank),
                                                args_.verifier_weights, loop_options);
  health_ = std::make_unique<RunHealth>(config_);
  miss_matching_.min_height_px = args_.min_height_px;
}

void RunSession::StartOutputs() {
  const bool resuming = !args_.resume.empty();
  folder_ = std::make_unique<RunFolder>(
      args_.out, resuming ? RunFolder::Mode::kResume : RunFolder::Mode::kNewRun);
  if (folder_->removed() > 0) {
    spdlog::info("{}: removed {} file(s) of an earlier run", args_.out, folder_->removed());
  }
  if (resuming) {
    resume_ = CutBackToCompleteFrames(args_.out, config_.tracking.enabled);
    spdlog::info(
        "{}: {} frames done (the last: frame {}){}; those are processed again without writing, "
        "for the ground plane's prior and the tracks of the frames after them",
        args_.out, resume_.frames_done, resume_.last_index,
        resume_.dropped_lines > 0
            ? fmt::format(", {} partial or unmatched line(s) cut off", resume_.dropped_lines)
            : "");
  }
  spdlog::info("{}, calibration {}", source_->Describe(), rig_source_);
  frames_total_ = source_->size() >= 0 ? std::to_string(source_->size()) : "?";

  run_ = {{"command", command_line_},
          {"version", STEREOPED_VERSION_DESCRIBE},
          {"args", ArgsJson(args_)},
          {"inputs",
           {{"calib",
             rig_from_bag_ ? nlohmann::json{{"camera_info", rig_source_}} : InputJson(args_.calib)},
            {"templates", InputJson(args_.templates)},
            {"verifier_weights", InputJson(args_.verifier_weights)},
            {"config", args_.config.empty() ? nlohmann::json() : InputJson(args_.config)},
            {"annotations",
             args_.annotations.empty() ? nlohmann::json() : InputJson(args_.annotations)},
            {"sequence", args_.sequence.empty()
                             ? nlohmann::json()
                             : nlohmann::json{{"path", fs::absolute(args_.sequence).string()},
                                              {"frames", source_->size()},
                                              {"first", args_.frames.first},
                                              {"last", args_.frames.last}}}}},
          {"source", source_->Describe()},
          {"started", LocalTime(std::time(nullptr))},
          {"status", "running"},
          {"config", pipeline::PipelineConfigToYaml(config_)}};
  if (resuming) {
    run_["resumed"] = {{"frames_kept", resume_.frames_done},
                       {"last_index_kept", resume_.last_index},
                       {"lines_cut_off", resume_.dropped_lines},
                       {"first_started", resumed_started_}};
  }
  WriteFileAtomically(folder_->Path("run.json"), RunJsonText(run_));
  WriteFileAtomically(folder_->Path("config.yaml"), pipeline::PipelineConfigToYaml(config_));

  std::vector<std::string> stages = {"read"};
  for (const std::string& s : pipeline::FramePipeline::StageNames()) stages.push_back(s);
  stages.push_back("write");
  outputs_ = std::make_unique<RunOutputs>(*folder_, stages, config_.tracking.enabled, resuming);
  if (!args_.mcap.empty()) {
    outputs_->mcap = std::make_unique<RunMcap>(
        args_.mcap, std::string("stereoped ") + STEREOPED_VERSION_DESCRIBE, args_.save_detections);
    spdlog::info("ROS 2 MCAP file {} (written as {} until the run ends)", args_.mcap,
                 outputs_->mcap->temporary());
  }
}

void RunSession::CheckRigOnce(const StereoImages& images) {
  if (health_->rig_checked()) return;
  const stereo::RigFitCheck& rig = health_->CheckRig(images, *loop_->pipeline());
  run_["rig_check"] = health_->RigCheckJson(!rig.passed() && args_.ignore_rig_check);
  if (!rig.passed() && !args_.ignore_rig_check) {
    throw std::invalid_argument(
        loop_->rig().source + ": " + rig.Explain() +
        ". Nothing was written; if the calibration is right after all, run again "
        "with --ignore-rig-check");
  }
  if (!rig.passed()) {
    spdlog::warn("{} (--ignore-rig-check: running on)", rig.Explain());
  } else if (rig.fit == stereo::RigFit::kNotMeasured) {
    spdlog::info("rig check: too few features matched on the first pair to say");
  }
}

void RunSession::WriteFrame(const FrameInfo& frame, const StereoImages& images,
                            const FrameOutput& out, bool done_before) {
  RunOutputs& o = *outputs_;
  health_->AddFrame(frame, out);
  pipeline::ScopedStageTimer t(&o.timing, "write");
  if (!args_.annotations.empty()) {
    const auto it = annotated_.find(frame.name);
    if (it == annotated_.end()) {
      o.unannotated.push_back(frame.index);
    } else {
      const std::vector<reports::Miss> m = reports::AttributeMisses(
          frame.index, it->second, out, loop_->pipeline()->rectifier(), miss_matching_);
      o.misses.insert(o.misses.end(), m.begin(), m.end());
    }
  }
  const bool tracking = config_.tracking.enabled;
  if (tracking) o.history.Add(out.tracks);
  if (done_before) {
    spdlog::info("[{}/{}] frame {}: done before the run was resumed",
                 done_in_pass_ + skipped_in_pass_, frames_total_, frame.index);
    return;
  }
  o.jsonl.WriteLine(pipeline::FrameRecord(frame, out).dump());
  common::FrameBoxes idl_frame;
  idl_frame.name = frame.name;
  for (const pipeline::FrameDetection& d : out.detections) {
    idl_frame.boxes.push_back({d.full_body_raw, d.detection.score, true});
  }
  o.idl.WriteLine(io::IdlLine(idl_frame, true) + ";");
  ++o.idl_lines;
  if (tracking) {
    for (const std::string& row : pipeline::TracksCsvRows(frame, out)) {
      o.tracks_csv->WriteLine(row);
    }
  }
  std::string overlay_png;
  if (args_.save_detections) {
    // Encoded once, for the PNG file and the MCAP file's overlay.
    const std::string path = folder_->Path(FramePngName(frame, "detections"));
    try {
      overlay_png = io::EncodePng(pipeline::DrawDetections(
          images.left, out.detections, out.rois_raw, tracking ? &o.history : nullptr));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    WriteFileAtomically(path, overlay_png);
  }
  if (o.mcap) {
    o.mcap->WriteFrame(frame, images, out, loop_->pipeline()->rectifier().geometry(),
                       args_.save_detections ? &overlay_png : nullptr);
  }
  if (args_.save_depth) {
    WritePngAtomically(
        folder_->Path(FramePngName(frame, "disparity")),
        reports::ColorizeDisparity(out.disparity.disparity_px,
                                   loop_->pipeline()->disparity_options().num_disparities_px));
  }
  if (args_.save_labels) {
    WritePngAtomically(
        folder_->Path(FramePngName(frame, "labels")),
        reports::DrawStructureLabels(loop_->pipeline()->rectifier().RectifyLeft(images.left),
                                     out.labels.pixel_labels, out.labels.stride));
  }
  // The counter is the frame's place in the sequence (skipped frames count), so that it ends at
  // the total.
  spdlog::info(
      "[{}/{}{}] frame {}: {} people, {} ROIs, ground {} ({:.2f} m, pitch "
      "{:.1f}, roll {:.1f} deg)",
      done_in_pass_ + skipped_in_pass_, frames_total_,
      skipped_in_pass_ > 0 ? fmt::format(", {} skipped", skipped_in_pass_) : "", frame.index,
      out.detections.size(), out.rois.rois.size(), out.ground.Describe(), out.ground.plane.d,
      out.ground.plane.pitch_deg(), out.ground.plane.roll_deg());
}

void RunSession::RecordGeometry(const pipeline::FramePipeline& p, const calib::StereoRig& sized) {
  const cv::Size rectified = p.rectifier().geometry().size;
  spdlog::info("rectified: f = {:.1f} px, baseline = {:.3f} m, {}x{} (raw {}x{})",
               p.rectifier().geometry().f_px, p.rectifier().geometry().baseline_m, rectified.width,
               rectified.height, sized.image_size.width, sized.image_size.height);
  const stereo::DisparityOptions& d = p.disparity_options();
  const double s = d.processing_scale;
  const stereo::RectifiedGeometry& g = p.rectifier().geometry();
  const double f_b = g.f_px * g.baseline_m;
  // What `auto` chose, for whoever compares runs: written with the rest at the end.
  run_["rectified"] = {{"width", rectified.width},
                       {"height", rectified.height},
                       {"raw_width", sized.image_size.width},
                       {"raw_height", sized.image_size.height},
                       {"f_px", g.f_px},
                       {"baseline_m", g.baseline_m}};
  run_["matcher"] = {{"processing_scale", s},
                     {"num_disparities_px", d.num_disparities_px},
                     {"scale_was_auto", config_.disparity.processing_scale == 0.0},
                     {"range_was_auto", config_.disparity.num_disparities_px == 0}};
  spdlog::info(
      "matcher: scale {:.3f}{} ({}x{}), {} px search range at full resolution (nearest "
      "depth {:.2f} m); one disparity px spans {:.2f} m at 15 m",
      s, config_.disparity.processing_scale == 0.0 ? " (auto)" : "",
      // cv::resize's size: halves round to even (1241 px at 1/2 is 620).
      cvRound(rectified.width * s), cvRound(rectified.height * s), d.num_disparities_px,
      f_b / (d.min_disparity_px + d.num_disparities_px),
      15.0 * 15.0 / stereo::DisparityAt1mPx(d, g));
  const groundplane::GroundPlaneOptions& gp = p.ground_options();
  run_["ground"] = {{"max_range_m", gp.max_range_m},
                    {"depth_noise_per_m2", gp.depth_noise_per_m2},
                    {"range_was_auto", config_.ground.max_range_m == 0.0},
                    {"noise_was_auto", config_.ground.depth_noise_per_m2 == 0.0}};
  if (gp.mode == groundplane::GroundMode::kEstimated) {
    spdlog::info("ground: candidates to {:.1f} m{}, depth noise {:.5f} z^2{}", gp.max_range_m,
                 config_.ground.max_range_m == 0.0 ? " (auto)" : "", gp.depth_noise_per_m2,
                 config_.ground.depth_noise_per_m2 == 0.0 ? " (auto)" : "");
  }
}

int RunSession::Run() {
  StartOutputs();
  try {
    return RunFrames();
  } catch (const std::exception& e) {
    RecordFailure(e.what());
    throw;
  }
}

void RunSession::RecordFailure(const std::string& why) noexcept {
  if (!folder_ || !folder_->kept()) return;  // nothing of the run stays
  try {
    run_["status"] = "failed";
    run_["error"] = why;
    run_["ended"] = LocalTime(std::time(nullptr));
    run_["frames_done"] = outputs_ ? outputs_->timing.frame_count() : 0;
    WriteFileAtomically(folder_->Path("run.json"), RunJsonText(run_));
  } catch (const std::exception& e) {
    spdlog::warn(
        "{}: the failure could not be recorded ({}); it still says running, and "
        "run --resume continues it as well",
        folder_->Path("run.json"), e.what());
  }
}

int RunSession::RunFrames() {
  RunOutputs& o = *outputs_;
  int skipped = 0;
  double reader_ms = 0;  // --threads 3+: the reader thread's reading and decoding
  int reader_frames = 0;
  bool interrupted = false;
  const StopSignals signals;
  const auto start = std::chrono::steady_clock::now();
  for (int pass = 0; pass < args_.repeat && !interrupted; ++pass) {
    if (pass > 0 && !source_->Rewind()) {
      spdlog::warn("{} cannot be replayed: --repeat stops after the first pass",
                   source_->Describe());
      break;
    }
    // With --repeat, later passes only time the frames: the detection files and pictures hold
    // the first pass (an .idl names a frame once), timing.csv a row per processed frame.
    first_pass_ = pass == 0;
    done_in_pass_ = 0;
    skipped_in_pass_ = 0;
    const auto pass_start = std::chrono::steady_clock::now();
    const pipeline::FrameLoopResult r = loop_->Run(
        *source_, &o.timing,
        [&](const FrameInfo& frame, const StereoImages& images, const FrameOutput& out) {
          ++done_in_pass_;
          CheckRigOnce(images);
          folder_->Keep();
          if (frame.read_ms >= 0) {
            reader_ms += frame.read_ms;
            ++reader_frames;
          }
          frame_done_before_ = frame.index <= resume_.last_index;
          if (first_pass_) WriteFrame(frame, images, out, frame_done_before_);
        },
        [&](const FrameInfo& frame, const std::string& reason) {
          ++skipped_in_pass_;
          spdlog::error("frame {} skipped: {}", frame.index, reason);
        },
        &g_stop,
        [&](const pipeline::FramePipeline& p, const calib::StereoRig& sized) {
          RecordGeometry(p, sized);
        },
        [&] {
          if (frame_done_before_) return;
          o.timing_csv.WriteLine(o.timing.CsvRow(static_cast<size_t>(o.timing.frame_count() - 1)));
          if (o.mcap) o.mcap->WriteTiming(o.stages, o.timing.LastFrameMs());
        });
    skipped += r.skipped;
    interrupted = r.interrupted;
    const double pass_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - pass_start).count();
    if (args_.repeat > 1) {
      spdlog::info("pass {}/{}: {} frames in {:.2f} s ({:.1f} fps, wall clock)", pass + 1,
                   args_.repeat, r.processed, pass_s, pass_s > 0 ? r.processed / pass_s : 0.0);
    }
  }
  if (o.timing.frame_count() == 0) {
    spdlog::error("no frame of {} could be processed (see the errors above); nothing written",
                  args_.sequence);
    return kExitError;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Finish(skipped, interrupted, wall_s, reader_ms, reader_frames);
}

int RunSession::Finish(int skipped, bool interrupted, double wall_s, double reader_ms,
                       int reader_frames) {
  RunOutputs& o = *outputs_;
  const bool tracking = config_.tracking.enabled;
  o.idl.CloseReplacingLastChar('.');
  o.jsonl.Close();
  o.timing_csv.Close();
  if (o.tracks_csv) {
    o.tracks_csv->Close();
    WritePngAtomically(folder_->Path("tracks_birdseye.png"), reports::DrawBirdsEye(o.history));
    run_["tracking"] = {{"report", pipeline::TrackReportName(config_.tracking.report)},
                        {"frame", o.history.world_frame() ? "world" : "ground"},
                        {"tracks", o.history.track_count()},
                        {"confirmed_tracks", o.history.confirmed_count()}};
    spdlog::info(
        "tracking: {} tracks ({} confirmed) in the {} frame; tracks.csv, "
        "tracks_birdseye.png",
        o.history.track_count(), o.history.confirmed_count(),
        o.history.world_frame() ? "world" : "ground");
  }
  WriteFileAtomically(folder_->Path("timing.json"), o.timing.Json());
  if (!args_.annotations.empty()) {
    WriteFileAtomically(folder_->Path("misses.csv"), reports::MissesCsv(o.misses));
    if (!o.unannotated.empty()) {
      spdlog::warn(
          "{}: {} frame(s) have no annotation line (first: {}); misses.csv covers the "
          "others",
          args_.annotations, o.unannotated.size(), o.unannotated.front());
    }
    const std::vector<int> counts = reports::CountMisses(o.misses);
    std::string by_stage;
    for (int s = 0; s < reports::kLostAtCount; ++s) {
      if (counts[s] > 0) {
        by_stage +=
            fmt::format(" {} {}", reports::LostAtName(static_cast<reports::LostAt>(s)), counts[s]);
      }
    }
    spdlog::info("{} missed people >= {} px (misses.csv){}{}", o.misses.size(), args_.min_height_px,
                 o.misses.empty() ? "" : ", lost at:", by_stage);
  }
  if (o.mcap) {
    o.mcap->Finish();
    run_["mcap"] = {{"path", fs::absolute(o.mcap->path()).string()},
                    {"frames", o.mcap->frames()},
                    {"messages", o.mcap->messages()}};
    spdlog::info("{}: {} frames, {} messages (ROS 2 MCAP)", o.mcap->path(), o.mcap->frames(),
                 o.mcap->messages());
  }
  health_->Report();
  run_["status"] = interrupted ? "interrupted" : "finished";
  run_["interrupted"] = interrupted;
  run_["ended"] = LocalTime(std::time(nullptr));
  run_["frames_done"] = o.timing.frame_count();
  run_["frames_skipped"] = skipped;
  run_["wall_s"] = wall_s;
  WriteFileAtomically(folder_->Path("run.json"), RunJsonText(run_));

  std::cout << o.timing.Table();
  std::cout << "wall clock: " << o.timing.frame_count() << " frames in "
            << fmt::format("{:.2f}", wall_s)
            << " s = " << fmt::format("{:.1f}", o.timing.frame_count() / std::max(wall_s, 1e-9))
            << " fps (reading, processing, writing and logging)";
  if (skipped > 0) std::cout << "; skipped " << skipped << " frame(s)";
  if (args_.threads >= 2) {
    std::cout << "\nthe front-end (rectify to roi) ran on its own thread beside the rest: the "
                 "stages overlap, and the wall clock beats their sum";
  }
  if (reader_frames > 0) {
    std::cout << fmt::format(
        "\nreader thread: {:.2f} ms per frame reading and decoding, beside the processing (the "
        "read column is the wait for it)",
        reader_ms / reader_frames);
  }
  std::cout << "\noutputs in " << fs::absolute(args_.out).string()
            << ": run.json detections.idl detections.jsonl timing.csv timing.json config.yaml"
            << (args_.save_depth ? " disparity_*.png" : "")
            << (args_.save_labels ? " labels_*.png" : "")
            << (args_.save_detections ? " detections_*.png" : "")
            << (tracking ? " tracks.csv tracks_birdseye.png" : "")
            << (args_.annotations.empty() ? "" : " misses.csv") << "\n";
  if (o.mcap) std::cout << "ROS 2 MCAP file: " << fs::absolute(o.mcap->path()).string() << "\n";
  if (interrupted) {
    spdlog::warn("interrupted after {} frames; every file holds the frames done",
                 o.timing.frame_count());
    return kExitInterrupted;
  }
  return skipped > 0 ? kExitFramesSkipped : kExitOk;
}

}  // namespace

int RunFrames(RunArgs args, const std::string& command_line) {
  RunSession session(std::move(args), command_line);
  return session.Run();
}

}  // namespace stereoped::app
