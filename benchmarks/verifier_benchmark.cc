// The jointDeep verifier on one core. Budget (issue 5): <= 2 ms per verified detection, candidate
// boxes included. Reports the forward pass time and its GFLOP/s (2 FLOP per multiply-add).

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "benchmarks/bench_data.h"
#include "io/image_file.h"
#include "verifier/conv_gemm.h"
#include "verifier/hog_verifier.h"
#include "verifier/jointdeep_input.h"
#include "verifier/jointdeep_network.h"
#include "verifier/jointdeep_verifier.h"
#include "verifier/jointdeep_weights.h"

namespace stereoped::verifier {
namespace {

JointDeepWeights RandomWeights() {
  JointDeepWeights w;
  w.params = InitialParams(w.arch, 1);
  return w;
}

const cv::Mat& Frame() {
  static const cv::Mat image = io::ReadImage(bench::BahnhofImage(1, 0));
  return image;
}

// A person in Bahnhof frame 1 (annotation (293, 151, 354, 325)).
const cv::Rect2d kPerson(293, 151, 61, 174);

// One pass of the network over a person's window: Forward (float, training's) or Score (the
// scoring pass: the convolution in bfloat16 where the CPU has AVX512_BF16, else Forward).
void RunPass(benchmark::State& state, bool score) {
  cv::setNumThreads(1);
  const JointDeepWeights w = RandomWeights();
  const JointDeepNetwork net(w.arch, w.params);
  const std::vector<float> input = MakeJointDeepInput(Frame(), kPerson, w.input);
  JointDeepActivations act;
  for (auto _ : state) {
    benchmark::DoNotOptimize(score ? net.Score(input.data(), &act)
                                   : net.Forward(input.data(), &act));
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * net.ForwardMacs(), benchmark::Counter::kIsIterationInvariantRate);
  if (score) state.SetLabel(ConvGemmPath());
}

void BM_JointDeepForward(benchmark::State& state) { RunPass(state, false); }
BENCHMARK(BM_JointDeepForward)->Unit(benchmark::kMicrosecond);

void BM_JointDeepScore(benchmark::State& state) { RunPass(state, true); }
BENCHMARK(BM_JointDeepScore)->Unit(benchmark::kMicrosecond);

void BM_JointDeepInput(benchmark::State& state) {
  cv::setNumThreads(1);
  const JointDeepInputOptions options;
  std::vector<float> input(JointDeepInputSize(options));
  JointDeepInputScratch scratch;
  for (auto _ : state) {
    MakeJointDeepInput(Frame(), kPerson, options, false, input.data(), &scratch);
    benchmark::DoNotOptimize(input.data());
  }
}
BENCHMARK(BM_JointDeepInput)->Unit(benchmark::kMicrosecond);

void BM_JointDeepBackward(benchmark::State& state) {
  cv::setNumThreads(1);
  const JointDeepWeights w = RandomWeights();
  const JointDeepNetwork net(w.arch, w.params);
  const std::vector<float> input = MakeJointDeepInput(Frame(), kPerson, w.input);
  JointDeepActivations act;
  JointDeepParams grad = ZeroParams(w.arch);
  for (auto _ : state) {
    net.Forward(input.data(), &act);
    benchmark::DoNotOptimize(net.Backward(act, 1.0f, true, &grad));
  }
}
BENCHMARK(BM_JointDeepBackward)->Unit(benchmark::kMicrosecond);

// One verified detection with the default candidate boxes.
void BM_JointDeepVerifiedDetection(benchmark::State& state) {
  cv::setNumThreads(1);
  const CandidateOptions candidates;
  const JointDeepVerifier verifier(RandomWeights(), candidates);
  for (auto _ : state) benchmark::DoNotOptimize(verifier.Score(Frame(), kPerson).score);
  state.counters["candidates"] = candidates.count();
}
BENCHMARK(BM_JointDeepVerifiedDetection)->Unit(benchmark::kMicrosecond);

void BM_HogVerifiedDetection(benchmark::State& state) {
  cv::setNumThreads(1);
  const HogVerifier verifier{CandidateOptions{}};
  for (auto _ : state) benchmark::DoNotOptimize(verifier.Score(Frame(), kPerson).score);
}
BENCHMARK(BM_HogVerifiedDetection)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stereoped::verifier
BENCHMARK_MAIN();
