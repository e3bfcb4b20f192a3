#pragma once
// The effective configuration of the frame loop: every stage's Options in one place. A run's
// config.yaml reproduces it.

#include <string>

#include "detector/person_proposals.h"
#include "detector/roi_extractor.h"
#include "detector/upper_body_detector.h"
#include "groundplane/ground_plane_estimator.h"
#include "groundplane/structure_labeler.h"
#include "pipeline/config_fields.h"
#include "pipeline/decision_rule.h"
#include "pipeline/people_tracking.h"
#include "stereo/depth_projector.h"
#include "stereo/disparity_estimator.h"
#include "stereo/rectifier.h"
#include "verifier/verifier.h"

namespace stereoped::pipeline {

struct PipelineConfig {
  stereo::RectifierOptions rectifier;
  stereo::DisparityOptions disparity;
  stereo::DepthOptions depth;
  groundplane::GroundPlaneOptions ground;
  groundplane::StructureLabelerOptions labeling;
  detector::RoiOptions roi;
  detector::UpperBodyDetectorOptions detector;
  detector::ProposalOptions proposals;
  verifier::VerifierOptions verifier;
  pipeline::DecisionOptions decision;
  TrackingOptions tracking;

  // Runs every stage's Check(); throws std::invalid_argument naming the option.
  void Check() const;
};

// The (section, key) bindings of every option; the single source for load and save.
ConfigFields BindFields(PipelineConfig* config);

// Defaults overridden by the YAML file at `path`; throws naming the file and field.
PipelineConfig LoadPipelineConfig(const std::string& path);
// The same from YAML text; `source` names it in errors.
PipelineConfig ParsePipelineConfig(const std::string& yaml_text, const std::string& source);
std::string PipelineConfigToYaml(const PipelineConfig& config);

}  // namespace stereoped::pipeline
