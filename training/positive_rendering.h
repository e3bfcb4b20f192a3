#pragma once
// How a training sample is shown to jointDeep: the way the frame loop shows it a candidate.
//  - The box: the frame loop's verifier box is never the person's box; it is off by the error of
//    the depth detector and of the proposals (BoxJitter, measured by box_jitter.h against the
//    annotations of the fitting frames).
//  - The size: the pipeline sees people 50-300 px tall, and a small one has only the pixels of a
//    small one. A crop of a 96 px person is first shrunk to the drawn height (area averaging),
//    then cut and resampled by the same MakeJointDeepInput the frame loop calls.
//  - The camera: brightness, contrast, blur, noise and gray (KITTI's gray pairs) in the range
//    of the ETH and KITTI cameras. Negatives get these too, so that none of them tells the
//    classes apart.

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>

#include "training/box_jitter.h"
#include "verifier/jointdeep_input.h"

namespace stereoped::training {

struct RenderOptions {
  // Heights (px) a person is rendered at, log-uniform: the pipeline's range (people >= 50 px are
  // evaluated; the bank finds upper bodies up to ~300 px at 2 m). A crop is shrunk to the height,
  // never enlarged (enlarging adds no detail the camera would have seen).
  double min_height_px = 50;
  double max_height_px = 300;
  // Photometric range (both classes, training only). Brightness: an offset in 8-bit units;
  // contrast: a gain about the crop's mean; the ETH frames and KITTI's daylight pairs differ by
  // about these. Blur: a Gaussian of sigma up to blur_max_px (motion, focus, JPEG-like
  // softening); noise: Gaussian, sigma up to noise_max (8-bit units; ETH's dark frames).
  double brightness_max = 25;
  double contrast_min = 0.7, contrast_max = 1.3;
  double blur_max_px = 1.0;
  double noise_max = 5;
  // Probability that a colour sample is shown in gray (KITTI's stereo 2012 pairs are gray).
  double gray_probability = 0.1;
  // Probability that a sample is shown as it is (no photometric change).
  double plain_probability = 0.3;

  void Check() const;
};

// One drawn rendering.
struct Rendering {
  double target_height_px = 0;  // 0: the sample's own size
  double dx = 0, dy = 0, log_scale = 0;
  bool photometric = false;
  double brightness = 0, contrast = 1, blur_sigma = 0, noise_sigma = 0;
  bool gray = false;
  uint64_t noise_seed = 0;
};

// A positive's rendering: a height (log-uniform in the options' range), a box error from
// `jitter`, and (when `photometric`) a camera drawn from the options.
Rendering DrawPositiveRendering(const RenderOptions& options, const BoxJitter& jitter,
                                bool photometric, std::mt19937_64* rng);
// A negative's: its own box and size, a camera.
Rendering DrawNegativeRendering(const RenderOptions& options, std::mt19937_64* rng);

struct RenderScratch {
  cv::Mat region, work;
  verifier::JointDeepInputScratch input;
};

// The network's input (verifier::JointDeepInputSize floats) for `box` of `image` shown as `r`:
// `box` is the person's 3:1 box (positives) or the window itself (negatives); the rendered
// verifier box is `box` moved by (dx, dy) and scaled by exp(log_scale). Without a size change or
// a photometric change this is exactly MakeJointDeepInput(image, box, ...), the frame loop's
// crop.
void RenderInput(const cv::Mat& image, const cv::Rect2d& box, const Rendering& r,
                 const verifier::JointDeepInputOptions& input, bool mirror, float* out,
                 RenderScratch* scratch);

// The rendered image region (8-bit BGR, at the rendered size, camera applied) and the verifier
// box in it; without a size or camera change, the image itself and the rendered box.
void RenderView(const cv::Mat& image, const cv::Rect2d& box, const Rendering& r,
                const verifier::JointDeepInputOptions& input, cv::Mat* view, cv::Rect2d* view_box,
                RenderScratch* scratch);

// The rendered verifier box of `box` (image pixels) and the height it is seen at.
cv::Rect2d RenderedBox(const cv::Rect2d& box, const Rendering& r);
double RenderedHeight(const cv::Rect2d& box, const Rendering& r);

}  // namespace stereoped::training
