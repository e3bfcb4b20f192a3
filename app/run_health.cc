#include "app/run_health.h"

#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include "stereo/disparity_estimator.h"

namespace stereoped::app {
namespace {

// Below this fraction of valid depth over the run, most stages have little to work with.
constexpr double kLowValidDepth = 0.35;

}  // namespace

RunHealth::RunHealth(const pipeline::PipelineConfig& config) : config_(config) {}

void RunHealth::AddFrame(const pipeline::FrameOutput& out, const io::StereoImages& images,
                         const pipeline::FramePipeline& pipeline) {
  const double pixels = static_cast<double>(out.disparity.disparity_px.total());
  const double valid = pixels > 0 ? out.disparity.valid_count / pixels : 0.0;
  ++frames_;
  valid_sum_ += valid;
  if (config_.ground.mode == groundplane::GroundMode::kEstimated &&
      out.ground.status == groundplane::GroundStatus::kFallback)
    ++fallbacks_;
  if (frames_ > 1 || out.matcher_pair.left.empty()) return;
  // The first frame with the cameras exchanged: the left file through the right camera's maps and
  // the other way round. A correct pair then matches badly (wrong maps, negative disparities);
  // a swapped pair is rectified right for the first time and matches densely.
  cv::Mat gray[2];
  cv::cvtColor(images.left, gray[0], cv::COLOR_BGR2GRAY);  // StereoImages are BGR
  cv::cvtColor(images.right, gray[1], cv::COLOR_BGR2GRAY);
  const stereo::RectifiedPair exchanged = pipeline.rectifier().Rectify(gray[1], gray[0]);
  stereo::DisparityResult swapped;
  stereo::DisparityEstimator(pipeline.disparity_options())
      .Compute(exchanged.left, exchanged.right, &swapped);
  first_valid_ = valid;
  first_swapped_valid_ = pixels > 0 ? swapped.valid_count / pixels : 0.0;
  swap_suspected_ = first_swapped_valid_ > 1.3 * first_valid_;
  spdlog::debug("left-right check on the first frame: {:.1f} % valid as given, {:.1f} % exchanged",
                100 * first_valid_, 100 * first_swapped_valid_);
  if (swap_suspected_) {
    spdlog::warn(
        "the disparity of the first frame is denser with left and right exchanged "
        "({:.0f} % against {:.0f} % valid): the left and right images are probably "
        "swapped (image_*_0 must be the left camera), or the calibration's cameras are; "
        "exchange them and run again",
        100 * first_swapped_valid_, 100 * first_valid_);
  }
}

void RunHealth::Report() const {
  if (frames_ == 0) return;
  const double mean_valid = valid_sum_ / frames_;
  if (mean_valid < kLowValidDepth) {
    spdlog::warn(
        "only {:.0f} % of the pixels have valid depth on average (expected >= {:.0f} "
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
