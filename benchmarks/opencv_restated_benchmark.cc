// The functions stereoped restates instead of calling OpenCV, each against the OpenCV call it
// replaces, alone (no allocator setting: common/memory_reuse.h is not called here), one core:
//  - stereo/nearest_doubling.h against cv::resize(INTER_NEAREST) at exactly 2x, the matcher's
//    disparity back at full size (Bahnhof: 320x240 -> 640x480, CV_32F), the output reused;
//  - io/image_codec.h (with io/png_fast_path.h for 8-bit RGB) against cv::imdecode, a Bahnhof
//    PNG (640x480 RGB) decoded into a fresh image, as the frame loop reads each frame.
// Each pair's first is stereoped's; `restated_over_opencv` in docs/performance.md is the ratio.

#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "benchmarks/bench_data.h"
#include "io/image_codec.h"
#include "stereo/nearest_doubling.h"

namespace stereoped {
namespace {

cv::Mat MatcherDisparity() {
  cv::Mat d(240, 320, CV_32F);
  cv::randu(d, 0.0F, 64.0F);
  return d;
}

void BM_DoubleByNearest(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat src = MatcherDisparity();
  cv::Mat dst;
  for (auto _ : state) {
    if (!stereo::DoubleByNearest(src, cv::Size(640, 480), &dst)) state.SkipWithError("refused");
    benchmark::DoNotOptimize(dst.data);
  }
}
BENCHMARK(BM_DoubleByNearest)->Unit(benchmark::kMicrosecond);

void BM_CvResizeNearest(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat src = MatcherDisparity();
  cv::Mat dst;
  for (auto _ : state) {
    cv::resize(src, dst, cv::Size(640, 480), 0, 0, cv::INTER_NEAREST);
    benchmark::DoNotOptimize(dst.data);
  }
}
BENCHMARK(BM_CvResizeNearest)->Unit(benchmark::kMicrosecond);

std::string BahnhofPngBytes() {
  std::ifstream in(bench::BahnhofImage(1, 0), std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void BM_DecodePng(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::string bytes = BahnhofPngBytes();
  if (bytes.empty()) {
    state.SkipWithError("missing Bahnhof frame 1");
    return;
  }
  for (auto _ : state) {
    const cv::Mat bgr = io::DecodeImage(bytes, io::ImageMode::kColor, "bahnhof");
    benchmark::DoNotOptimize(bgr.data);
  }
}
BENCHMARK(BM_DecodePng)->Unit(benchmark::kMillisecond);

void BM_CvImdecodePng(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::string bytes = BahnhofPngBytes();
  if (bytes.empty()) {
    state.SkipWithError("missing Bahnhof frame 1");
    return;
  }
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  for (auto _ : state) {
    const cv::Mat bgr = cv::imdecode(buffer, cv::IMREAD_COLOR);
    benchmark::DoNotOptimize(bgr.data);
  }
}
BENCHMARK(BM_CvImdecodePng)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stereoped

BENCHMARK_MAIN();
