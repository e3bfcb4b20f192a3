#include "groundplane/ground_plane_estimator.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "common/enum_names.h"
#include "common/options_check.h"

namespace stereoped::groundplane {
constexpr common::EnumName<GroundMode> kGroundModes[] = {{GroundMode::kFixed, "fixed"},
                                                         {GroundMode::kEstimated, "estimated"}};
constexpr common::EnumName<GroundStatus> kGroundStatuses[] = {
    {GroundStatus::kFixed, "fixed"},
    {GroundStatus::kEstimated, "estimated"},
    {GroundStatus::kFallback, "fallback"}};

std::string GroundModeName(GroundMode mode) { return common::NameOf(kGroundModes, mode); }

GroundMode ParseGroundMode(const std::string& name) {
  return common::Parse(kGroundModes, name, "ground mode");
}

std::string GroundStatusName(GroundStatus status) {
  return common::NameOf(kGroundStatuses, status);
}

std::string GroundPlaneResult::Describe() const {
  if (status != GroundStatus::kFallback) return GroundStatusName(status);
  return "fallback: " + fallback_reason;
}

void GroundPlaneOptions::Check() const {
  const common::Violation violated("GroundPlaneOptions");
  if (!(camera_height_m > 0 && camera_height_m < 10))
    violated("camera_height_m", camera_height_m, "in (0, 10)");
  if (seed < 0) violated("seed", seed, ">= 0");
  if (!(std::abs(pitch_deg) < 60)) violated("pitch_deg", pitch_deg, "|pitch| < 60");
  if (!(std::abs(roll_deg) < 60)) violated("roll_deg", roll_deg, "|roll| < 60");
  if (!normal.empty()) {
    if (normal.size() != 3) violated("normal (size)", normal.size(), "empty or 3 numbers");
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    if (!(n.norm() > 1e-6)) violated("normal (length)", n.norm(), "> 0");
    if (!(n.normalized().y() < -0.5)) {
      violated("normal (y of unit normal)", n.normalized().y(),
               "< -0.5: up is -y in the camera frame (within 60 degrees)");
    }
  }
  if (point_stride_px < 1) violated("point_stride_px", point_stride_px, ">= 1");
  if (!(candidate_band_m > 0)) violated("candidate_band_m", candidate_band_m, "> 0");
  if (!(disparity_noise_px > 0 && std::isfinite(disparity_noise_px))) {
    violated("disparity_noise_px", disparity_noise_px, "> 0 and finite");
  }
  if (!(depth_noise_per_m2 >= 0 && std::isfinite(depth_noise_per_m2))) {
    violated("depth_noise_per_m2", depth_noise_per_m2, "> 0 and finite, or 0 (auto)");
  }
  if (!(max_range_m >= 0 && std::isfinite(max_range_m))) {
    violated("max_range_m", max_range_m, "> 0 and finite, or 0 (auto)");
  }
  if (!(max_range_noise_m > 0 && std::isfinite(max_range_noise_m))) {
    violated("max_range_noise_m", max_range_noise_m, "> 0 and finite");
  }
  if (!(occupancy_cell_m > 0)) violated("occupancy_cell_m", occupancy_cell_m, "> 0");
  if (!(max_cell_density > 0)) violated("max_cell_density", max_cell_density, "> 0");
  if (ransac_iterations < 1) violated("ransac_iterations", ransac_iterations, ">= 1");
  if (!(ransac_threshold_m > 0)) violated("ransac_threshold_m", ransac_threshold_m, "> 0");
  if (!(ransac_below_weight >= 0)) violated("ransac_below_weight", ransac_below_weight, ">= 0");
  if (!(max_tilt_from_prior_deg > 0 && max_tilt_from_prior_deg <= 90)) {
    violated("max_tilt_from_prior_deg", max_tilt_from_prior_deg, "in (0, 90]");
  }
  if (!(robust_loss_scale_m > 0)) violated("robust_loss_scale_m", robust_loss_scale_m, "> 0");
  if (max_refinement_points < 3) violated("max_refinement_points", max_refinement_points, ">= 3");
  if (max_refinement_iterations < 0 || max_refinement_iterations > 1000) {
    violated("max_refinement_iterations", max_refinement_iterations, "in [0, 1000]");
  }
  if (!(prior_sigma_normal > 0)) violated("prior_sigma_normal", prior_sigma_normal, "> 0");
  if (!(prior_sigma_height_m > 0)) violated("prior_sigma_height_m", prior_sigma_height_m, "> 0");
  if (min_inliers < 3) violated("min_inliers", min_inliers, ">= 3");
  if (!(max_tilt_change_deg > 0)) violated("max_tilt_change_deg", max_tilt_change_deg, "> 0");
  if (!(search_max_pitch_deg >= 0 && search_max_pitch_deg <= 45)) {
    violated("search_max_pitch_deg", search_max_pitch_deg, "in [0, 45]");
  }
  if (!(search_max_roll_deg >= 0 && search_max_roll_deg <= 45)) {
    violated("search_max_roll_deg", search_max_roll_deg, "in [0, 45]");
  }
  if (!(search_step_deg >= 0.25 && search_step_deg <= 10)) {
    violated("search_step_deg", search_step_deg, "in [0.25, 10]");
  }
  if (reinit_after_fallbacks < 0)
    violated("reinit_after_fallbacks", reinit_after_fallbacks, ">= 0 (0 = never)");
  if (!(min_camera_height_m >= 0 && max_camera_height_m > min_camera_height_m)) {
    violated("max_camera_height_m", max_camera_height_m, "> min_camera_height_m >= 0");
  }
}

GroundPlane GroundPlaneOptions::ConfiguredPlane() const {
  if (normal.size() == 3) {
    return GroundPlane::FromNormalAndHeight(Eigen::Vector3d(normal[0], normal[1], normal[2]),
                                            camera_height_m);
  }
  return GroundPlane::FromHeightPitchRoll(camera_height_m, pitch_deg, roll_deg);
}

GroundPlaneOptions ResolveForMatcher(const GroundPlaneOptions& options, double disparity_at_1m_px) {
  options.Check();
  if (!(std::isfinite(disparity_at_1m_px) && disparity_at_1m_px > 0.0)) {
    throw std::invalid_argument("ResolveForMatcher: the matcher's disparity at 1 m (" +
                                std::to_string(disparity_at_1m_px) + " px) must be positive");
  }
  GroundPlaneOptions resolved = options;
  if (resolved.depth_noise_per_m2 == 0.0) {
    resolved.depth_noise_per_m2 = options.disparity_noise_px / disparity_at_1m_px;
  }
  if (resolved.max_range_m == 0.0) {
    resolved.max_range_m = std::sqrt(options.max_range_noise_m / resolved.depth_noise_per_m2);
  }
  if (!(resolved.IsResolved() && std::isfinite(resolved.depth_noise_per_m2) &&
        std::isfinite(resolved.max_range_m))) {
    throw std::invalid_argument(
        "ResolveForMatcher: no finite depth noise (" + std::to_string(resolved.depth_noise_per_m2) +
        ") and range (" + std::to_string(resolved.max_range_m) + " m) for a disparity at 1 m of " +
        std::to_string(disparity_at_1m_px) + " px");
  }
  return resolved;
}

GroundPlaneEstimator::GroundPlaneEstimator(const GroundPlaneOptions& options,
                                           double disparity_at_1m_px)
    : options_(ResolveForMatcher(options, disparity_at_1m_px)),
      refinement_(options_.max_refinement_points) {
  Reset();
}

void GroundPlaneEstimator::Reset() {
  prior_ = options_.ConfiguredPlane();
  have_previous_ = false;
  frame_ = 0;
  consecutive_fallbacks_ = 0;
}

std::optional<GroundPlane> SearchGroundPlane(const cv::Mat& points, const GroundPlaneOptions& o) {
  if (!o.IsResolved()) {
    throw std::invalid_argument("SearchGroundPlane: options with auto left (ResolveForMatcher)");
  }
  if (points.empty() || points.type() != CV_32FC3) return std::nullopt;
  // Every 8th pixel of the cloud, below the camera (y > 0: the ground is down there for any
  // tilt in the search range) and within range.
  std::vector<Eigen::Vector3d> below;
  for (int v = 0; v < points.rows; v += 8) {
    const cv::Vec3f* row = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < points.cols; u += 8) {
      const cv::Vec3f& p = row[u];
      if (p[2] > 0.0f && p[2] <= o.max_range_m && p[1] > 0.0f) below.emplace_back(p[0], p[1], p[2]);
    }
  }
  if (static_cast<int>(below.size()) < o.min_inliers / 4) return std::nullopt;
  // Camera heights in 2 cm bins; a peak is the count within +-5 cm.
  const double bin = 0.02;
  const int bins =
      static_cast<int>(std::ceil((o.max_camera_height_m - o.min_camera_height_m) / bin)) + 1;
  std::vector<int> histogram(bins);
  double best_score = 0, best_pitch = 0, best_roll = 0, best_height = 0;
  for (double pitch = -o.search_max_pitch_deg; pitch <= o.search_max_pitch_deg + 1e-9;
       pitch += o.search_step_deg) {
    for (double roll = -o.search_max_roll_deg; roll <= o.search_max_roll_deg + 1e-9;
         roll += o.search_step_deg) {
      const Eigen::Vector3d n = GroundPlane::FromHeightPitchRoll(1.0, pitch, roll).normal;
      std::fill(histogram.begin(), histogram.end(), 0);
      for (const Eigen::Vector3d& p : below) {
        const double h = -n.dot(p);  // the camera height if p were on the ground
        const int b = static_cast<int>((h - o.min_camera_height_m) / bin);
        if (b >= 0 && b < bins) ++histogram[b];
      }
      for (int b = 0; b < bins; ++b) {
        int peak = 0;
        for (int k = std::max(0, b - 2); k <= std::min(bins - 1, b + 2); ++k) peak += histogram[k];
        // Ties go to the lower surface (the larger height): the ground is below everything.
        if (peak > best_score || (peak == best_score && peak > 0)) {
          best_score = peak;
          best_pitch = pitch;
          best_roll = roll;
          best_height = o.min_camera_height_m + (b + 0.5) * bin;
        }
      }
    }
  }
  if (best_score < 0.25 * o.min_inliers) return std::nullopt;
  return GroundPlane::FromHeightPitchRoll(best_height, best_pitch, best_roll);
}

GroundPlaneResult GroundPlaneEstimator::Fallback(const std::string& why,
                                                 const GroundPlaneResult& partial) {
  ++consecutive_fallbacks_;
  GroundPlaneResult result = partial;
  result.plane = prior_;
  result.status = GroundStatus::kFallback;
  result.fallback_reason =
      why + (have_previous_ ? " (previous plane kept)" : " (configured plane used)");
  return result;
}

GroundPlaneResult GroundPlaneEstimator::Estimate(const GroundPlaneInput& input) {
  GroundPlaneResult result;
  if (options_.mode == GroundMode::kFixed) {
    result.plane = prior_;
    result.status = GroundStatus::kFixed;
    return result;
  }
  ++frame_;
  if (input.points.empty() || input.points.type() != CV_32FC3) {
    return Fallback("no point cloud", result);
  }
  // No plane of our own yet, or stuck on a wrong one: look for the ground without a prior.
  const bool stuck = options_.reinit_after_fallbacks > 0 &&
                     consecutive_fallbacks_ >= options_.reinit_after_fallbacks;
  if (options_.search_prior && (!have_previous_ || stuck)) {
    if (const std::optional<GroundPlane> found = SearchGroundPlane(input.points, options_)) {
      result.prior_searched = true;
      result.searched_prior = *found;
      result.search_reason = stuck
                                 ? std::to_string(consecutive_fallbacks_) + " consecutive fallbacks"
                                 : "no plane estimated yet";
      prior_ = *found;
      have_previous_ = false;  // no tilt-change gate against the abandoned plane
      consecutive_fallbacks_ = 0;
    }
  }
  if (!(input.f_px > 0)) {
    throw std::invalid_argument(
        "ground plane: f_px must be > 0 (the rectified focal length), got " +
        std::to_string(input.f_px));
  }
  const double f = input.f_px;
  const int stride = options_.point_stride_px;
  const double pixel_area_scale = stride * stride / (f * f);

  // Occupancy on the prior plane: weight = fronto-parallel area covered by the sample, summed
  // on a dense grid over the samples' cells (held by the estimator, like the lists below).
  std::vector<Sample>& samples = scratch_.samples;
  samples.clear();
  samples.reserve(input.points.total() / (stride * stride) + 1);
  const double inv_cell = 1.0 / options_.occupancy_cell_m;
  // A point this far to the side at z <= max_range_m is outside any rectified camera's view
  // (|u - cx| / f > 4): depth garbage, and a cell index that would not fit.
  const double max_lateral_m = 4.0 * options_.max_range_m;
  std::int64_t x_min = 0, x_max = -1, z_min = 0, z_max = -1;
  for (int v = 0; v < input.points.rows; v += stride) {
    const cv::Vec3f* row = input.points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < input.points.cols; u += stride) {
      const cv::Vec3f& p = row[u];
      if (!(p[2] > 0.0f) || p[2] > options_.max_range_m) continue;
      const Eigen::Vector3d point(p[0], p[1], p[2]);
      const double height = prior_.HeightOf(point);
      if (height < -1.0 || height > 3.0) continue;
      const Eigen::Vector2d g = prior_.GroundCoordinates(point);
      if (!(std::abs(g.x()) <= max_lateral_m && std::abs(g.y()) <= max_lateral_m)) continue;
      const auto cx = static_cast<std::int64_t>(std::floor(g.x() * inv_cell));
      const auto cz = static_cast<std::int64_t>(std::floor(g.y() * inv_cell));
      if (samples.empty()) {
        x_min = x_max = cx;
        z_min = z_max = cz;
      }
      x_min = std::min(x_min, cx);
      x_max = std::max(x_max, cx);
      z_min = std::min(z_min, cz);
      z_max = std::max(z_max, cz);
      samples.push_back({point, cx, cz, height, point.z() * point.z() * pixel_area_scale});
    }
  }
  const std::int64_t grid_w = x_max - x_min + 1;
  std::vector<double>& occupancy = scratch_.occupancy;
  occupancy.assign(static_cast<size_t>(grid_w * (z_max - z_min + 1)), 0.0);
  const auto cell_of = [&](const Sample& s) {
    return static_cast<size_t>((s.cz - z_min) * grid_w + (s.cx - x_min));
  };
  for (const Sample& s : samples) occupancy[cell_of(s)] += s.weight;
  const double max_cell_weight =
      options_.max_cell_density * options_.occupancy_cell_m * options_.occupancy_cell_m;
  std::vector<Eigen::Vector3d>& candidates = scratch_.candidates;
  candidates.clear();
  for (const Sample& s : samples) {
    if (std::abs(s.height) < options_.candidate_band_m &&
        occupancy[cell_of(s)] <= max_cell_weight) {
      candidates.push_back(s.point);
    }
  }
  result.candidate_count = static_cast<int>(candidates.size());
  if (result.candidate_count < options_.min_inliers) {
    return Fallback("only " + std::to_string(result.candidate_count) +
                        " ground candidates (ground not visible?)",
                    result);
  }

  RansacPlaneOptions ransac;
  ransac.iterations = options_.ransac_iterations;
  ransac.inlier_threshold_m = options_.ransac_threshold_m;
  ransac.below_weight = options_.ransac_below_weight;
  ransac.max_angle_to_reference_deg = options_.max_tilt_from_prior_deg;
  ransac.reference_normal = prior_.normal;
  ransac.seed = static_cast<std::uint32_t>(options_.seed) + static_cast<std::uint32_t>(frame_);
  FitPlaneRansac(candidates, ransac, &scratch_.ransac, &scratch_.ransac_scoring);
  const RansacPlaneReport& report = scratch_.ransac;
  result.ransac_trials = report.trials;
  result.inlier_count = report.inlier_count;
  if (!report.success || report.inlier_count < options_.min_inliers) {
    return Fallback("RANSAC found " + std::to_string(report.inlier_count) + " inliers", result);
  }

  // Refinement on the RANSAC inliers, evenly thinned (the cost is linear in their number, the
  // gain is not). Each point's residual is in units of its expected noise, which grows as z^2.
  const size_t inliers =
      static_cast<size_t>(std::count(report.inlier_mask.begin(), report.inlier_mask.end(), true));
  const size_t step =
      (inliers + options_.max_refinement_points - 1) / options_.max_refinement_points;
  std::vector<const Eigen::Vector3d*>& used_points = scratch_.refinement_points;
  std::vector<double>& sigmas = scratch_.refinement_sigmas;
  used_points.clear();
  sigmas.clear();
  for (size_t i = 0, inlier = 0; i < candidates.size(); ++i) {
    if (!report.inlier_mask[i]) continue;
    if (inlier++ % step != 0) continue;
    const Eigen::Vector3d& p = candidates[i];
    const double depth_sigma = options_.depth_noise_per_m2 * p.z() * p.z();
    used_points.push_back(&p);
    sigmas.push_back(std::sqrt(options_.robust_loss_scale_m * options_.robust_loss_scale_m +
                               depth_sigma * depth_sigma));
  }
  const int used = static_cast<int>(used_points.size());
  refinement_.SetPoints(used_points, sigmas);
  if (options_.use_temporal_prior && have_previous_) {
    // A soft pull towards the previous frame's plane.
    refinement_.SetPrior(prior_, options_.prior_sigma_normal, options_.prior_sigma_height_m);
  } else {
    refinement_.ClearPrior();
  }
  Eigen::Vector3d refined_normal = report.plane.normal;
  double refined_d = report.plane.d;
  if (options_.max_refinement_iterations > 0) {
    result.refinement_iterations =
        refinement_.Solve(options_.max_refinement_iterations, &refined_normal, &refined_d);
  }

  GroundPlane plane;
  plane.normal = refined_normal.normalized();
  plane.d = refined_d;
  if (plane.normal.y() > 0) {  // keep "up" up
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  double sum_sq = 0.0;
  for (const Eigen::Vector3d* p : used_points) sum_sq += std::pow(plane.HeightOf(*p), 2);
  result.rms_m = used > 0 ? std::sqrt(sum_sq / used) : 0.0;
  if (!plane.IsFinite()) return Fallback("refinement diverged", result);

  const double tilt_change = plane.AngleToDeg(prior_);
  if (have_previous_ && tilt_change > options_.max_tilt_change_deg) {
    return Fallback("tilt changed by " + std::to_string(tilt_change) + " deg", result);
  }
  if (plane.d < options_.min_camera_height_m || plane.d > options_.max_camera_height_m) {
    return Fallback("camera height " + std::to_string(plane.d) + " m out of bounds", result);
  }
  result.plane = plane;
  result.status = GroundStatus::kEstimated;
  prior_ = plane;
  have_previous_ = true;
  consecutive_fallbacks_ = 0;
  return result;
}

}  // namespace stereoped::groundplane
