// The verifier's training set, the train-verifier command's errors, and the committed weights on
// the validation split (rebuilt here exactly as `stereoped train-verifier` built it).

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "app/commands.h"
#include "eval/binary_metrics.h"
#include "io/data_dirs.h"
#include "io/idl.h"
#include "io/jointdeep_weights_io.h"
#include "io/pascal_annotation.h"
#include "tests/support/cli_capture.h"
#include "tests/support/test_data.h"
#include "training/jointdeep_trainer.h"
#include "training/verifier_training_set.h"
#include "verifier/jointdeep_verifier.h"
#include "verifier/jointdeep_weights.h"

namespace stereoped::training {
using namespace stereoped::verifier;  // NOLINT(google-build-using-namespace)
using namespace stereoped::io;        // NOLINT(google-build-using-namespace)
using namespace stereoped::eval;      // NOLINT(google-build-using-namespace)
using namespace stereoped::app;       // NOLINT(google-build-using-namespace)
namespace {
using stereoped::testing::DataPath;
using stereoped::testing::DataRoot;

const std::string kWeights = stereoped::io::ProjectDataDir() + "/verifier/jointdeep.weights";

int RunCli(std::vector<std::string> args, std::string* log) {
  auto outcome =
      stereoped::testing::RunCaptured(&RunTrainVerifier, "train-verifier", std::move(args));
  *log = outcome.log;
  return outcome.code;
}

TEST(PascalAnnotation, ReadsInriaBoxes) {
  STEREOPED_REQUIRE_DATA("inria_person_samples/annotations/person_009.txt");
  const std::vector<cv::Rect2d> boxes =
      ReadPascalBoxes(DataPath("inria_person_samples/annotations/person_009.txt"));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0], cv::Rect2d(173, 74, 149, 524));  // (173, 74) - (322, 598)
  EXPECT_THROW(ParsePascalBoxes("no header\n", "x.txt"), std::invalid_argument);
  try {
    ParsePascalBoxes(
        "# PASCAL Annotation Version 1.00\nBounding box for object 1 \"PASperson\" "
        "(Xmin, Ymin) - (Xmax, Ymax) : (1, 2) - (x, 4)\n",
        "x.txt");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x.txt: line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPascalBoxes("/nonexistent/a.txt"), std::runtime_error);
}

// The set with the default options, as train-verifier builds it. Built once for the tests
// that read it: 3-4 s under the sanitizers.
const VerifierTrainingSet& DefaultSet() {
  static const VerifierTrainingSet set = [] {
    VerifierDataOptions options;
    options.data_root = DataRoot();
    return BuildVerifierTrainingSet(options);
  }();
  return set;
}

TEST(VerifierTrainingSet, DisjointSplitAwayFromPeople) {
  STEREOPED_REQUIRE_DATA("mit_pedestrian_crops/pos_64x128");
  VerifierDataOptions options;
  options.data_root = DataRoot();
  const VerifierTrainingSet& set = DefaultSet();
  EXPECT_EQ(set.mit_crops + set.mit_duplicates, 924);
  EXPECT_GE(set.mit_duplicates, 3);  // the data README names 3 duplicate pairs
  EXPECT_EQ(set.train_positives + set.validation_positives, 2 * set.mit_crops);  // with mirrors
  EXPECT_GT(set.train_negatives, 5000);
  EXPECT_GT(set.validation_negatives, 1000);
  // No MIT crop is in both splits; ETH validation windows lie right of the gap, training ones
  // left; the INRIA validation image trains nothing.
  std::set<int> train_images, validation_images;
  for (const VerifierSample& s : set.train) {
    if (s.label > 0.5f) train_images.insert(s.image);
    const std::string& path = set.image_paths[s.image];
    if (path.find("eth_bahnhof") != std::string::npos) {
      EXPECT_LE(s.box.x + s.box.width, options.eth_train_max_x + 1e-9);
    }
    EXPECT_EQ(path.find("image_00000000_0"), std::string::npos);  // frame 0 is never used
  }
  for (const VerifierSample& s : set.validation) {
    const std::string& path = set.image_paths[s.image];
    if (s.label > 0.5f) {
      EXPECT_FALSE(train_images.count(s.image));
    }
    if (path.find("eth_bahnhof") != std::string::npos) {
      EXPECT_GE(s.box.x, options.eth_validation_min_x);
    }
    validation_images.insert(s.image);
  }
  for (const VerifierSample& s : set.train) {
    if (set.image_paths[s.image].find("inria") != std::string::npos) {
      EXPECT_FALSE(validation_images.count(s.image));
    }
  }
  // ETH negatives overlap no annotated person.
  std::vector<cv::Rect2d> people;
  for (const IdlFrame& f : ReadIdlFile(DataPath("eth_bahnhof/annotations/bahnhof-annot.idl"))) {
    if (FrameIndexFromName(f.name) != 3) continue;
    for (const IdlBox& b : f.boxes) people.push_back(b.box);
  }
  ASSERT_FALSE(people.empty());
  for (const VerifierSample& s : set.train) {
    const std::string& path = set.image_paths[s.image];
    if (path.find("image_00000003_0") == std::string::npos) continue;
    for (const cv::Rect2d& b : people) {
      const double inter = (s.box & b).area();
      EXPECT_LT(inter / (s.box.area() + b.area() - inter), options.max_iou);
    }
  }
  // Deterministic: the same seed builds the same split.
  const VerifierTrainingSet again = BuildVerifierTrainingSet(options);
  ASSERT_EQ(again.validation.size(), set.validation.size());
  for (size_t i = 0; i < set.validation.size(); i += 97) {
    EXPECT_EQ(again.validation[i].box, set.validation[i].box);
    EXPECT_EQ(again.validation[i].image, set.validation[i].image);
  }
}

// The committed weights on the validation split. train-verifier measured accuracy 0.9995 and
// ROC AUC 1.0000 (data/verifier/README.md); asserted here minus a small margin.
TEST(VerifierTrainingSet, CommittedWeightsOnValidationSplit) {
  STEREOPED_REQUIRE_DATA("mit_pedestrian_crops/pos_64x128");
  const verifier::JointDeepWeights weights = io::ReadJointDeepWeights(kWeights);
  VerifierDataOptions options;
  options.data_root = DataRoot();
  ASSERT_EQ(weights.training.at("data_seed"), std::to_string(options.seed));
  const VerifierTrainingSet& set = DefaultSet();
  const VerifierSampleData validation(set, set.validation, weights.input, options);
  const verifier::JointDeepNetwork network(weights.arch, weights.params);
  const training::ValidationFigures f = training::EvaluateJointDeep(network, validation);
  EXPECT_GT(f.accuracy, 0.995);
  EXPECT_GT(f.auc, 0.998);
  EXPECT_LT(f.loss, 0.02);  // measured 0.0054
}

TEST(TrainVerifierCommand, UsageAndDataErrors) {
  std::string log;
  EXPECT_EQ(RunCli({}, &log), kExitUsage);  // --out is required
  EXPECT_EQ(RunCli({"--out", "/tmp/x.weights", "--epochs", "0"}, &log), kExitUsage);
  EXPECT_EQ(RunCli({"--help"}, &log), kExitOk);
  const std::string missing = stereoped::testing::MakeTempDir("nodata") + "/none";
  EXPECT_EQ(
      RunCli({"--data", missing, "--out", stereoped::testing::MakeTempDir("tv") + "/w"}, &log),
      kExitError);
  EXPECT_NE(log.find(missing), std::string::npos) << log;
}

}  // namespace
}  // namespace stereoped::training
