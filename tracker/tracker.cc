#include "tracker/tracker.h"

#include <dlib/optimization/max_cost_assignment.h>

#include <Eigen/Dense>
#include <algorithm>
#include <bitset>
#include <cmath>

#include "common/options_check.h"

namespace stereoped::tracker {

void TrackerOptions::Check() const {
  const common::Violation violated("TrackerOptions");
  if (!(frame_interval_s > 0 && frame_interval_s <= 10))
    violated("frame_interval_s", frame_interval_s, "in (0, 10]");
  if (!(acceleration_sigma_mps2 > 0 && acceleration_sigma_mps2 <= 100))
    violated("acceleration_sigma_mps2", acceleration_sigma_mps2, "in (0, 100]");
  if (!(lateral_sigma_m > 0 && lateral_sigma_m <= 10))
    violated("lateral_sigma_m", lateral_sigma_m, "in (0, 10]");
  if (!(depth_sigma_per_m2 >= 0 && depth_sigma_per_m2 <= 1))
    violated("depth_sigma_per_m2", depth_sigma_per_m2, "in [0, 1]");
  if (!(min_depth_sigma_m > 0 && min_depth_sigma_m <= 10))
    violated("min_depth_sigma_m", min_depth_sigma_m, "in (0, 10]");
  if (!(initial_velocity_sigma_mps > 0 && initial_velocity_sigma_mps <= 100))
    violated("initial_velocity_sigma_mps", initial_velocity_sigma_mps, "in (0, 100]");
  if (!(gate_chi2 > 0 && gate_chi2 <= 1000)) violated("gate_chi2", gate_chi2, "in (0, 1000]");
  if (confirm_window < 1 || confirm_window > 30)
    violated("confirm_window", confirm_window, "in [1, 30]");
  if (confirm_hits < 1 || confirm_hits > confirm_window)
    violated("confirm_hits", confirm_hits, "in [1, confirm_window]");
  if (max_coast_frames < 0 || max_coast_frames > 1000)
    violated("max_coast_frames", max_coast_frames, "in [0, 1000]");
}

std::string TrackStateName(TrackState state) {
  switch (state) {
    case TrackState::kTentative:
      return "tentative";
    case TrackState::kConfirmed:
      return "confirmed";
    case TrackState::kCoasting:
      return "coasting";
  }
  return "tentative";
}

Tracker::Tracker(const TrackerOptions& options) : options_(options) { options_.Check(); }

void Tracker::Reset() {
  tracks_.clear();
  started_ = false;
}

Eigen::Matrix2d Tracker::MeasurementNoise(const Measurement& m) const {
  // Along the ray: the foot moves by (x / z, 1) per metre of depth error.
  const double sigma_z =
      std::max(options_.min_depth_sigma_m, options_.depth_sigma_per_m2 * m.depth_m * m.depth_m);
  const double rz = std::abs(m.ray.y()) > 1e-6 ? m.ray.y() : 1e-6;
  const Eigen::Vector2d along(m.ray.x() / rz, 1.0);
  return sigma_z * sigma_z * along * along.transpose() +
         options_.lateral_sigma_m * options_.lateral_sigma_m * Eigen::Matrix2d::Identity();
}

const TrackerResult& Tracker::Update(const std::vector<Measurement>& measurements,
                                     double timestamp_s, bool has_timestamp) {
  const TrackerOptions& o = options_;
  double dt = o.frame_interval_s;
  if (has_timestamp && started_ && std::isfinite(timestamp_s)) {
    const double d = timestamp_s - last_time_s_;
    if (d > 0 && d < 100 * o.frame_interval_s) dt = d;
  }
  started_ = true;
  last_time_s_ = has_timestamp && std::isfinite(timestamp_s) ? timestamp_s : last_time_s_ + dt;

  // Predict: constant velocity, white acceleration.
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double q = o.acceleration_sigma_mps2 * o.acceleration_sigma_mps2;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  for (int a = 0; a < 2; ++a) {
    Q(a, a) = q * dt * dt * dt * dt / 4;
    Q(a, a + 2) = Q(a + 2, a) = q * dt * dt * dt / 2;
    Q(a + 2, a + 2) = q * dt * dt;
  }
  for (Track& t : tracks_) {
    t.x = F * t.x;
    t.P = F * t.P * F.transpose() + Q;
    t.history <<= 1;
    ++t.age;
  }

  // Gate and assign: value (gate - d^2) for gated pairs, nothing otherwise; the Hungarian
  // method maximises the summed value over one-to-one pairs.
  const int nt = static_cast<int>(tracks_.size());
  const int nm = static_cast<int>(measurements.size());
  std::vector<bool> usable(nm);
  std::vector<Eigen::Matrix2d> R(nm);
  for (int j = 0; j < nm; ++j) {
    const Measurement& m = measurements[j];
    usable[j] = m.position.allFinite() && m.ray.allFinite() && std::isfinite(m.depth_m);
    if (usable[j]) R[j] = MeasurementNoise(m);
  }
  d2_.assign(static_cast<size_t>(nt) * nm, -1.0);
  std::vector<int> track_of(nm, -1), measurement_of(nt, -1);
  if (nt > 0 && nm > 0) {
    const int n = std::max(nt, nm);
    dlib::matrix<long> value(n, n);
    value = 0;
    bool any = false;
    for (int i = 0; i < nt; ++i) {
      const Eigen::Matrix2d P = tracks_[i].P.topLeftCorner<2, 2>();
      for (int j = 0; j < nm; ++j) {
        if (!usable[j]) continue;
        const Eigen::Vector2d nu = measurements[j].position - tracks_[i].x.head<2>();
        const double d2 = nu.dot((P + R[j]).ldlt().solve(nu));
        d2_[static_cast<size_t>(i) * nm + j] = d2;
        if (d2 < o.gate_chi2) {
          value(i, j) = 1 + std::lround((o.gate_chi2 - d2) * 1000.0);
          any = true;
        }
      }
    }
    if (any) {
      const std::vector<long> a = dlib::max_cost_assignment(value);
      for (int i = 0; i < nt; ++i) {
        const int j = static_cast<int>(a[i]);
        if (j < nm && value(i, j) > 0) {
          measurement_of[i] = j;
          track_of[j] = i;
        }
      }
    }
  }

  // Update the assigned, age the others.
  std::vector<Track> kept;
  kept.reserve(tracks_.size() + nm);
  result_.ended.clear();
  const unsigned window_mask = o.confirm_window >= 32 ? ~0u : ((1u << o.confirm_window) - 1u);
  for (int i = 0; i < nt; ++i) {
    Track& t = tracks_[i];
    const int j = measurement_of[i];
    if (j >= 0) {
      const Eigen::Matrix2d S = t.P.topLeftCorner<2, 2>() + R[j];
      const Eigen::Matrix<double, 4, 2> K = t.P.leftCols<2>() * S.inverse();
      t.x += K * (measurements[j].position - t.x.head<2>());
      Eigen::Matrix<double, 4, 4> IKH = Eigen::Matrix4d::Identity();
      IKH.leftCols<2>() -= K;
      t.P = IKH * t.P * IKH.transpose() + K * R[j] * K.transpose();  // Joseph form
      t.history |= 1u;
      ++t.hits;
      t.misses = 0;
      if (t.state == TrackState::kCoasting) t.state = TrackState::kConfirmed;
      if (t.state == TrackState::kTentative &&
          static_cast<int>(std::bitset<32>(t.history & window_mask).count()) >= o.confirm_hits) {
        t.state = TrackState::kConfirmed;
      }
    } else {
      ++t.misses;
      if (t.state == TrackState::kTentative) {
        // Hits still possible before the window closes.
        const int have = static_cast<int>(std::bitset<32>(t.history & window_mask).count());
        const int left = o.confirm_window - t.age;
        if (have + std::max(0, left) < o.confirm_hits) {
          result_.ended.push_back(t.id);
          continue;
        }
      } else {
        t.state = TrackState::kCoasting;
        if (t.misses > o.max_coast_frames) {
          result_.ended.push_back(t.id);
          continue;
        }
      }
    }
    kept.push_back(t);
  }
  // New tracks for the measurements no track took.
  result_.measurement_track.assign(nm, -1);
  for (int j = 0; j < nm; ++j) {
    if (track_of[j] >= 0) {
      result_.measurement_track[j] = tracks_[track_of[j]].id;
      continue;
    }
    if (!usable[j]) continue;
    Track t;
    t.id = next_id_++;
    t.x << measurements[j].position, 0.0, 0.0;
    t.P = Eigen::Matrix4d::Zero();
    t.P.topLeftCorner<2, 2>() = R[j];
    const double v = o.initial_velocity_sigma_mps * o.initial_velocity_sigma_mps;
    t.P(2, 2) = t.P(3, 3) = v;
    t.history = 1u;
    t.hits = 1;
    t.age = 1;
    t.state = o.confirm_hits <= 1 ? TrackState::kConfirmed : TrackState::kTentative;
    result_.measurement_track[j] = t.id;
    kept.push_back(t);
  }
  tracks_ = std::move(kept);
  // The measurement index of each live track (the assigned one, or the one it started from).
  result_.tracks.clear();
  for (const Track& t : tracks_) {
    TrackedPerson p;
    p.id = t.id;
    p.state = t.state;
    p.position = t.x.head<2>();
    p.velocity = t.x.tail<2>();
    p.position_covariance = t.P.topLeftCorner<2, 2>();
    p.velocity_covariance = t.P.bottomRightCorner<2, 2>();
    p.hits = t.hits;
    p.age = t.age;
    p.misses = t.misses;
    for (int j = 0; j < nm; ++j) {
      if (result_.measurement_track[j] == t.id) p.detection = j;
    }
    result_.tracks.push_back(p);
  }
  std::sort(result_.tracks.begin(), result_.tracks.end(),
            [](const TrackedPerson& a, const TrackedPerson& b) { return a.id < b.id; });
  std::sort(result_.ended.begin(), result_.ended.end());
  return result_;
}

}  // namespace stereoped::tracker
