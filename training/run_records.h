#pragma once
// Reading a run's detections.jsonl back: every frame's candidates with their evidence, for the
// tools that learn from runs (fit-decision, train-verifier's hard negatives).

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stereoped::training {

struct RecordedCandidate {
  cv::Rect2d box;      // full-body box, raw left image px
  std::string source;  // "template" | "proposal"
  double depth_score = 0;
  double appearance_score = -1;  // < 0: not verified
  std::string decided_by;
  double score = 0;
  // The window the verifier scored (the best of its candidate boxes), raw left image px; empty
  // when it was not verified, or in a run written before the field existed.
  std::optional<cv::Rect2d> verifier_box;
  double hog_score = -1;  // verifier jointdeep+hog: HOG's probability; < 0 = none
};

struct RecordedFrame {
  std::string name;  // the annotation name ("left/image_00000001_0.png")
  int index = 0;
  std::string left_image;  // path as the run read it
  std::vector<RecordedCandidate> candidates;
};

// The frames of `run_dir`/detections.jsonl. Throws std::invalid_argument naming the file and
// line for a missing file, a line that is not JSON, or a record without the fields above.
std::vector<RecordedFrame> ReadRunRecords(const std::string& run_dir);

}  // namespace stereoped::training
