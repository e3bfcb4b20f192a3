// The tracker's frame with many people: 20 people walking (and their 20 tracks), measurements
// drawn with the stereo noise model. The budget (issue 35): <= 0.2 ms a frame with 20 tracks.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tracker/tracker.h"

namespace {
using stereoped::tracker::Measurement;
using stereoped::tracker::Tracker;
using stereoped::tracker::TrackerOptions;

void BM_TrackerFrame(benchmark::State& state) {
  const int people = static_cast<int>(state.range(0));
  const TrackerOptions o;
  Tracker tracker(o);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(-8, 8), z(3, 18), v(-1.5, 1.5);
  std::normal_distribution<double> n(0, 1);
  std::vector<Eigen::Vector2d> p(people), vel(people);
  for (int i = 0; i < people; ++i) {
    p[i] = {x(rng), z(rng)};
    vel[i] = {v(rng), v(rng)};
  }
  std::vector<Measurement> m(people);
  double t = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < people; ++i) {
      p[i] += vel[i] * o.frame_interval_s;
      const double sz = std::max(o.min_depth_sigma_m, o.depth_sigma_per_m2 * p[i].y() * p[i].y());
      m[i].position = p[i] + Eigen::Vector2d(p[i].x() / p[i].y(), 1) * (sz * n(rng)) +
                      Eigen::Vector2d(n(rng), n(rng)) * o.lateral_sigma_m;
      m[i].ray = p[i];
      m[i].depth_m = p[i].y();
    }
    t += o.frame_interval_s;
    state.ResumeTiming();
    benchmark::DoNotOptimize(tracker.Update(m, t, true));
  }
  state.counters["tracks"] =
      static_cast<double>(tracker.Update(m, t + o.frame_interval_s, true).tracks.size());
}
BENCHMARK(BM_TrackerFrame)->Arg(5)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
