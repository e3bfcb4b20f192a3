// The tracker on synthetic scenes with known truth: people walking, crossing, hidden for a few
// frames, clutter, a far person. Measurements are drawn with the noise model the tracker assumes
// (stereo depth noise k z^2 along the ray, a constant error across it); the bounds come from
// that model and from the filter's own covariance, not from a run of the tracker.

#include "tracker/tracker.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <vector>

namespace stereoped::tracker {
namespace {

constexpr double kDt = 1.0 / 14.0;

struct Person {
  Eigen::Vector2d start, velocity;
  Eigen::Vector2d At(int frame) const { return start + velocity * (frame * kDt); }
};

// A measurement of `p` drawn from the tracker's noise model.
Measurement Observe(const Eigen::Vector2d& p, const TrackerOptions& o, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double z = p.y();
  const double sigma_z = std::max(o.min_depth_sigma_m, o.depth_sigma_per_m2 * z * z);
  const Eigen::Vector2d along(p.x() / z, 1.0);
  Measurement m;
  m.position =
      p + along * (sigma_z * n(*rng)) + Eigen::Vector2d(n(*rng), n(*rng)) * o.lateral_sigma_m;
  m.ray = p;
  m.depth_m = z;
  return m;
}

// Runs `frames` frames; person i is seen unless hidden(i, frame). Returns, per person, the ids
// its measurements were given (in frame order), and the last result.
struct SimulationRun {
  std::vector<std::vector<int>> ids;
  std::vector<std::vector<TrackedPerson>> per_frame;
};
SimulationRun Simulate(Tracker* t, const std::vector<Person>& people, int frames,
                       const std::function<bool(int, int)>& hidden, std::mt19937_64* rng,
                       const std::vector<std::vector<Measurement>>& clutter = {}) {
  SimulationRun r;
  r.ids.resize(people.size());
  for (int f = 0; f < frames; ++f) {
    std::vector<Measurement> m;
    std::vector<int> who;
    for (size_t i = 0; i < people.size(); ++i) {
      if (hidden && hidden(static_cast<int>(i), f)) continue;
      m.push_back(Observe(people[i].At(f), t->options(), rng));
      who.push_back(static_cast<int>(i));
    }
    if (f < static_cast<int>(clutter.size()))
      m.insert(m.end(), clutter[f].begin(), clutter[f].end());
    const TrackerResult& res = t->Update(m, f * kDt, true);
    for (size_t k = 0; k < who.size(); ++k) r.ids[who[k]].push_back(res.measurement_track[k]);
    r.per_frame.push_back(res.tracks);
  }
  return r;
}

std::set<int> Distinct(const std::vector<int>& v) { return {v.begin(), v.end()}; }

// The id that took most of a person's measurements, and the share it took.
std::pair<int, double> Majority(const std::vector<int>& ids) {
  std::map<int, int> count;
  for (int id : ids) ++count[id];
  std::pair<int, int> best{-1, 0};
  for (const auto& [id, n] : count) {
    if (n > best.second) best = {id, n};
  }
  return {best.first, static_cast<double>(best.second) / ids.size()};
}

// A gate of 99.9 % turns away one true measurement in a thousand (it then starts a tentative
// track of its own); 2 % allows for that and for the first frames' uncertainty.
constexpr double kMinShareOfOwnTrack = 0.98;

const TrackedPerson* Find(const std::vector<TrackedPerson>& tracks, int id) {
  for (const TrackedPerson& p : tracks) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

TEST(Tracker, TwoPeopleWalkingKeepTheirIdsAndVelocities) {
  TrackerOptions o;
  Tracker t(o);
  std::mt19937_64 rng(1);
  const std::vector<Person> people = {{{-1.0, 6.0}, {1.2, 0.0}}, {{1.5, 9.0}, {0.0, -1.0}}};
  const SimulationRun r = Simulate(&t, people, 42, {}, &rng);
  for (size_t i = 0; i < people.size(); ++i) {
    EXPECT_EQ(Distinct(r.ids[i]).size(), 1u) << "person " << i;
  }
  EXPECT_NE(Majority(r.ids[0]).first, Majority(r.ids[1]).first);
  // Confirmed from the third frame (3 of 5), and the velocity within the filter's own 3.5 sigma
  // of the truth after 3 s.
  for (size_t i = 0; i < people.size(); ++i) {
    const int id = Majority(r.ids[i]).first;
    EXPECT_EQ(Find(r.per_frame[1], id)->state, TrackState::kTentative);
    EXPECT_EQ(Find(r.per_frame[2], id)->state, TrackState::kConfirmed);
    const TrackedPerson* p = Find(r.per_frame.back(), id);
    ASSERT_NE(p, nullptr);
    const Eigen::Vector2d e = p->velocity - people[i].velocity;
    EXPECT_LT(e.dot(p->velocity_covariance.inverse() * e), 3.5 * 3.5) << "person " << i;
    EXPECT_LT(e.norm(), 0.5) << "person " << i;  // and usefully close: a walking speed's third
  }
}

// Two people cross, one a metre behind the other: while their bearings are within a body's
// width the far one is hidden behind the near one (as the detector would miss him), and each
// keeps its id through the crossing, over 20 noise draws.
TEST(Tracker, PeopleCrossingKeepTheirIds) {
  Tracker t;
  std::mt19937_64 rng;
  const std::vector<Person> people = {{{-2.5, 7.0}, {1.3, 0.0}}, {{2.5, 8.0}, {-1.3, 0.0}}};
  auto hidden = [&](int i, int f) {
    const Eigen::Vector2d a = people[0].At(f), b = people[1].At(f);
    return i == 1 && std::abs(a.x() / a.y() - b.x() / b.y()) * a.y() < 0.5;
  };
  for (int seed = 0; seed < 20; ++seed) {
    t.Reset();
    rng.seed(100 + seed);
    const SimulationRun r = Simulate(&t, people, 56, hidden, &rng);
    for (int i = 0; i < 2; ++i) {
      // The id of most of the first half of a person's measurements is that of most of the
      // second half (an outlier past the gate may start a tentative track of a frame).
      const size_t half = r.ids[i].size() / 2;
      const std::vector<int> first(r.ids[i].begin(), r.ids[i].begin() + half);
      const std::vector<int> second(r.ids[i].begin() + half, r.ids[i].end());
      EXPECT_EQ(Majority(first).first, Majority(second).first)
          << "seed " << seed << " person " << i;
      EXPECT_GE(Majority(r.ids[i]).second, kMinShareOfOwnTrack - 0.03) << "seed " << seed;
    }
    EXPECT_NE(Majority(r.ids[0]).first, Majority(r.ids[1]).first);
  }
}

// Hidden for 3 frames (a person walking behind another): carried, predicted, same id after.
TEST(Tracker, AHiddenPersonIsCarriedAndKeepsTheId) {
  Tracker t;
  std::mt19937_64 rng(3);
  const std::vector<Person> people = {{{-1.0, 6.0}, {1.0, 0.2}}};
  auto hidden = [](int, int f) { return f >= 20 && f < 23; };
  const SimulationRun r = Simulate(&t, people, 40, hidden, &rng);
  // Frames 0-19 before the gap, 20-36 after (3 frames unseen): most of each on one id.
  const std::vector<int> before(r.ids[0].begin(), r.ids[0].begin() + 20);
  const std::vector<int> after(r.ids[0].begin() + 20, r.ids[0].end());
  EXPECT_EQ(Majority(before).first, Majority(after).first);
  for (int f = 20; f < 23; ++f) {
    ASSERT_EQ(r.per_frame[f].size(), 1u);
    const TrackedPerson& p = r.per_frame[f][0];
    EXPECT_EQ(p.state, TrackState::kCoasting);
    EXPECT_EQ(p.detection, -1);
    // Predicted where the person walks, within the filter's 3.5 sigma.
    const Eigen::Vector2d e = p.position - people[0].At(f);
    EXPECT_LT(e.dot(p.position_covariance.inverse() * e), 3.5 * 3.5) << "frame " << f;
  }
  EXPECT_EQ(r.per_frame[23][0].state, TrackState::kConfirmed);
}

// Gone for longer than max_coast_frames: the track ends; the person comes back as a new one.
TEST(Tracker, ATrackEndsAfterItsCoastingFrames) {
  TrackerOptions o;
  o.max_coast_frames = 3;
  Tracker t(o);
  std::mt19937_64 rng(4);
  const std::vector<Person> people = {{{0.0, 5.0}, {0.0, 0.0}}};
  auto hidden = [](int, int f) { return f >= 10 && f < 15; };
  const SimulationRun r = Simulate(&t, people, 20, hidden, &rng);
  EXPECT_TRUE(r.per_frame[13].empty());  // ended after 3 coasting frames
  EXPECT_EQ(Distinct(r.ids[0]).size(), 2u);
}

// Clutter: a false detection a frame, anywhere in 12 m x 15 m (five times the detector's
// measured rate of false positives). A clutter track is confirmed only when two more fall in its
// gate within four frames: with a gate of ~3.5 m^2 at 10 m, about 2 % a frame, so ~0.2 % per
// track and ~0.15 false confirmations in 60 frames. Allowed: one, for at most its coasting
// frames plus the two it took to confirm.
TEST(Tracker, OneFrameClutterIsAlmostNeverConfirmed) {
  Tracker t;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-6, 6), z(3, 18);
  std::vector<std::vector<Measurement>> clutter(60);
  for (auto& frame : clutter) {
    Measurement m;
    m.position = Eigen::Vector2d(x(rng), z(rng));
    m.ray = m.position;
    m.depth_m = m.position.y();
    frame.push_back(m);
  }
  const std::vector<Person> people = {{{0.0, 8.0}, {0.8, 0.0}}};
  const SimulationRun r = Simulate(&t, people, 60, {}, &rng, clutter);
  const int person = Majority(r.ids[0]).first;
  EXPECT_GE(Majority(r.ids[0]).second, kMinShareOfOwnTrack);
  int confirmed_clutter_frames = 0;
  for (const auto& frame : r.per_frame) {
    for (const TrackedPerson& p : frame) {
      confirmed_clutter_frames += p.id != person && p.state != TrackState::kTentative ? 1 : 0;
    }
  }
  EXPECT_LE(confirmed_clutter_frames, t.options().max_coast_frames + 3);
}

// A far person, whose stereo depth jumps by a metre from frame to frame, is one track: the gate
// follows the noise along the ray.
TEST(Tracker, AFarPersonWithNoisyDepthIsOneTrack) {
  TrackerOptions o;
  Tracker t(o);
  std::mt19937_64 rng(6);
  const std::vector<Person> people = {{{3.0, 15.0}, {0.0, -1.0}}};
  const SimulationRun r = Simulate(&t, people, 30, {}, &rng);
  EXPECT_EQ(Majority(r.ids[0]).first, r.ids[0].front());
  EXPECT_GE(Majority(r.ids[0]).second, kMinShareOfOwnTrack - 0.02);
  EXPECT_GT(o.depth_sigma_per_m2 * 15 * 15, 1.0);  // the noise this test is about
}

TEST(Tracker, OptionsAndBadMeasurements) {
  TrackerOptions bad;
  bad.confirm_hits = 9;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  Tracker t;
  Measurement nan;
  nan.position = Eigen::Vector2d(std::nan(""), 1.0);
  const TrackerResult& r = t.Update({nan}, 0.0, false);
  EXPECT_TRUE(r.tracks.empty());
  EXPECT_EQ(r.measurement_track[0], -1);
  EXPECT_EQ(TrackStateName(TrackState::kCoasting), "coasting");
}

}  // namespace
}  // namespace stereoped::tracker
