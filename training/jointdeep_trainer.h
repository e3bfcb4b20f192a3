#pragma once
// Training jointDeep with the authors' recipe (JOINTDEEP.md): plain SGD, mini-batches of 50
// negatives + 10 positives, conv1 frozen for the first 10 mini-batches, a few epochs; the epoch
// kept is the one with the lowest validation loss. One deviation: the learning rate (below).

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "verifier/jointdeep_network.h"

namespace stereoped::training {

// The samples, as the trainer sees them: a label and a way to build the input (the caller owns
// the images and the augmentation).
class TrainingData {
 public:
  virtual ~TrainingData();
  virtual int size() const = 0;
  virtual float label(int i) const = 0;  // 1 person, 0 background
  // Writes sample i's input (JointDeepInputSize floats). `augment`: a random training variant
  // (e.g. mirrored, jittered) drawn from `rng`; false: the sample itself (validation).
  virtual void Input(int i, bool augment, std::mt19937_64* rng, float* out) const = 0;
};

struct JointDeepTrainerOptions {
  int epochs = 9;  // the recipe: 5-9 epochs
  // SGD step on the batch-mean gradient. The recipe's 0.025 barely moves this network from its
  // initialisation here (measured: after 2 epochs of 148 batches it still calls everything
  // background, validation accuracy 0.82 = the negative share); 0.25 converges in ~3 epochs.
  double learning_rate = 0.25;
  // The step of epoch e is learning_rate * learning_rate_decay^(e - 1): a step that converges
  // fast early keeps the validation loss jumping between epochs late (measured: 0.16 to 0.41
  // and back on the INRIA + MIT set at a constant 0.25).
  double learning_rate_decay = 1.0;
  int batch_positives = 10;  // the recipe's mini-batch: 10 positives + 50 negatives
  int batch_negatives = 50;
  int frozen_conv_batches = 10;  // conv1 frozen for the first 10 mini-batches (the recipe)
  // Each epoch shows every positive this many times (each time with a fresh random
  // augmentation); the negatives cycle through their shuffled list. 1 is one pass over the
  // positives; more gives more updates per epoch on a small positive set.
  int positive_repeats = 1;
  uint64_t seed = 1;  // shuffling and augmentation

  // Throws std::invalid_argument("JointDeepTrainerOptions::field = v. Violated constraint: ...").
  void Check() const;
};

struct EpochReport {
  int epoch = 0;  // 1-based
  int batches = 0;
  double train_loss = 0;           // mean cross-entropy over the epoch's training samples
  double validation_loss = 0;      // mean cross-entropy
  double validation_accuracy = 0;  // at probability 0.5
  double validation_auc = 0;
  double seconds = 0;
};

struct TrainingResult {
  verifier::JointDeepParams best_params;  // of the epoch with the lowest validation loss
  int best_epoch = 0;
  EpochReport best;
  std::vector<EpochReport> epochs;
  double seconds = 0;
};

struct ValidationFigures {
  double loss = 0, accuracy = 0, auc = 0;
  std::vector<float> probabilities;
};

// The network's figures on `data` (no augmentation).
ValidationFigures EvaluateJointDeep(const verifier::JointDeepNetwork& network,
                                    const TrainingData& data);

// Trains from `initial`; `on_epoch` (may be empty) is called after each epoch, for progress.
// Throws std::invalid_argument when a set lacks positives or negatives.
TrainingResult TrainJointDeep(const verifier::JointDeepArchitecture& arch,
                              const verifier::JointDeepParams& initial, const TrainingData& train,
                              const TrainingData& validation,
                              const JointDeepTrainerOptions& options,
                              const std::function<void(const EpochReport&)>& on_epoch = {});

}  // namespace stereoped::training
