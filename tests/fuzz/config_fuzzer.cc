// libFuzzer target: the run configuration reader (pipeline::ParsePipelineConfig, the text behind
// LoadPipelineConfig: ApplyYaml over every bound field, then every stage's Check()).
#include "pipeline/pipeline_config.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  stereoped::fuzz::ExpectParsedOrRejected([&] {
    const stereoped::pipeline::PipelineConfig config = stereoped::pipeline::ParsePipelineConfig(
        stereoped::fuzz::AsText(data, size), "fuzz.yaml", stereoped::pipeline::PipelineConfig{});
    // What was accepted must be written and read back.
    stereoped::pipeline::ParsePipelineConfig(stereoped::pipeline::PipelineConfigToYaml(config),
                                             "again", stereoped::pipeline::PipelineConfig{});
  });
  return 0;
}
