#pragma once
// The effective configuration of the frame loop: every stage's Options in one place. A run's
// config.yaml reproduces it.

#include <string>

#include "app/config_fields.h"
#include "groundplane/ground_plane_estimator.h"
#include "groundplane/structure_labeler.h"
#include "stereo/depth_projector.h"
#include "stereo/disparity_estimator.h"
#include "stereo/rectifier.h"

namespace stereoped::app {

struct PipelineConfig {
  stereo::RectifierOptions rectifier;
  stereo::DisparityOptions disparity;
  stereo::DepthOptions depth;
  groundplane::GroundPlaneOptions ground;
  groundplane::StructureLabelerOptions labeling;

  // Runs every stage's Check(); throws std::invalid_argument naming the option.
  void Check() const;
};

// The (section, key) bindings of every option; the single source for load and save.
ConfigFields BindFields(PipelineConfig* config);

// Defaults overridden by the YAML file at `path`; throws naming the file and field.
PipelineConfig LoadPipelineConfig(const std::string& path);
std::string PipelineConfigToYaml(const PipelineConfig& config);

}  // namespace stereoped::app
