#include "reports/batch_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "eval/scored_frames.h"
#include "io/idl.h"
#include "reports/plot.h"

namespace stereoped::reports {
namespace fs = std::filesystem;
namespace {

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": not JSON (" + e.what() + ")");
  }
}

// timing.csv's stage columns ("<stage>_ms"), per frame.
void ReadTiming(const std::string& path, RecordingResult* r, std::vector<std::string>* order) {
  std::ifstream in(path);
  if (!in) return;  // a run without timing (it did no frame) adds none
  std::string line;
  if (!std::getline(in, line)) return;
  std::vector<std::string> columns;
  {
    std::istringstream h(line);
    std::string c;
    while (std::getline(h, c, ',')) columns.push_back(c);
  }
  for (int number = 2; std::getline(in, line); ++number) {
    std::istringstream row(line);
    std::string cell;
    for (size_t i = 0; std::getline(row, cell, ','); ++i) {
      if (i >= columns.size()) break;
      const std::string& c = columns[i];
      if (c.size() < 4 || c.compare(c.size() - 3, 3, "_ms") != 0) continue;
      const std::string stage = c.substr(0, c.size() - 3);
      try {
        r->stage_ms[stage].push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw std::invalid_argument(path + ":" + std::to_string(number) + ": " + c + " '" + cell +
                                    "' is not a number");
      }
      if (std::find(order->begin(), order->end(), stage) == order->end()) {
        order->push_back(stage);
      }
    }
  }
}

// Recall and the miss rate need people to find: null (JSON) or "-" (tables) without them.
bool HasPeople(const eval::EvaluationResult& q) { return q.ground_truth > 0; }

nlohmann::json QualityJson(const eval::EvaluationResult& q) {
  nlohmann::json recall = nlohmann::json::object();
  for (double f : eval::SummaryFppi()) {
    recall[fmt::format("{:g}", f)] = HasPeople(q) ? nlohmann::json(q.RecallAtFppi(f)) : nullptr;
  }
  return {
      {"frames_scored", q.frames},
      {"people_free_frames", q.people_free_frames},
      {"people", q.ground_truth},
      {"ignored_people", q.ignored_ground_truth},
      {"detections", q.detections},
      {"true_positives", q.true_positives},
      {"false_positives", q.false_positives},
      {"false_positives_per_frame", q.FalsePositivesPerFrame()},
      {"recall_at_fppi", recall},
      {"log_average_miss_rate", HasPeople(q) ? nlohmann::json(q.log_average_miss_rate) : nullptr}};
}

}  // namespace

bool RunComplete(const std::string& out) {
  const fs::path run_json = fs::path(out) / "run.json";
  std::error_code ec;
  if (!fs::is_regular_file(run_json, ec)) return false;
  try {
    const nlohmann::json j = ReadJson(run_json.string());
    return j.value("status", std::string()) == "finished";
  } catch (const std::exception&) {
    return false;
  }
}

BatchReport PoolBatch(const io::Manifest& manifest, const eval::EvaluationOptions& options) {
  BatchReport b;
  b.manifest = manifest.path;
  b.options = options;
  std::vector<common::FrameBoxes> all_annotations, all_detections;
  int people_free_frames = 0;
  for (const io::ManifestRow& row : manifest.rows) {
    RecordingResult r;
    r.label = row.label;
    r.out = row.out;
    r.source_kind = io::SourceKindName(row.kind);
    const fs::path run_json = fs::path(row.out) / "run.json";
    std::error_code ec;
    if (fs::is_regular_file(run_json, ec)) {
      const nlohmann::json j = ReadJson(run_json.string());
      r.status = j.value("status", std::string("running"));
      r.frames_done = j.value("frames_done", 0);
      r.frames_skipped = j.value("frames_skipped", 0);
      r.error = j.value("error", std::string());
      if (j.contains("rig_check") && j.at("rig_check").is_object()) {
        r.rig_fit = j.at("rig_check").value("fit", std::string());
        r.rig_check_overridden = j.at("rig_check").value("overridden", false);
      }
    }
    if (r.status == "finished") {
      ++b.finished;
      ReadTiming((fs::path(row.out) / "timing.csv").string(), &r, &b.stages);
    } else {
      ++b.failed;
    }
    b.frames_run += r.frames_done;
    r.people_free = row.people_free;
    if (r.status == "finished" && (row.people_free || !row.annotations.empty())) {
      const std::string detections_path = (fs::path(row.out) / "detections.idl").string();
      // Frames without an annotation line inside the annotated range are people-free, as in
      // `stereoped eval`; a recording marked people-free has nobody in any frame.
      const eval::ScoredFrames frames =
          row.people_free ? eval::PeopleFreeFrames(io::ReadIdlFile(detections_path))
                          : eval::SelectScoredFrames(io::ReadIdlFile(row.annotations),
                                                     io::ReadIdlFile(detections_path));
      if (frames.detections.empty()) {
        throw std::invalid_argument(manifest.path + ":" + std::to_string(row.line) + ": " +
                                    row.label + ": none of its frames is named in " +
                                    row.annotations +
                                    " or lies inside the frames it covers: " + "nothing to score");
      }
      r.annotated = true;
      r.quality = eval::Evaluate(frames, options,
                                 row.people_free ? std::string(io::kPeopleFree) : row.annotations,
                                 detections_path);
      ++b.scored;
      // In the pool, a frame is "label/name": recordings of one sequence stay apart.
      std::set<std::string> scored;
      for (common::FrameBoxes f : frames.detections) {
        scored.insert(f.name);
        f.name = row.label + "/" + f.name;
        all_detections.push_back(std::move(f));
      }
      for (common::FrameBoxes f : frames.annotations) {
        if (!scored.count(f.name)) continue;
        f.name = row.label + "/" + f.name;
        all_annotations.push_back(std::move(f));
      }
      people_free_frames += r.quality.people_free_frames;
    }
    b.recordings.push_back(std::move(r));
  }
  if (b.scored > 0) {
    b.pooled = eval::Evaluate(all_annotations, all_detections, options);
    b.pooled.people_free_frames = people_free_frames;
  }
  for (const std::string& stage : b.stages) {
    std::vector<double> all;
    for (const RecordingResult& r : b.recordings) {
      const auto it = r.stage_ms.find(stage);
      if (it != r.stage_ms.end()) all.insert(all.end(), it->second.begin(), it->second.end());
    }
    b.pooled_ms[stage] = pipeline::SummariseSample(all);
  }
  return b;
}

std::string BatchReportJson(const BatchReport& report) {
  nlohmann::json recordings = nlohmann::json::array();
  int frames = 0, skipped = 0;
  for (const RecordingResult& r : report.recordings) {
    frames += r.frames_done;
    skipped += r.frames_skipped;
    nlohmann::json j = {
        {"label", r.label},
        {"source", r.source_kind},
        {"status", r.status},
        {"people_free", r.people_free},
        {"frames_done", r.frames_done},
        {"frames_skipped", r.frames_skipped},
        {"rig_fit", r.rig_fit.empty() ? nlohmann::json() : nlohmann::json(r.rig_fit)},
        {"rig_check_overridden", r.rig_check_overridden},
        {"quality", r.annotated ? QualityJson(r.quality) : nlohmann::json()}};
    if (!r.error.empty()) j["error"] = r.error;
    recordings.push_back(j);
  }
  const nlohmann::json j = {
      {"manifest", report.manifest},
      {"matching",
       {{"min_height_px", report.options.min_height_px}, {"iou", report.options.iou_threshold}}},
      {"recordings", recordings},
      {"counts",
       {{"recordings", report.recordings.size()},
        {"finished", report.finished},
        {"failed_or_missing", report.failed},
        {"scored", report.scored},
        {"frames_done", frames},
        {"frames_scored", report.scored > 0 ? report.pooled.frames : 0},
        {"frames_skipped", skipped}}},
      {"pooled", report.scored > 0 ? QualityJson(report.pooled) : nlohmann::json()}};
  return j.dump(2) + "\n";
}

std::string BatchTimingJson(const BatchReport& report) {
  auto summary = [](const pipeline::SampleSummary& s) {
    return nlohmann::json{{"frames", s.count},
                          {"mean_ms", s.mean},
                          {"median_ms", s.median},
                          {"p95_ms", s.p95},
                          {"max_ms", s.max}};
  };
  nlohmann::json pooled = nlohmann::json::object(), per = nlohmann::json::object();
  for (const std::string& stage : report.stages)
    pooled[stage] = summary(report.pooled_ms.at(stage));
  for (const RecordingResult& r : report.recordings) {
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [stage, values] : r.stage_ms)
      stages[stage] = summary(pipeline::SummariseSample(values));
    per[r.label] = stages;
  }
  return nlohmann::json{{"pooled", pooled}, {"recordings", per}}.dump(2) + "\n";
}

std::string BatchReportMarkdown(const BatchReport& report) {
  std::string md = "# Batch report\n\nManifest `" + report.manifest +
                   "`: " + std::to_string(report.recordings.size()) + " recordings, " +
                   std::to_string(report.finished) + " finished, " + std::to_string(report.failed) +
                   " failed or not run, " + std::to_string(report.scored) +
                   " scored against their annotations (people >= " +
                   fmt::format("{:g}", report.options.min_height_px) +
                   " px, IoU >= " + fmt::format("{:g}", report.options.iou_threshold) + ").\n\n";
  md +=
      "| recording | source | status | frames run (skipped) | frames scored | people | TP / FP | "
      "FP per frame | recall at 0.5 / 1 FPPI | LAMR |\n"
      "| --- | --- | --- | ---: | ---: | ---: | --- | ---: | --- | ---: |\n";
  // Without people to find (a people-free recording, an empty .idl) recall and LAMR are "-":
  // its false positives per frame are its figure.
  auto quality_cells = [](const eval::EvaluationResult& q) {
    const std::string recall =
        HasPeople(q) ? fmt::format("{:.2f} / {:.2f}", q.RecallAtFppi(0.5), q.RecallAtFppi(1.0))
                     : "-";
    const std::string lamr =
        HasPeople(q) ? fmt::format("{:.1f} %", 100.0 * q.log_average_miss_rate) : "-";
    return fmt::format("{} | {} | {} / {} | {:.2f} | {} | {}", q.frames, q.ground_truth,
                       q.true_positives, q.false_positives, q.FalsePositivesPerFrame(), recall,
                       lamr);
  };
  for (const RecordingResult& r : report.recordings) {
    // A run told to ignore a rig that does not fit is flagged: its figures are suspect.
    const std::string status = r.rig_check_overridden
                                   ? r.status + ", **rig check overridden** (" + r.rig_fit + ")"
                                   : r.status;
    md += fmt::format("| {}{} | {} | {} | {} ({}) | {} |\n", r.label,
                      r.people_free ? " (people-free)" : "", r.source_kind, status, r.frames_done,
                      r.frames_skipped,
                      r.annotated ? quality_cells(r.quality) : "- | - | - | - | - | -");
  }
  int skipped = 0;
  for (const RecordingResult& r : report.recordings) skipped += r.frames_skipped;
  if (report.scored > 0) {
    md += fmt::format("| **pooled** ({} scored) | | | {} ({}) | {} |\n", report.scored,
                      report.frames_run, skipped, quality_cells(report.pooled));
  }
  md += "\nFrames run: what the runs processed; frames scored: those with annotations, ";
  md += "frames inside an annotated range without a line and every frame of a people-free ";
  md += "recording (these count as people-free";
  md += report.scored > 0 ? fmt::format(": {} here)", report.pooled.people_free_frames) : ")";
  md += ".\n";
  if (!report.stages.empty()) {
    md +=
        "\nTime per stage over every frame of every finished run (ms):\n\n"
        "| stage | frames | mean | median | p95 | max |\n| --- | ---: | ---: | ---: | ---: | ---: "
        "|\n";
    for (const std::string& stage : report.stages) {
      const pipeline::SampleSummary& s = report.pooled_ms.at(stage);
      md += fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n", stage, s.count, s.mean,
                        s.median, s.p95, s.max);
    }
  }
  if (report.failed > 0) {
    md += "\nNot finished (run again: the batch scripts skip the rows that are complete):\n\n";
    for (const RecordingResult& r : report.recordings) {
      if (r.status != "finished") {
        md += "- " + r.label + ": " + r.status + " (" + r.out + ")" +
              (r.status == "missing" ? ": never ran, or stopped before writing anything (a rig "
                                       "that does not fit, a bad input: see its log)"
                                     : "") +
              (r.error.empty() ? "" : ": " + r.error) + "\n";
      }
    }
  }
  if (report.scored > 0 && HasPeople(report.pooled)) {
    md += "\n![recall against FPPI](recall_fppi.png)\n";
  }
  return md;
}

std::vector<PlotRequest> BatchPlots(const BatchReport& report, const std::string& dir) {
  std::vector<PlotSeries> series;
  // A recording with nobody to find has no recall curve (its false positives are in the pool).
  for (const RecordingResult& r : report.recordings) {
    if (r.annotated && HasPeople(r.quality)) series.push_back(MakePlotSeries(r.label, r.quality));
  }
  if (series.empty()) return {};
  series.push_back(MakePlotSeries("pooled", report.pooled));
  const std::string subtitle = fmt::format("{} recordings scored, people >= {:g} px", report.scored,
                                           report.options.min_height_px);
  return {
      RecallVsFppiPlot((fs::path(dir) / "recall_fppi.png").string(), series, subtitle, {}),
      MissRateVsFppiPlot((fs::path(dir) / "miss_rate_fppi.png").string(), series, subtitle, {})};
}

}  // namespace stereoped::reports
