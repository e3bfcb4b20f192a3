#include "training/verifier_training_set.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "common/options_check.h"
#include "detector/box_overlap.h"
#include "io/idl.h"
#include "io/image_file.h"
#include "io/pascal_annotation.h"
#include "io/run_records.h"

namespace stereoped::training {
using namespace stereoped::detector;  // NOLINT(google-build-using-namespace)
using namespace stereoped::verifier;  // NOLINT(google-build-using-namespace)
using namespace stereoped::io;        // NOLINT(google-build-using-namespace)
namespace fs = std::filesystem;
namespace {

cv::Rect2d AtAspect(const cv::Rect2d& box, double aspect) {
  const double w = box.height / aspect;
  return {box.x + box.width / 2 - w / 2, box.y, w, box.height};
}

bool AwayFromPeople(const cv::Rect2d& w, const std::vector<cv::Rect2d>& people, double max_iou) {
  for (const cv::Rect2d& p : people) {
    if (detector::IoU(w, p) >= max_iou || detector::IoU(w, AtAspect(p, 3.0)) >= max_iou)
      return false;
  }
  return true;
}

// Negative windows (3:1) inside `region` of an image, away from `people`: `random` at random
// positions and log-uniform heights, and `shifted_per_person` moved and scaled off each person.
std::vector<cv::Rect2d> NegativeWindows(const cv::Rect2d& region,
                                        const std::vector<cv::Rect2d>& people, int random,
                                        const VerifierDataOptions& o, std::mt19937_64* rng) {
  std::vector<cv::Rect2d> out;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double max_h = std::min(region.height * 0.95, region.width * 3.0 * 0.95);
  if (max_h < o.min_height_px) return out;
  auto inside = [&](const cv::Rect2d& w) {
    return w.x >= region.x && w.y >= region.y && w.x + w.width <= region.x + region.width &&
           w.y + w.height <= region.y + region.height;
  };
  for (int n = 0, tries = 0; n < random && tries < random * 20; ++tries) {
    const double h = o.min_height_px * std::pow(max_h / o.min_height_px, u(*rng));
    const double w = h / 3.0;
    const cv::Rect2d win(region.x + u(*rng) * (region.width - w),
                         region.y + u(*rng) * (region.height - h), w, h);
    if (!AwayFromPeople(win, people, o.max_iou)) continue;
    out.push_back(win);
    ++n;
  }
  for (const cv::Rect2d& person : people) {
    const cv::Rect2d p = AtAspect(person, 3.0);
    for (int n = 0, tries = 0; n < o.shifted_per_person && tries < o.shifted_per_person * 20;
         ++tries) {
      const double scale = std::exp(std::log(0.5) + u(*rng) * std::log(4.0));  // 0.5 .. 2
      const double h = p.height * scale, w = h / 3.0;
      const double cx = p.x + p.width / 2 + (u(*rng) * 3.0 - 1.5) * p.width;
      const double cy = p.y + p.height / 2 + (u(*rng) * 1.2 - 0.6) * p.height;
      const cv::Rect2d win(cx - w / 2, cy - h / 2, w, h);
      if (h < o.min_height_px || !inside(win) || !AwayFromPeople(win, people, o.max_iou)) continue;
      out.push_back(win);
      ++n;
    }
  }
  return out;
}

std::vector<std::string> SortedFiles(const std::string& dir, const std::string& extension) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == extension) files.push_back(e.path().string());
  }
  if (ec) throw std::runtime_error(dir + ": cannot list the folder (" + ec.message() + ")");
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

cv::Rect2d MitFullBodyBox() { return {16, 19, 32, 96}; }

void VerifierDataOptions::Check() const {
  const common::Violation violated("VerifierDataOptions");
  if (data_root.empty()) throw std::invalid_argument("VerifierDataOptions::data_root is empty");
  if (!(validation_fraction > 0 && validation_fraction < 1)) {
    violated("validation_fraction", validation_fraction, "in (0, 1)");
  }
  if (eth_validation_min_x <= eth_train_max_x) {
    violated("eth_validation_min_x", eth_validation_min_x, "> eth_train_max_x");
  }
  if (eth_first_frame < 1 || eth_last_frame < eth_first_frame) {
    violated("eth_last_frame", eth_last_frame, ">= eth_first_frame >= 1");
  }
  if (hard_negative_repeats < 1) violated("hard_negative_repeats", hard_negative_repeats, ">= 1");
  if (eth_random_per_frame < 0) violated("eth_random_per_frame", eth_random_per_frame, ">= 0");
  if (eth_validation_per_frame < 0) {
    violated("eth_validation_per_frame", eth_validation_per_frame, ">= 0");
  }
  if (inria_random_per_image < 0)
    violated("inria_random_per_image", inria_random_per_image, ">= 0");
  if (shifted_per_person < 0) violated("shifted_per_person", shifted_per_person, ">= 0");
  if (!(max_iou > 0 && max_iou < 1)) violated("max_iou", max_iou, "in (0, 1)");
  if (!(min_height_px >= 8)) violated("min_height_px", min_height_px, ">= 8");
  if (!(jitter_shift >= 0 && jitter_shift < 0.5))
    violated("jitter_shift", jitter_shift, "in [0, 0.5)");
  if (!(jitter_scale >= 0 && jitter_scale < 0.5))
    violated("jitter_scale", jitter_scale, "in [0, 0.5)");
}

std::string VerifierTrainingSet::Summary() const {
  std::ostringstream s;
  s << "MIT crops " << mit_crops << " (" << mit_duplicates << " duplicates dropped); "
    << hard_negatives << " hard negatives from runs; train " << train_positives << " positives + "
    << train_negatives << " negatives; validation " << validation_positives << " positives + "
    << validation_negatives << " negatives";
  return s.str();
}

VerifierTrainingSet BuildVerifierTrainingSet(const VerifierDataOptions& o) {
  o.Check();
  const fs::path root(o.data_root);
  VerifierTrainingSet set;
  std::mt19937_64 rng(o.seed);
  auto add_image = [&set](const std::string& path) {
    set.images.push_back(io::ReadImage(path));
    set.image_paths.push_back(path);
    return static_cast<int>(set.images.size()) - 1;
  };
  auto add = [](std::vector<VerifierSample>* to, int image, const cv::Rect2d& box, float label,
                bool mirror) {
    to->push_back({image, box, label, mirror});
  };

  // Positives: unique MIT crops, split by crop.
  const std::string mit_dir = (root / "mit_pedestrian_crops/pos_64x128").string();
  std::vector<std::string> mit = SortedFiles(mit_dir, ".ppm");
  if (mit.empty()) throw std::runtime_error(mit_dir + ": no .ppm crops found");
  std::unordered_map<size_t, int> seen;
  std::vector<int> crops;
  for (const std::string& path : mit) {
    const cv::Mat image = io::ReadImage(path);
    const size_t hash = std::hash<std::string>()(
        std::string(reinterpret_cast<const char*>(image.data), image.total() * image.elemSize()));
    if (seen.count(hash)) {
      ++set.mit_duplicates;
      continue;
    }
    set.images.push_back(image);
    set.image_paths.push_back(path);
    seen[hash] = static_cast<int>(set.images.size()) - 1;
    crops.push_back(static_cast<int>(set.images.size()) - 1);
  }
  set.mit_crops = static_cast<int>(crops.size());
  std::shuffle(crops.begin(), crops.end(), rng);
  const size_t n_val = static_cast<size_t>(std::lround(o.validation_fraction * crops.size()));
  for (size_t i = 0; i < crops.size(); ++i) {
    std::vector<VerifierSample>* to = i < n_val ? &set.validation : &set.train;
    add(to, crops[i], MitFullBodyBox(), 1.0f, false);
    add(to, crops[i], MitFullBodyBox(), 1.0f, true);
  }

  // ETH Bahnhof frames 1-5: windows left of the gap train, right of it validate.
  const std::string idl_path = (root / "eth_bahnhof/annotations/bahnhof-annot.idl").string();
  std::map<int, std::vector<cv::Rect2d>> eth_people;
  for (const IdlFrame& f : ReadIdlFile(idl_path)) {
    const int index = FrameIndexFromName(f.name);
    for (const IdlBox& b : f.boxes) eth_people[index].push_back(b.box);
  }
  for (int frame = o.eth_first_frame; frame <= o.eth_last_frame; ++frame) {
    if (!eth_people.count(frame)) {
      throw std::invalid_argument(idl_path + ": no annotation line for frame " +
                                  std::to_string(frame));
    }
    char name[64];
    std::snprintf(name, sizeof(name), "eth_bahnhof/stereo_pairs/image_%08d_0.png", frame);
    const int image = add_image((root / name).string());
    const cv::Mat& m = set.images[image];
    const cv::Rect2d train_region(0, 0, std::min(o.eth_train_max_x, m.cols), m.rows);
    const cv::Rect2d val_region(o.eth_validation_min_x, 0,
                                std::max(0, m.cols - o.eth_validation_min_x), m.rows);
    for (const cv::Rect2d& w :
         NegativeWindows(train_region, eth_people[frame], o.eth_random_per_frame, o, &rng)) {
      add(&set.train, image, w, 0.0f, false);
    }
    for (const cv::Rect2d& w :
         NegativeWindows(val_region, eth_people[frame], o.eth_validation_per_frame, o, &rng)) {
      add(&set.validation, image, w, 0.0f, false);
    }
  }

  // INRIA samples: the last image (sorted by name) validates, the others train.
  const std::string inria_dir = (root / "inria_person_samples").string();
  const std::vector<std::string> inria = SortedFiles(inria_dir, ".png");
  if (inria.size() < 2) throw std::runtime_error(inria_dir + ": expected at least 2 .png images");
  for (size_t i = 0; i < inria.size(); ++i) {
    const fs::path annotation =
        fs::path(inria_dir) / "annotations" / (fs::path(inria[i]).stem().string() + ".txt");
    const std::vector<cv::Rect2d> people = ReadPascalBoxes(annotation.string());
    const int image = add_image(inria[i]);
    const cv::Mat& m = set.images[image];
    const bool validation = i + 1 == inria.size();
    const int count = validation ? o.inria_random_per_image * 3 / 4 : o.inria_random_per_image;
    for (const cv::Rect2d& w :
         NegativeWindows(cv::Rect2d(0, 0, m.cols, m.rows), people, count, o, &rng)) {
      add(validation ? &set.validation : &set.train, image, w, 0.0f, false);
    }
  }
  // Hard negatives: the frame loop's own candidates away from the people.
  std::map<std::string, std::vector<cv::Rect2d>> hard_people;
  if (!o.hard_negative_annotations.empty()) {
    for (const IdlFrame& f : ReadIdlFile(o.hard_negative_annotations)) {
      for (const IdlBox& b : f.boxes) hard_people[f.name].push_back(b.box);
      hard_people[f.name];  // a listed frame without people
    }
  }
  if (!o.hard_negative_runs.empty() && o.hard_negative_annotations.empty()) {
    throw std::invalid_argument(
        "hard negatives from annotated runs need their annotations "
        "(hard_negative_annotations); people-free runs go in "
        "people_free_runs");
  }
  std::map<std::string, int> hard_images;
  std::vector<std::pair<std::string, bool>> runs;  // folder, annotated
  for (const std::string& r : o.hard_negative_runs) runs.emplace_back(r, true);
  for (const std::string& r : o.people_free_runs) runs.emplace_back(r, false);
  for (const auto& [run, annotated] : runs) {
    for (const RecordedFrame& f : ReadRunRecords(run)) {
      const auto people = annotated ? hard_people.find(f.name) : hard_people.end();
      if (annotated && people == hard_people.end()) continue;
      if (!hard_images.count(f.left_image)) hard_images[f.left_image] = add_image(f.left_image);
      const int image = hard_images[f.left_image];
      for (const RecordedCandidate& c : f.candidates) {
        const cv::Rect2d w = AtAspect(c.box, 3.0);
        if (people != hard_people.end() && !AwayFromPeople(w, people->second, o.max_iou)) continue;
        if (!(w.height >= o.min_height_px / 2)) continue;
        for (int r = 0; r < o.hard_negative_repeats; ++r)
          add(&set.train, image, w, 0.0f, r % 2 == 1);
        ++set.hard_negatives;
      }
    }
  }
  for (const VerifierSample& s : set.train)
    (s.label > 0.5f ? set.train_positives : set.train_negatives)++;
  for (const VerifierSample& s : set.validation) {
    (s.label > 0.5f ? set.validation_positives : set.validation_negatives)++;
  }
  return set;
}

VerifierSampleData::VerifierSampleData(const VerifierTrainingSet& set,
                                       const std::vector<VerifierSample>& samples,
                                       const verifier::JointDeepInputOptions& input,
                                       const VerifierDataOptions& options)
    : set_(set), samples_(samples), input_(input), options_(options) {}

void VerifierSampleData::Input(int i, bool augment, std::mt19937_64* rng, float* out) const {
  const VerifierSample& s = samples_[i];
  cv::Rect2d box = s.box;
  bool mirror = s.mirror;
  if (augment && rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    if (s.label > 0.5f) {
      const double scale = 1.0 + options_.jitter_scale * u(*rng);
      const double cx = box.x + box.width / 2 + options_.jitter_shift * box.width * u(*rng);
      const double cy = box.y + box.height / 2 + options_.jitter_shift * box.height * u(*rng);
      box = cv::Rect2d(cx - box.width * scale / 2, cy - box.height * scale / 2, box.width * scale,
                       box.height * scale);
    }
    if ((*rng)() & 1) mirror = !mirror;
  }
  verifier::MakeJointDeepInput(set_.images[s.image], box, input_, mirror, out, &scratch_);
}

}  // namespace stereoped::training
