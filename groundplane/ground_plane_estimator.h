#pragma once
// Ground plane per frame: fixed (a robot, 3-DoF) or estimated (a helmet, 6-DoF) by occupancy
// selection of ground candidates, RANSAC, and a robust Ceres refinement tied to the previous
// frame's plane. A failed or implausible estimate keeps the previous plane and says so.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundplane/ground_plane.h"
#include "groundplane/plane_refinement.h"
#include "groundplane/ransac_plane.h"

namespace stereoped::groundplane {

// fixed: the configured plane every frame (robot); estimated: fitted every frame (helmet).
enum class GroundMode { kFixed, kEstimated };
std::string GroundModeName(GroundMode mode);
GroundMode ParseGroundMode(const std::string& name);  // throws std::invalid_argument

// What a frame's plane is: the configured one (fixed mode), this frame's fit, or a fallback to
// the previous (or configured) plane because the fit failed or a gate refused it.
enum class GroundStatus { kFixed, kEstimated, kFallback };
std::string GroundStatusName(GroundStatus status);

struct GroundPlaneOptions {
  GroundMode mode = GroundMode::kEstimated;
  // The configured plane: the fixed plane, and the estimator's first prior. Either a normal
  // (3 numbers, any length, pointing up) or, when `normal` is empty, pitch and roll.
  double camera_height_m = 1.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  std::vector<double> normal;

  // Candidate selection. Every point_stride_px-th pixel in each direction is used: ground is
  // smooth, so 1/16 of the points lose nothing and keep the stage well under a millisecond.
  int point_stride_px = 4;
  // Points within this distance of the prior plane are candidates; it should cover the prior's
  // error at max_range_m (1 degree at 12 m is 0.21 m, at 17 m 0.30 m; a full-resolution KITTI
  // matcher's auto range, 23 m, needs a prior within 0.73 degrees, which tracking gives).
  double candidate_band_m = 0.3;

  // Stereo depth noise grows as z^2: sigma_z = k z^2, k = sigma_d / (f s B), the matcher's
  // disparity noise over its disparity of a point 1 m away (focal length at the matcher's
  // scale s times the baseline). It is the matcher's, not a constant: KITTI's rig at half scale
  // (f s B 193 px m) sees the ground at 17 m as well as the ETH rig's (101 px m) at 12 m.
  // disparity_noise_px: sigma_d on pavement, px at the matcher's scale.
  double disparity_noise_px = 0.125;
  // k; 0 (auto) = disparity_noise_px / (f s B): 0.00124 on the ETH rig. (Before stop 28 a 0
  // here meant no z^2 term; a tiny k gives that now.)
  double depth_noise_per_m2 = 0.0;
  // Farther points are not ground candidates: far ground only adds noise. 0 (auto) = the range
  // at which k z^2 reaches max_range_noise_m: 12.0 m on the ETH rig, 16.7 m on KITTI's at half
  // scale, 13.6 m at a third.
  double max_range_m = 0.0;
  double max_range_noise_m = 0.18;
  // Occupancy map on the prior plane: a cell whose points cover more than max_cell_density times
  // its area (each point weighted by the fronto-parallel area of its pixel, z^2 / f^2) holds a
  // vertical structure (person, wall, pole), not ground. Ground covers at most h / z of it.
  double occupancy_cell_m = 0.1;
  double max_cell_density = 1.5;

  // RANSAC: 3-point planes whose normal is within max_tilt_from_prior_deg of the prior's.
  int ransac_iterations = 100;
  double ransac_threshold_m = 0.05;
  // A candidate point farther than ransac_threshold_m below a model counts this much against it
  // (RansacPlaneOptions::below_weight: the ground is the lowest extended surface); 0: off. With
  // 1 (a point below cancels an inlier) the KITTI road plane no longer tilts up to the kerb:
  // docs/tracking.md, "The ground on KITTI".
  double ransac_below_weight = 1.0;
  double max_tilt_from_prior_deg = 12.0;
  int seed = 1;  // RANSAC seed; frame n uses seed + n, so a run is reproducible

  // Ceres refinement (TinySolver) over at most max_refinement_points inliers: point-to-plane
  // distances in units of robust_loss_scale_m (the pavement's depth noise at a few metres)
  // under a Cauchy loss that bends at one such unit. Each point's unit is
  // sqrt(scale^2 + (k z^2)^2) (k = depth_noise_per_m2), so far pavement counts for what it is
  // worth.
  double robust_loss_scale_m = 0.03;
  // 1000 points pin a plane to well under a millimetre of noise; more only cost time.
  int max_refinement_points = 1000;
  int max_refinement_iterations = 10;
  // Temporal prior on the previous frame's plane (estimated mode, from the second frame on).
  bool use_temporal_prior = true;
  double prior_sigma_normal = 0.02;  // ~1.1 degrees of tilt per frame
  double prior_sigma_height_m = 0.05;

  // Search for the ground without a prior: on the first frame, and again after
  // reinit_after_fallbacks consecutive fallbacks, every orientation within search_max_pitch_deg
  // / search_max_roll_deg (steps of search_step_deg) is tried on the points below the camera, and
  // the one whose camera-height histogram has the sharpest peak (the ground is the one surface
  // that collapses to a single height) becomes the prior. A rig whose height nobody measured
  // (KITTI's 1.65 m with the 1 m default) then finds its ground instead of locking onto a wrong
  // plane and holding it forever. search_prior false: the configured plane is the only prior.
  bool search_prior = true;
  double search_max_pitch_deg = 20.0;
  double search_max_roll_deg = 12.0;
  double search_step_deg = 2.0;
  int reinit_after_fallbacks = 3;

  // Gates: a plane outside these is rejected and the previous one kept.
  int min_inliers = 150;
  double max_tilt_change_deg = 8.0;  // between consecutive frames
  double min_camera_height_m = 0.2;
  double max_camera_height_m = 3.0;

  void Check() const;
  // depth_noise_per_m2 and max_range_m are given, not auto.
  bool IsResolved() const { return depth_noise_per_m2 > 0.0 && max_range_m > 0.0; }
  GroundPlane ConfiguredPlane() const;
};

// `options` with depth_noise_per_m2 and max_range_m resolved for a matcher whose disparity of a
// point 1 m away is disparity_at_1m_px (f x processing_scale x baseline, px); values already
// given are kept. Throws std::invalid_argument for a non-positive or non-finite
// disparity_at_1m_px.
GroundPlaneOptions ResolveForMatcher(const GroundPlaneOptions& options, double disparity_at_1m_px);

struct GroundPlaneInput {
  cv::Mat points;     // CV_32FC3 organised cloud, (0,0,0) invalid; rectified left camera frame
  double f_px = 0.0;  // rectified focal length, for the depth-compensating weights
};

struct GroundPlaneResult {
  GroundPlane plane;
  GroundStatus status = GroundStatus::kFallback;
  bool estimated() const { return status == GroundStatus::kEstimated; }
  std::string fallback_reason;  // why, when status == kFallback, e.g. "too few candidates (...)"
  // "fixed", "estimated" or "fallback: <why>", for the log.
  std::string Describe() const;
  // The prior was searched for on this frame (the first one, or after repeated fallbacks): the
  // plane the search found and why it ran, for the log.
  bool prior_searched = false;
  GroundPlane searched_prior;
  std::string search_reason;
  int candidate_count = 0;
  int inlier_count = 0;
  int ransac_trials = 0;
  int refinement_iterations = 0;
  double rms_m = 0.0;  // of the refinement points, metres
};

class GroundPlaneEstimator {
 public:
  // disparity_at_1m_px: the matcher's (ResolveForMatcher), for the options left to auto.
  GroundPlaneEstimator(const GroundPlaneOptions& options, double disparity_at_1m_px);
  // The options with auto resolved.
  const GroundPlaneOptions& options() const { return options_; }

  // Fixed mode returns the configured plane. Estimated mode fits a plane with the previous
  // frame's (or the configured one) as prior and keeps it as the next prior on success.
  GroundPlaneResult Estimate(const GroundPlaneInput& input);
  // Forget the previous frame (a new sequence).
  void Reset();

 private:
  GroundPlaneResult Fallback(const std::string& why, const GroundPlaneResult& partial);

  // One sample of the cloud: its point, occupancy cell on the prior plane, height, weight.
  struct Sample {
    Eigen::Vector3d point;
    std::int64_t cx, cz;
    double height;
    double weight;
  };
  // The per-frame lists, held so that a frame reuses the previous one's memory.
  struct Scratch {
    std::vector<Sample> samples;
    std::vector<double> occupancy;
    std::vector<Eigen::Vector3d> candidates;
    std::vector<const Eigen::Vector3d*> refinement_points;
    std::vector<double> refinement_sigmas;
    RansacPlaneReport ransac;
    std::vector<int> ransac_scoring;
  };

  GroundPlaneOptions options_;
  PlaneRefinement refinement_;
  Scratch scratch_;
  GroundPlane prior_;
  bool have_previous_ = false;
  std::uint64_t frame_ = 0;
  int consecutive_fallbacks_ = 0;
};

// The search above on one cloud: the plane whose orientation (within the options' search
// ranges) gives the sharpest peak of camera heights over the points below the camera, or
// nothing when too few points are there. `options` must be resolved. Exposed for tests.
std::optional<GroundPlane> SearchGroundPlane(const cv::Mat& points,
                                             const GroundPlaneOptions& options);

}  // namespace stereoped::groundplane
