#pragma once
// The jointDeep verifier's training, validation and report sets, from ../shared/data and the
// frame loop's own runs:
//  - positives: the INRIA Person training crops (inria_person_crops/pos_96x160, 1,208 people and
//    their mirror images), the MIT CBCL crops (pos_64x128; exact duplicates dropped) and the
//    annotated people of the fitting ETH frames. Every training presentation renders the person
//    as the frame loop would show it (positive_rendering.h): shrunk to a height the pipeline
//    sees (50-300 px), the verifier box off by the error the detector and the proposals make
//    (box_jitter.h, measured on the fitting runs), and a camera's brightness, contrast, blur,
//    noise or gray;
//  - negatives: windows at the 3:1 aspect of the ETH fitting frames and the INRIA samples away
//    from every annotated person (random positions and sizes, and windows shifted and scaled
//    off each person); the frame loop's own candidates (its false positives: poles, posts,
//    trunks, signs) on annotated runs away from every person and on people-free runs, cut with
//    the frame loop's own verifier box (run_candidates.h), each shown hard_negative_repeats
//    times; and random windows of the people-free runs' frames. They get the same camera
//    changes as the positives, so that no camera change tells the classes apart.
//    ETH frame 0 (people, no annotation) and MIT's unverified negatives (they contain people)
//    are not used.
// Validation (it picks the epoch kept) is disjoint from training: a seeded fraction of the MIT
// crops and of the INRIA source images (a person, its mirror image and every other person of
// its photograph on one side), each rendered once at a seeded height and box error; ETH
// windows right of a column gap (training windows lie wholly left of it); one INRIA sample.
// The report set is the figure that decides, and trains or picks nothing: the frame loop's
// candidates on held-out runs, labelled by their annotations.

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "training/box_jitter.h"
#include "training/jointdeep_trainer.h"
#include "training/positive_rendering.h"
#include "training/run_candidates.h"
#include "verifier/jointdeep_input.h"

namespace stereoped::training {

struct VerifierDataOptions {
  std::string data_root;  // the shared data folder (../shared/data)
  uint64_t seed = 1;      // the split, the negative windows and the validation renderings
  // Fraction of the unique MIT crops, and of the INRIA source photographs, kept for validation.
  double validation_fraction = 0.2;
  bool use_mit = true;
  bool use_inria_crops = true;
  // The annotated people of the fitting ETH frames as positives (at least this tall).
  bool use_eth_people = true;
  double eth_person_min_height_px = 40;
  // ETH frames are 640 px wide; training windows lie in x < 400, validation windows in x >= 440.
  int eth_train_max_x = 400;
  int eth_validation_min_x = 440;
  // The ETH Bahnhof frames negatives are cut from (1-5 are annotated; a cross-validation fold
  // uses its own).
  int eth_first_frame = 1;
  int eth_last_frame = 5;
  int eth_random_per_frame = 1200;     // training windows per ETH frame
  int eth_validation_per_frame = 200;  // validation windows per ETH frame
  int inria_random_per_image = 800;    // per INRIA sample image
  int shifted_per_person = 12;         // windows shifted/scaled off each annotated person
  double max_iou = 0.3;                // a negative overlaps every person less than this
  double min_height_px = 40;           // smallest negative window
  // How positives are rendered (and the camera changes of both classes), and the box error.
  RenderOptions render;
  BoxJitter jitter;
  // Measure the box error on hard_negative_runs' candidates that match their annotations
  // (falls back to `jitter` with fewer than 5 matches).
  bool measure_jitter = true;
  // Run folders (stereoped run) whose candidates are hard negatives. hard_negative_runs are
  // annotated by hard_negative_annotations (.idl): a frame gives only candidates away from its
  // people (IoU < max_iou), and a frame the file does not list is skipped (it may hold people
  // nobody annotated). people_free_runs are sequences without people: every candidate counts,
  // and people_free_random_per_frame random windows of each of their frames too.
  std::vector<std::string> hard_negative_runs;
  std::string hard_negative_annotations;
  std::vector<std::string> people_free_runs;
  int hard_negative_repeats = 5;
  int people_free_random_per_frame = 150;
  // The report set: held-out runs (annotated, or people-free) whose verified candidates are
  // labelled by the annotations (run_candidates.h). Trains and picks nothing.
  std::vector<std::string> report_runs;
  std::string report_annotations;
  std::vector<std::string> report_people_free_runs;
  // The frame loop's verifier boxes (the crop of every candidate, trained or reported).
  verifier::VerifierOptions verifier;

  void Check() const;
};

struct VerifierSample {
  int image = 0;    // index into VerifierTrainingSet::images
  cv::Rect2d box;   // positives: the person's 3:1 box; negatives: the window
  float label = 0;  // 1 person, 0 background
  bool mirror = false;
  // Training positives draw a rendering per presentation; validation positives keep `fixed`.
  bool render = false;
  bool has_fixed = false;
  Rendering fixed;
  double height_px = 0;  // the height the network sees it at (bands of the figures)
  std::string group;     // where it comes from: "inria", "mit", "eth_person", "eth_window",
                         // "inria_window", "hard", "people_free", "people_free_window",
                         // "candidate"
};

struct VerifierTrainingSet {
  std::vector<cv::Mat> images;
  std::vector<std::string> image_paths;
  std::vector<bool> image_gray;  // no colour (KITTI's gray pairs)
  std::vector<VerifierSample> train, validation, report;
  int mit_crops = 0, mit_duplicates = 0, inria_crops = 0, inria_photographs = 0, eth_people = 0;
  int hard_negatives = 0, people_free_windows = 0;
  int train_positives = 0, train_negatives = 0, validation_positives = 0, validation_negatives = 0;
  int report_positives = 0, report_negatives = 0;
  BoxJitter jitter;  // the box error positives are rendered with
  // The gray probability the positives are rendered with: the options' plus the share of gray
  // negatives, so that gray does not mean background.
  double positive_gray_probability = 0;
  std::string Summary() const;
};

// Throws std::runtime_error / std::invalid_argument naming a missing or unreadable file.
VerifierTrainingSet BuildVerifierTrainingSet(const VerifierDataOptions& options);

// The samples as the trainer reads them.
class VerifierSampleData : public training::TrainingData {
 public:
  VerifierSampleData(const VerifierTrainingSet& set, const std::vector<VerifierSample>& samples,
                     const verifier::JointDeepInputOptions& input,
                     const VerifierDataOptions& options);
  int size() const override { return static_cast<int>(samples_.size()); }
  float label(int i) const override { return samples_[i].label; }
  // augment: positives rendered afresh, negatives a fresh camera, every sample mirrored with
  // probability 1/2 (on top of its own mirror flag). Without: the fixed rendering, if any.
  void Input(int i, bool augment, std::mt19937_64* rng, float* out) const override;
  const VerifierSample& sample(int i) const { return samples_[i]; }
  const cv::Mat& image(int i) const { return set_.images[samples_[i].image]; }
  // The sample's window as the network sees it without augmentation, 8-bit BGR at its own
  // resolution and the box in it (the HOG baseline scores the same window).
  void View(int i, cv::Mat* image, cv::Rect2d* box) const;

 private:
  const VerifierTrainingSet& set_;
  const std::vector<VerifierSample>& samples_;
  verifier::JointDeepInputOptions input_;
  VerifierDataOptions options_;
  RenderOptions positive_render_;
  mutable RenderScratch scratch_;  // one user at a time
};

// The full-body box of a 64x128 MIT crop (the person spans rows ~19-115, centred), at 3:1.
cv::Rect2d MitFullBodyBox();
// The full-body box of a 96x160 INRIA crop: the person ~96 px tall in the 64x128 window at
// (16, 16), at 3:1.
cv::Rect2d InriaFullBodyBox();

}  // namespace stereoped::training
