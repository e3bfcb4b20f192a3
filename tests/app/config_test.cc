#include <gtest/gtest.h>

#include "app/pipeline_config.h"
#include "tests/support/test_data.h"

namespace stereoped::app {
namespace {

using stereoped::testing::MakeTempDir;
using stereoped::testing::WriteText;

std::string ErrorOf(const std::string& yaml) {
  const std::string path = MakeTempDir("config") + "/config.yaml";
  WriteText(path, yaml);
  try {
    LoadPipelineConfig(path);
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "the message must name the file: " << msg;
    return msg;
  }
  ADD_FAILURE() << "expected an error for:\n" << yaml;
  return "";
}

TEST(PipelineConfig, RoundTripKeepsEveryValue) {
  PipelineConfig config;
  config.disparity.block_size_px = 7;
  config.disparity.mode = "sgbm";
  config.depth.max_depth_m = 22.5;
  const std::string path = MakeTempDir("config") + "/config.yaml";
  WriteText(path, PipelineConfigToYaml(config));
  const PipelineConfig back = LoadPipelineConfig(path);
  EXPECT_EQ(back.disparity.block_size_px, 7);
  EXPECT_EQ(back.disparity.mode, "sgbm");
  EXPECT_DOUBLE_EQ(back.depth.max_depth_m, 22.5);
  EXPECT_EQ(PipelineConfigToYaml(back), PipelineConfigToYaml(config));
}

TEST(PipelineConfig, PartialFileKeepsDefaults) {
  const std::string path = MakeTempDir("config") + "/config.yaml";
  WriteText(path, "disparity:\n  block_size_px: 9\n");
  const PipelineConfig c = LoadPipelineConfig(path);
  EXPECT_EQ(c.disparity.block_size_px, 9);
  EXPECT_EQ(c.disparity.num_disparities_px, stereo::DisparityOptions{}.num_disparities_px);
}

TEST(PipelineConfig, ErrorsNameFieldAndProblem) {
  EXPECT_NE(ErrorOf("disparity:\n  block_size_px: five\n").find("disparity.block_size_px"),
            std::string::npos);
  EXPECT_NE(ErrorOf("disparity:\n  block_sise_px: 5\n").find("is unknown"), std::string::npos);
  EXPECT_NE(ErrorOf("dispariti:\n  block_size_px: 5\n").find("unknown section"), std::string::npos);
  EXPECT_NE(ErrorOf("depth:\n  max_depth_m: .nan\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(ErrorOf("disparity:\n  block_size_px: 4\n").find("DisparityOptions::block_size_px"),
            std::string::npos);
  EXPECT_NE(ErrorOf("disparity: [1, 2\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(ErrorOf("- 1\n- 2\n").find("expected a mapping"), std::string::npos);
}

}  // namespace
}  // namespace stereoped::app
