#pragma once
// The runs of a batch (one `stereoped run` per manifest row, scheduled by GNU parallel or Slurm)
// pooled into one report: per recording and pooled recall / FPPI and log-average miss rate (each
// recording scored with its own annotations; a people-free recording's frames with nobody in
// them, so that its false positives count), frames run, scored and skipped, failed or missing
// runs, and the time per stage over every frame of every run.

#include <map>
#include <string>
#include <vector>

#include "eval/evaluation.h"
#include "io/manifest.h"
#include "pipeline/timing.h"
#include "reports/matplotlib_plots.h"

namespace stereoped::reports {

struct RecordingResult {
  std::string label, out;
  std::string source_kind;
  // run.json's status: "finished" (complete), "interrupted", "failed" (an error after frames
  // were written: run.json's "error"), "running" (the run died), or "missing" (no run.json:
  // never ran, or failed before writing anything).
  std::string status = "missing";
  int frames_done = 0, frames_skipped = 0;  // frames run (run.json's frames_done)
  std::string error;                        // run.json's error, for a failed run
  // run.json's rig check: its verdict ("fits", "swapped", "does_not_fit", "not_measured"; empty
  // for runs before the check was recorded), and whether the run was told to ignore a failure.
  // A failed check that was not overridden leaves no run at all (status "missing").
  std::string rig_fit;
  bool rig_check_overridden = false;
  // Scored: the row has annotations or is marked people-free, and the run finished.
  bool annotated = false;
  bool people_free = false;        // the manifest marks it people-free
  eval::EvaluationResult quality;  // people >= the options' min height; frames: those scored
  std::map<std::string, std::vector<double>> stage_ms;  // timing.csv's columns, per frame
};

struct BatchReport {
  std::string manifest;
  eval::EvaluationOptions options;
  std::vector<RecordingResult> recordings;
  eval::EvaluationResult pooled;  // every scored recording's frames, each with its annotations
  int scored = 0, finished = 0, failed = 0;
  int frames_run = 0;               // every recording's frames_done (scored or not)
  std::vector<std::string> stages;  // in timing.csv's order
  std::map<std::string, pipeline::SampleSummary> pooled_ms;  // per stage, every frame
};

// A run is complete when its run.json says "finished" (frames it skipped are counted, not a
// failure of the run).
bool RunComplete(const std::string& out);

// Reads every row's run folder. Throws std::invalid_argument naming a file that exists but
// cannot be read (a run.json that is not JSON, annotations that do not parse).
BatchReport PoolBatch(const io::Manifest& manifest, const eval::EvaluationOptions& options);

// report.json: what the runs found and how many frames they did; nothing that depends on the
// machine or the time (so that two runs of one batch give the same file).
std::string BatchReportJson(const BatchReport& report);
// timing.json: the time per stage pooled over every frame, and per recording.
std::string BatchTimingJson(const BatchReport& report);
// report.md: the tables, for people.
std::string BatchReportMarkdown(const BatchReport& report);
// recall_fppi.png and miss_rate_fppi.png in `dir`: every scored recording with people to find,
// and the pool.
std::vector<PlotRequest> BatchPlots(const BatchReport& report, const std::string& dir);

}  // namespace stereoped::reports
