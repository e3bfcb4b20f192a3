// `stereoped train-verifier`: trains the jointDeep verifier on the shared data and writes its
// weights file.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/subcommand.h"
#include "eval/binary_metrics.h"
#include "io/data_dirs.h"
#include "io/jointdeep_weights_io.h"
#include "io/output_files.h"
#include "training/jointdeep_trainer.h"
#include "training/verifier_training_set.h"
#include "verifier/hog_verifier.h"
#include "verifier/jointdeep_weights.h"

namespace stereoped::app {
using namespace stereoped::verifier;  // NOLINT(google-build-using-namespace)
using namespace stereoped::io;        // NOLINT(google-build-using-namespace)
using namespace stereoped::eval;      // NOLINT(google-build-using-namespace)
using namespace stereoped::training;  // NOLINT(google-build-using-namespace)
namespace {

struct TrainVerifierArgs {
  std::string data;
  std::string out;
  VerifierDataOptions data_options;
  training::JointDeepTrainerOptions trainer;
  uint64_t init_seed = 1;
  std::string log_level = "info";
  std::string command_line;
};

std::string Fixed(double v, int digits) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.*f", digits, v);
  return s;
}

// The stock HOG detector's AUC on the validation split, as a baseline for the log.
double HogValidationAuc(const VerifierSampleData& validation) {
  const verifier::HogVerifier hog{verifier::CandidateOptions{}};
  std::vector<float> margins, labels;
  for (int i = 0; i < validation.size(); ++i) {
    cv::Mat image = validation.image(i);
    cv::Rect2d box = validation.sample(i).box;
    if (validation.sample(i).mirror) {
      cv::flip(image, image, 1);
      box.x = image.cols - box.x - box.width;
    }
    margins.push_back(static_cast<float>(hog.Margin(image, box)));
    labels.push_back(validation.label(i));
  }
  return eval::RocAuc(margins, labels);
}

int Train(const TrainVerifierArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  PrepareOutputDir(std::filesystem::path(args.out).parent_path().empty()
                       ? "."
                       : std::filesystem::path(args.out).parent_path().string());
  VerifierDataOptions data_options = args.data_options;
  data_options.data_root = args.data;
  const VerifierTrainingSet set = BuildVerifierTrainingSet(data_options);
  spdlog::info("training set from {}: {}", args.data, set.Summary());

  verifier::JointDeepWeights weights;
  const VerifierSampleData train(set, set.train, weights.input, data_options);
  const VerifierSampleData validation(set, set.validation, weights.input, data_options);
  const verifier::JointDeepParams initial = verifier::InitialParams(weights.arch, args.init_seed);
  spdlog::info(
      "jointDeep: {} parameters; SGD lr {}, batches of {} + {}, {} epochs, conv frozen "
      "for {} batches, positives x{} per epoch",
      verifier::ParamCount(weights.arch), args.trainer.learning_rate, args.trainer.batch_positives,
      args.trainer.batch_negatives, args.trainer.epochs, args.trainer.frozen_conv_batches,
      args.trainer.positive_repeats);
  const training::TrainingResult result = training::TrainJointDeep(
      weights.arch, initial, train, validation, args.trainer, [&](const training::EpochReport& e) {
        spdlog::info(
            "epoch {}/{}: {} batches, train loss {:.4f}, validation loss {:.4f}, "
            "accuracy {:.4f}, AUC {:.4f} ({:.1f} s)",
            e.epoch, args.trainer.epochs, e.batches, e.train_loss, e.validation_loss,
            e.validation_accuracy, e.validation_auc, e.seconds);
      });
  const double hog_auc = HogValidationAuc(validation);
  spdlog::info(
      "best epoch {}: validation loss {:.4f}, accuracy {:.4f}, AUC {:.4f}; stock HOG on "
      "the same split: AUC {:.4f}",
      result.best_epoch, result.best.validation_loss, result.best.validation_accuracy,
      result.best.validation_auc, hog_auc);

  weights.params = result.best_params;
  auto& t = weights.training;
  t["command"] = args.command_line;
  t["data_seed"] = std::to_string(data_options.seed);
  t["init_seed"] = std::to_string(args.init_seed);
  t["sgd_seed"] = std::to_string(args.trainer.seed);
  t["epochs"] = std::to_string(args.trainer.epochs);
  t["learning_rate"] = Fixed(args.trainer.learning_rate, 4);
  t["batch"] = std::to_string(args.trainer.batch_positives) + " positives + " +
               std::to_string(args.trainer.batch_negatives) + " negatives";
  t["frozen_conv_batches"] = std::to_string(args.trainer.frozen_conv_batches);
  t["positive_repeats"] = std::to_string(args.trainer.positive_repeats);
  t["data"] = set.Summary();
  t["best_epoch"] = std::to_string(result.best_epoch);
  t["validation_loss"] = Fixed(result.best.validation_loss, 4);
  t["validation_accuracy"] = Fixed(result.best.validation_accuracy, 4);
  t["validation_auc"] = Fixed(result.best.validation_auc, 4);
  t["hog_validation_auc"] = Fixed(hog_auc, 4);
  t["training_seconds"] = Fixed(result.seconds, 0);
  WriteFileAtomically(args.out, io::JointDeepWeightsText(weights));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "best epoch " << result.best_epoch << " of " << args.trainer.epochs
            << ": validation accuracy " << Fixed(result.best.validation_accuracy, 4) << ", ROC AUC "
            << Fixed(result.best.validation_auc, 4) << " (stock HOG: " << Fixed(hog_auc, 4)
            << ")\ntraining " << Fixed(result.seconds, 0) << " s, total " << Fixed(wall, 0)
            << " s; weights written to " << args.out << "\n";
  return kExitOk;
}

}  // namespace

int RunTrainVerifier(int argc, char** argv) {
  CLI::App cli{
      "Train the jointDeep appearance verifier and write its weights file.\n"
      "Positives: the MIT pedestrian crops (duplicates dropped) and their mirror images;\n"
      "negatives: 3:1 windows from ETH Bahnhof frames 1-5 and the INRIA samples away from the\n"
      "annotated people. A seeded, disjoint validation split picks the epoch kept (lowest\n"
      "validation loss) and gives the reported accuracy and ROC AUC. Plain SGD as the jointDeep\n"
      "recipe: mini-batches of 10 positives + 50 negatives, conv1 frozen for 10 batches, but a\n"
      "learning rate of 0.25 (the recipe's 0.025 barely moves this network in 9 epochs).\n"
      "Runs on one core, about 5 minutes with the defaults; deterministic for given seeds.",
      "stereoped train-verifier"};
  TrainVerifierArgs args;
  std::string eth_frames;
  args.data = io::SharedDataDir();
  args.trainer.positive_repeats = 3;
  cli.add_option("--data", args.data,
                 "the shared data folder (default: $STEREOPED_DATA_DIR, else the build tree's "
                 "link to the STEREOPED_DATA_DIR CMake variable)");
  cli.add_option("--out", args.out, "weights file to write (atomically)")->required();
  cli.add_option("--epochs", args.trainer.epochs, "epochs (the recipe: 5-9)")
      ->check(CLI::Range(1, 1000));
  cli.add_option("--learning-rate", args.trainer.learning_rate,
                 "SGD step on the batch-mean gradient (default 0.25)")
      ->check(CLI::Range(1e-6, 10.0));
  cli.add_option("--positive-repeats", args.trainer.positive_repeats,
                 "times each positive is shown per epoch, freshly jittered (default 3)")
      ->check(CLI::Range(1, 100));
  cli.add_option("--seed", args.trainer.seed, "seed of the SGD order and augmentation");
  cli.add_option("--init-seed", args.init_seed, "seed of the initial weights");
  cli.add_option("--eth-frames", eth_frames,
                 "ETH Bahnhof frames FIRST-LAST that negatives are cut from (default 1-5; a "
                 "cross-validation fold passes its fitting frames)");
  cli.add_option("--hard-negatives", args.data_options.hard_negative_runs,
                 "a run folder (stereoped run) of annotated frames whose candidates away from the "
                 "people become training negatives: the frame loop's own false positives; "
                 "repeatable");
  cli.add_option("--hard-negatives-annotations", args.data_options.hard_negative_annotations,
                 ".idl of the --hard-negatives frames (required with them): candidates near its "
                 "people are left out, and frames it lacks are skipped");
  cli.add_option("--people-free-negatives", args.data_options.people_free_runs,
                 "a run folder of a sequence without people (e.g. KITTI road frames): every "
                 "candidate becomes a training negative; repeatable");
  cli.add_option("--hard-negative-repeats", args.data_options.hard_negative_repeats,
                 "times each hard negative is shown per epoch")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  cli.add_option("--jitter-shift", args.data_options.jitter_shift,
                 "positives' centre jitter, fraction of the box (the depth box is never exact)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.45));
  cli.add_option("--jitter-scale", args.data_options.jitter_scale, "positives' scale jitter")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.45));
  cli.add_option("--data-seed", args.data_options.seed,
                 "seed of the validation split and negative windows (tests rebuild the split "
                 "with the default)");
  AddLogLevelOption(cli, &args.log_level);
  const int threads = 1;  // training time is quoted for one core
  return ParseAndRun(cli, argc, argv, args.log_level, threads, [&] {
    args.command_line = CommandLine(argc, argv);
    if (!eth_frames.empty()) {
      int first = 0, last = 0;
      char dash = 0;
      std::istringstream in(eth_frames);
      if (!(in >> first >> dash >> last) || dash != '-' || !in.eof()) {
        throw CLI::ValidationError("--eth-frames",
                                   "'" + eth_frames + "': expected FIRST-LAST, e.g. 1-3");
      }
      args.data_options.eth_first_frame = first;
      args.data_options.eth_last_frame = last;
    }
    args.trainer.Check();
    return Train(args);
  });
}

}  // namespace stereoped::app
