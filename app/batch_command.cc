// `stereoped batch`: many recordings as one `stereoped run` per manifest row (io/manifest.h),
// scheduled by GNU parallel or Slurm (scripts/batch/), then pooled into one report.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/subcommand.h"
#include "io/data_dirs.h"
#include "io/manifest.h"
#include "io/output_files.h"
#include "reports/batch_report.h"

namespace stereoped::app {
namespace fs = std::filesystem;
namespace {

// POSIX shell quoting: 'text', with each ' written as '\''.
std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The row's `stereoped run`, its output into OUT.log beside the run folder.
std::string RunCommand(const io::ManifestRow& r, const std::string& program, int threads) {
  std::string c = Quoted(program) + " run";
  switch (r.kind) {
    case io::SourceKind::kSequence:
      c += " --sequence " + Quoted(r.source);
      break;
    case io::SourceKind::kVideo:
      c += " --video " + Quoted(r.source) + " --layout " + r.layout;
      break;
    case io::SourceKind::kBag:
      c += " --bag " + Quoted(r.source) + " --left-topic " + Quoted(r.left_topic) +
           " --right-topic " + Quoted(r.right_topic);
      break;
  }
  if (!r.rig.empty()) c += " --calib " + Quoted(r.rig);
  if (!r.config.empty()) c += " --config " + Quoted(r.config);
  if (r.first) c += " --first " + std::to_string(*r.first);
  if (r.last) c += " --last " + std::to_string(*r.last);
  if (r.ignore_rig_check) c += " --ignore-rig-check";
  // A row killed half-way (a requeued task, a rerun of the script) continues where it stopped;
  // its log keeps every attempt.
  c += " --out " + Quoted(r.out) + " --threads " + std::to_string(threads) +
       " --continue-interrupted";
  return c + " >> " + Quoted(r.out + ".log") + " 2>&1";
}

}  // namespace

int RunBatch(int argc, char** argv) {
  CLI::App cli{
      "Many recordings: one `stereoped run` per row of a manifest, scheduled by GNU parallel\n"
      "or Slurm (scripts/batch/parallel.sh, scripts/batch/slurm_submit.sh), then pooled.\n"
      "A manifest is tab-separated with a header row; columns label and source are required,\n"
      "rig, config, annotations, first, last, layout, left_topic, right_topic, out and\n"
      "rig_check (stop | ignore: --ignore-rig-check, flagged in the report) optional;\n"
      "relative paths resolve against its folder (docs/cluster.md). annotations is an .idl, or\n"
      "people-free for a recording with nobody in it (its false positives per frame are\n"
      "reported, recall and LAMR are '-'). A row's run folder is OUT_ROOT/label unless it\n"
      "names one, its log OUT.log beside it.\n"
      "  batch commands MANIFEST   the rows' commands, one shell line each, for a scheduler;\n"
      "                            rows whose run.json says finished are left out (--all: not)\n"
      "  batch status MANIFEST     each row's state: finished, interrupted, failed, running, "
      "missing\n"
      "  batch report MANIFEST --out DIR   the pooled report: per recording and pooled\n"
      "                            recall/FPPI and LAMR (each with its own annotations), false\n"
      "                            positives per frame, frames run, scored and skipped, failed\n"
      "                            rows, time per stage, plots",
      "stereoped batch"};
  cli.require_subcommand(1);
  cli.fallthrough();  // --log-level after the verb too
  std::string manifest_path, out_root, log_level = "info";
  AddLogLevelOption(cli, &log_level);
  const auto add_common = [&](CLI::App* sub) {
    sub->add_option("manifest", manifest_path, "the manifest (.tsv)")->required();
    sub->add_option("--out-root", out_root,
                    "where rows without an out column run (default: MANIFEST_DIR/runs)");
  };
  CLI::App* commands = cli.add_subcommand("commands", "the rows' `stereoped run` commands");
  add_common(commands);
  bool all = false;
  int threads = 1;
  std::string program;
  commands->add_flag("--all", all, "also the rows whose run is complete");
  commands->add_option("--threads", threads, "each run's --threads (default 1: one core a run)")
      ->check(CLI::Range(1, 64));
  commands->add_option("--stereoped", program,
                       "the program the commands call (default: this one, by absolute path)");
  CLI::App* status = cli.add_subcommand("status", "each row's state");
  add_common(status);
  CLI::App* report = cli.add_subcommand("report", "the pooled report");
  add_common(report);
  std::string out;
  double min_height = 50;
  bool no_plots = false;
  report->add_option("--out", out, "report folder (created; its files are replaced)")->required();
  report->add_option("--min-height", min_height, "people lower than this (px) are ignored")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  report->add_flag("--no-plots", no_plots, "write the plots' .plot.json only");
  const int one_thread = 1;
  return ParseAndRun(cli, argc, argv, log_level, one_thread, [&] {
    const io::Manifest manifest = io::ReadManifest(manifest_path, out_root);
    if (commands->parsed()) {
      if (program.empty()) program = io::ProgramDir() + "/stereoped";
      int left_out = 0;
      for (const io::ManifestRow& r : manifest.rows) {
        if (!all && reports::RunComplete(r.out)) {
          ++left_out;
          continue;
        }
        std::cout << RunCommand(r, program, threads) << "\n";
      }
      if (left_out > 0) spdlog::info("{} row(s) complete, left out (--all: every row)", left_out);
      return kExitOk;
    }
    eval::EvaluationOptions options;
    options.min_height_px = min_height;
    const reports::BatchReport pooled = reports::PoolBatch(manifest, options);
    if (status->parsed()) {
      for (const reports::RecordingResult& r : pooled.recordings) {
        std::cout << r.label << "\t" << r.status << "\t" << r.frames_done << " frames\t"
                  << r.frames_skipped << " skipped\t" << r.out << "\n";
      }
      return kExitOk;
    }
    io::PrepareOutputDir(out);
    const fs::path dir(out);
    io::WriteFileAtomically((dir / "report.json").string(), reports::BatchReportJson(pooled));
    io::WriteFileAtomically((dir / "timing.json").string(), reports::BatchTimingJson(pooled));
    io::WriteFileAtomically((dir / "report.md").string(), reports::BatchReportMarkdown(pooled));
    const std::vector<reports::PlotRequest> plots = reports::BatchPlots(pooled, out);
    if (no_plots) {
      reports::WritePlotSpecs(plots);
    } else if (!plots.empty()) {
      WarnIfNotDrawn(reports::DrawPlots(plots));
    }
    std::cout << reports::BatchReportMarkdown(pooled);
    spdlog::info("report in {}: report.md report.json timing.json{}", fs::absolute(dir).string(),
                 plots.empty() ? "" : " recall_fppi.png miss_rate_fppi.png");
    if (pooled.failed > 0) {
      spdlog::warn("{} of {} recordings did not finish: {}", pooled.failed,
                   pooled.recordings.size(), "run the batch again (complete rows are skipped)");
    }
    return kExitOk;
  });
}

}  // namespace stereoped::app
