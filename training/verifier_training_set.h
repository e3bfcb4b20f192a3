#pragma once
// The jointDeep verifier's training and validation sets, from ../shared/data:
//  - positives: the MIT CBCL pedestrian crops (pos_64x128; exact duplicates dropped), the
//    full-body box of each crop at the 84x28 aspect, and its mirror image;
//  - negatives: windows at the 3:1 aspect cut from the ETH Bahnhof left frames 1-5 and the INRIA
//    samples, overlapping no annotated person (IoU < max_iou with each box and with its 3:1
//    version): random positions and sizes, and windows shifted and scaled from each person.
//    ETH frame 0 (people, no annotation) and MIT's unverified negatives (they contain people) are
//    not used;
//  - hard negatives (training only): the candidates of earlier runs of the frame loop (its own
//    false positives: poles, posts, trunks, signs) away from every annotated person, each shown
//    hard_negative_repeats times per epoch.
// Validation is disjoint from training: a seeded fraction of the MIT crops (with their mirror
// images), ETH windows right of a column gap (training windows lie wholly left of it), and one
// INRIA image.

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "training/jointdeep_trainer.h"
#include "verifier/jointdeep_input.h"

namespace stereoped::training {

struct VerifierDataOptions {
  std::string data_root;  // the shared data folder (../shared/data)
  uint64_t seed = 1;      // the split and the negative windows
  // Fraction of the unique MIT crops kept for validation: 0.2 leaves ~740 crops to train on and
  // ~185 (370 with mirrors) to measure with.
  double validation_fraction = 0.2;
  // ETH frames are 640 px wide; training windows lie in x < 400, validation windows in x >= 440.
  int eth_train_max_x = 400;
  int eth_validation_min_x = 440;
  // The ETH Bahnhof frames negatives are cut from (1-5 are annotated; a cross-validation fold
  // uses its own).
  int eth_first_frame = 1;
  int eth_last_frame = 5;
  int eth_random_per_frame = 1200;     // training windows per ETH frame
  int eth_validation_per_frame = 200;  // validation windows per ETH frame
  int inria_random_per_image = 800;    // per INRIA image
  int shifted_per_person = 12;         // windows shifted/scaled off each annotated person
  double max_iou = 0.3;                // a negative overlaps every person less than this
  double min_height_px = 40;           // smallest negative window
  // Training augmentation of positives: centre shifts up to +-jitter_shift of the box's width
  // (x) and height (y), scale up to +-jitter_scale; the depth box is never exact.
  double jitter_shift = 0.03;
  double jitter_scale = 0.05;
  // Run folders (stereoped run) whose candidates are hard negatives. hard_negative_runs are
  // annotated by hard_negative_annotations (.idl): a frame gives only candidates away from its
  // people (IoU < max_iou), and a frame the file does not list is skipped (it may hold people
  // nobody annotated). people_free_runs are sequences without people: every candidate counts.
  std::vector<std::string> hard_negative_runs;
  std::string hard_negative_annotations;
  std::vector<std::string> people_free_runs;
  int hard_negative_repeats = 5;

  void Check() const;
};

struct VerifierSample {
  int image = 0;    // index into VerifierTrainingSet::images
  cv::Rect2d box;   // full-body window in that image
  float label = 0;  // 1 person, 0 background
  bool mirror = false;
};

struct VerifierTrainingSet {
  std::vector<cv::Mat> images;
  std::vector<std::string> image_paths;
  std::vector<VerifierSample> train, validation;
  int mit_crops = 0, mit_duplicates = 0, hard_negatives = 0;
  int train_positives = 0, train_negatives = 0, validation_positives = 0, validation_negatives = 0;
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
  // augment: positives jittered, every sample mirrored with probability 1/2 (on top of its own
  // mirror flag).
  void Input(int i, bool augment, std::mt19937_64* rng, float* out) const override;
  const VerifierSample& sample(int i) const { return samples_[i]; }
  const cv::Mat& image(int i) const { return set_.images[samples_[i].image]; }

 private:
  const VerifierTrainingSet& set_;
  const std::vector<VerifierSample>& samples_;
  verifier::JointDeepInputOptions input_;
  VerifierDataOptions options_;
  mutable verifier::JointDeepInputScratch scratch_;  // one user at a time
};

// The full-body box of a 64x128 MIT crop (the person spans rows ~19-115, centred), at 3:1.
cv::Rect2d MitFullBodyBox();

}  // namespace stereoped::training
