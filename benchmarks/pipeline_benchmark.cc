// The whole default frame loop (FramePipeline: rectify ... verifier + decision) on the Bahnhof
// frames 0-5, one core, images decoded beforehand. One iteration is one frame, cycling through
// the six; run with --benchmark_repetitions=N and read the median. Budget (issue 12): <= 20 ms
// median per frame.

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "benchmarks/bench_data.h"
#include "io/data_dirs.h"
#include "io/rig_io.h"
#include "io/template_bank_io.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/pipeline_config.h"

namespace stereoped::app {
using namespace stereoped::calib;        // NOLINT(google-build-using-namespace)
using namespace stereoped::stereo;       // NOLINT(google-build-using-namespace)
using namespace stereoped::groundplane;  // NOLINT(google-build-using-namespace)
using namespace stereoped::detector;     // NOLINT(google-build-using-namespace)
using namespace stereoped::verifier;     // NOLINT(google-build-using-namespace)
using namespace stereoped::io;           // NOLINT(google-build-using-namespace)
using namespace stereoped::pipeline;     // NOLINT(google-build-using-namespace)
namespace {

void BM_DefaultPipeline(benchmark::State& state) {
  cv::setNumThreads(1);
  calib::StereoRig rig = io::ReadStereoRig(bench::DataPath(bench::kBahnhofCalib));
  rig.image_size = cv::Size(640, 480);
  PipelineConfig config;
  const std::string data = stereoped::io::ProjectDataDir();
  FramePipeline pipeline(config, rig, io::ReadAnyTemplateBank(data + "/templates/weighted.yaml"),
                         data + "/verifier/jointdeep.weights");
  std::vector<StereoImages> frames;
  for (int f = 0; f <= 5; ++f) {
    frames.push_back(
        {cv::imread(bench::BahnhofImage(f, 0)), cv::imread(bench::BahnhofImage(f, 1))});
  }
  for (const StereoImages& f : frames) pipeline.Process(f, nullptr);  // first touch, priors
  size_t i = 0;
  double verified = 0, kept = 0;
  for (auto _ : state) {
    const FrameOutput& out = pipeline.Process(frames[i++ % frames.size()], nullptr);
    for (const FrameDetection& c : out.candidates) verified += c.appearance_score >= 0 ? 1 : 0;
    kept += static_cast<double>(out.detections.size());
  }
  state.counters["verified_per_frame"] =
      benchmark::Counter(verified, benchmark::Counter::kAvgIterations);
  state.counters["kept_per_frame"] = benchmark::Counter(kept, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DefaultPipeline)->Unit(benchmark::kMillisecond)->Iterations(60);

}  // namespace
}  // namespace stereoped::app

BENCHMARK_MAIN();
