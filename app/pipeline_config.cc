#include "app/pipeline_config.h"

#include <stdexcept>

#include "calib/rig_io.h"

namespace stereoped::app {

void PipelineConfig::Check() const {
  rectifier.Check();
  disparity.Check();
  depth.Check();
}

ConfigFields BindFields(PipelineConfig* c) {
  return {
      {"rectifier", "alpha", &c->rectifier.alpha, "stereoRectify free scaling, 0 = valid pixels only"},
      {"rectifier", "interpolation", &c->rectifier.interpolation, "0 nearest, 1 linear, 2 cubic"},
      {"disparity", "mode", &c->disparity.mode, "sgbm | hh | sgbm_3way | hh4"},
      {"disparity", "num_disparities_px", &c->disparity.num_disparities_px, "search range at full resolution"},
      {"disparity", "min_disparity_px", &c->disparity.min_disparity_px, ""},
      {"disparity", "block_size_px", &c->disparity.block_size_px, "odd"},
      {"disparity", "p1", &c->disparity.p1, "0 = 8 * block^2"},
      {"disparity", "p2", &c->disparity.p2, "0 = 32 * block^2"},
      {"disparity", "uniqueness_ratio", &c->disparity.uniqueness_ratio, "%"},
      {"disparity", "speckle_window_size", &c->disparity.speckle_window_size, "px, 0 = off"},
      {"disparity", "speckle_range_px", &c->disparity.speckle_range_px, ""},
      {"disparity", "disp12_max_diff_px", &c->disparity.disp12_max_diff_px, "< 0 = off"},
      {"disparity", "pre_filter_cap", &c->disparity.pre_filter_cap, ""},
      {"disparity", "processing_scale", &c->disparity.processing_scale, "SGBM image scale"},
      {"depth", "min_disparity_px", &c->depth.min_disparity_px, "smaller disparities are invalid"},
      {"depth", "max_depth_m", &c->depth.max_depth_m, "farther points are dropped"},
  };
}

PipelineConfig LoadPipelineConfig(const std::string& path) {
  PipelineConfig config;
  ApplyYaml(calib::ReadTextFile(path), path, BindFields(&config));
  try {
    config.Check();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return config;
}

std::string PipelineConfigToYaml(const PipelineConfig& config) {
  PipelineConfig copy = config;
  return FieldsToYaml(BindFields(&copy));
}

}  // namespace stereoped::app
