#include "app/run_health.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace stereoped::app {
namespace {

// Below this fraction of valid depth over the run, most stages have little to work with.
constexpr double kLowValidDepth = 0.35;

}  // namespace

RunHealth::RunHealth(const pipeline::PipelineConfig& config) : config_(config) {}

void RunHealth::AddFrame(const pipeline::FrameOutput& out, const common::StereoImages& images,
                         const pipeline::FramePipeline& pipeline) {
  const double pixels = static_cast<double>(out.disparity.disparity_px.total());
  const double valid = pixels > 0 ? out.disparity.valid_count / pixels : 0.0;
  ++frames_;
  valid_sum_ += valid;
  if (config_.ground.mode == groundplane::GroundMode::kEstimated &&
      out.ground.status == groundplane::GroundStatus::kFallback)
    ++fallbacks_;
  if (frames_ > 1) return;
  // The first frame's pair rectified at full size, and features matched across it.
  cv::Mat gray[2];
  cv::cvtColor(images.left, gray[0], cv::COLOR_BGR2GRAY);  // StereoImages are BGR
  cv::cvtColor(images.right, gray[1], cv::COLOR_BGR2GRAY);
  const stereo::RectifiedPair given = pipeline.rectifier().Rectify(gray[0], gray[1]);
  first_check_ = stereo::CheckRectification(given.left, given.right);
  const stereo::RectificationCheck& g = first_check_;
  spdlog::debug(
      "rectification check on the first frame: {} matches, median row offset {:+.2f} px, {:.0f} % "
      "within 2 px, {:.0f} % of those with positive disparity",
      g.matches, g.median_row_offset_px, 100 * g.agreeing, 100 * g.positive_disparity);
  if (!g.measured || g.fits()) return;
  // Exchanged: the left file through the right camera's maps and the other way round.
  const stereo::RectifiedPair exchanged = pipeline.rectifier().Rectify(gray[1], gray[0]);
  exchanged_check_ = stereo::CheckRectification(exchanged.left, exchanged.right);
  const stereo::RectificationCheck& x = exchanged_check_;
  spdlog::debug(
      "exchanged: {} matches, median row offset {:+.2f} px, {:.0f} % within 2 px, {:.0f} % of "
      "those with positive disparity",
      x.matches, x.median_row_offset_px, 100 * x.agreeing, 100 * x.positive_disparity);
  if (x.fits()) {
    swap_suspected_ = true;
    spdlog::warn(
        "the first pair fits the calibration only with the left and right images exchanged "
        "({} features: rows within {:.1f} px and positive disparities then, against {:+.1f} px "
        "and {:.0f} % positive as given): the images are swapped (image_*_0 must be the left "
        "camera's), or the calibration's cameras are; exchange them and run again",
        x.matches, std::abs(x.median_row_offset_px), g.median_row_offset_px,
        100 * g.positive_disparity);
    return;
  }
  misfit_suspected_ = true;
  if (g.rows_fit) {
    spdlog::warn(
        "the calibration does not fit these images: after rectification the rows of {} matched "
        "features align ({:+.1f} px), but only {:.0f} % of them have positive disparity, with "
        "the images as given or exchanged; check that this calibration is this rig's",
        g.matches, g.median_row_offset_px, 100 * g.positive_disparity);
  } else {
    spdlog::warn(
        "the calibration does not fit these images: after rectification, {} features matched "
        "between left and right lie {:+.1f} px apart in row (median; {:.0f} % within 2 px of "
        "it), where a rig that fits gives well under 1 px. Check that the calibration file is "
        "this rig's and for this resolution (not another camera's of the same image size), that "
        "the images are the raw ones it was made for, and that the cameras did not move since",
        g.matches, g.median_row_offset_px, 100 * g.agreeing);
  }
}

void RunHealth::Report() const {
  if (frames_ == 0) return;
  const double mean_valid = valid_sum_ / frames_;
  if (mean_valid < kLowValidDepth) {
    spdlog::warn(
        "only {:.1f} % of the pixels have valid depth on average (expected >= {:.0f} "
        "%): check the calibration (rectified rows must align), the left/right order, "
        "and disparity.num_disparities_px against the nearest distance in the scene",
        100 * mean_valid, 100 * kLowValidDepth);
  }
  if (fallbacks_ * 2 > frames_) {
    spdlog::warn(
        "the ground plane fell back to the previous or configured plane on {} of {} "
        "frames: its prior (ground.camera_height_m = {:.2f} m, pitch, roll) is probably "
        "wrong for this rig; set them in a --config, or use --ground fixed with the "
        "measured plane",
        fallbacks_, frames_, config_.ground.camera_height_m);
  }
}

}  // namespace stereoped::app
