#pragma once
// A template bank trained from annotated frames through this project's own front-end (so the
// templates match its depth): the upper-body crops, the bank, and the score calibration fitted
// on the detector's own output. `stereoped train-templates` writes the result; `stereoped
// compare --k-study` trains one bank per K with it.

#include <string>
#include <vector>

#include "calib/stereo_rig.h"
#include "detector/template_bank.h"
#include "io/annotated_frames.h"
#include "pipeline/pipeline_config.h"
#include "training/template_training.h"

namespace stereoped::training {

struct TemplateCropOptions {
  // People lower than this (px) are not used: their upper body covers too few depth pixels to
  // say anything about its shape.
  double min_height_px = 60;
  // A crop needs at least this fraction of valid depth pixels; emptier ones are holes, not
  // silhouettes.
  double min_valid_fraction = 0.3;

  // Throws std::invalid_argument("TemplateCropOptions::field = v. Violated constraint: ...").
  void Check() const;
};

struct TemplateCrops {
  // Each usable annotated upper body, normalised to the template size, and its mirror image
  // (a person facing the other way).
  std::vector<training::TrainingSample> samples;
  std::vector<double> aspects;  // width / height of every annotation tall enough
  int skipped_small = 0;        // lower than min_height_px
  int skipped_depth = 0;        // outside the depth or too few valid pixels
};

// Runs the front-end (no bank) on every frame and crops the annotated people from its depth.
// `rig` learns its image size from the first frame when it lacks one. Throws what the reader
// and the pipeline throw (naming the file).
TemplateCrops CollectTemplateCrops(const std::vector<io::AnnotatedFrame>& frames,
                                   const pipeline::PipelineConfig& config, calib::StereoRig* rig,
                                   const TemplateCropOptions& options);

struct TrainedBank {
  detector::TemplateBank bank;              // training_config left empty for the caller
  training::TemplateTrainingReport report;  // the trainer's lines, the calibration, the aspect
  int crops = 0;                            // samples trained on (mirrored included)
};

// The score calibration of `bank`: P(person | distance) fitted (Platt) on what the detector with
// this bank finds on `frames` (matched as the evaluation matches, at min_height_px; depth score
// alone), and a line for the report. The predecessor's template gets its calibration this way
// too, so that every bank's scores mean the same to th_hard and the decision rule.
std::string CalibrateBankScores(const std::vector<io::AnnotatedFrame>& frames,
                                const pipeline::PipelineConfig& config, const calib::StereoRig& rig,
                                double min_height_px, detector::TemplateBank* bank);

// Crops, TrainTemplateBank, the full-body aspect (median of the annotations) and the score
// calibration: P(person | distance) fitted on what the detector with the new bank finds on the
// same frames (matched as the evaluation matches, at options.min_height_px; depth score alone).
// Throws std::invalid_argument naming `annotations_source` when no person is usable.
TrainedBank TrainBankFromFrames(const std::vector<io::AnnotatedFrame>& frames,
                                const pipeline::PipelineConfig& config, calib::StereoRig rig,
                                const TemplateCropOptions& crop_options,
                                const training::TemplateTrainingOptions& training,
                                const std::string& annotations_source);

// TrainBankFromFrames after its first step: for several banks trained on the same frames (the
// compare command's K study), whose crops are the same. `crops` come from CollectTemplateCrops
// on `frames` with `config`, `rig` and `crop_options`.
TrainedBank TrainBankFromCrops(TemplateCrops crops, const std::vector<io::AnnotatedFrame>& frames,
                               const pipeline::PipelineConfig& config, const calib::StereoRig& rig,
                               const TemplateCropOptions& crop_options,
                               const training::TemplateTrainingOptions& training,
                               const std::string& annotations_source);

}  // namespace stereoped::training
