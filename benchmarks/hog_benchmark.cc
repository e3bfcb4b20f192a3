// OpenCV's stock HOG people detector (the evaluation's appearance-only peer) on a 640x480
// Bahnhof left image, one core, at the upscale factors `stereoped hog-detect --upscale` takes.

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "benchmarks/bench_data.h"
#include "io/image_file.h"
#include "reports/hog_people.h"

namespace stereoped::app {
using namespace stereoped::io;       // NOLINT(google-build-using-namespace)
using namespace stereoped::reports;  // NOLINT(google-build-using-namespace)
namespace {

void BM_HogPeople(benchmark::State& state) {
  cv::setNumThreads(1);
  HogPeopleOptions options;
  options.upscale = state.range(0) / 100.0;
  const HogPeopleDetector detector(options);
  const cv::Mat left = io::ReadImage(bench::BahnhofImage(1, 0));
  size_t boxes = 0;
  for (auto _ : state) boxes = detector.Detect(left).size();
  state.counters["boxes"] = static_cast<double>(boxes);
}
BENCHMARK(BM_HogPeople)->Arg(100)->Arg(150)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stereoped::app

BENCHMARK_MAIN();
