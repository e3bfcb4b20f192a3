#include "training/positive_rendering.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/options_check.h"
#include "verifier/window_crop.h"

namespace stereoped::training {
namespace {

// A draw from N(mean, sd) truncated at 2.5 sd.
double TruncatedNormal(double mean, double sd, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  double z = n(*rng);
  for (int i = 0; i < 8 && std::abs(z) > 2.5; ++i) z = n(*rng);
  return mean + sd * std::clamp(z, -2.5, 2.5);
}

void DrawCamera(const RenderOptions& o, std::mt19937_64* rng, Rendering* r) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (u(*rng) < o.plain_probability) return;
  r->photometric = true;
  r->brightness = (2 * u(*rng) - 1) * o.brightness_max;
  r->contrast = o.contrast_min + u(*rng) * (o.contrast_max - o.contrast_min);
  r->blur_sigma = u(*rng) * o.blur_max_px;
  r->noise_sigma = u(*rng) * o.noise_max;
  r->gray = u(*rng) < o.gray_probability;
  r->noise_seed = (*rng)();
}

// The image's change of size: shrink to the target height, never enlarge.
double ShrinkFactor(const cv::Rect2d& box, const Rendering& r) {
  if (!(r.target_height_px > 0) || !(box.height > r.target_height_px)) return 1.0;
  return r.target_height_px / box.height;
}

void ApplyCamera(const Rendering& r, cv::Mat* bgr, cv::Mat* work) {
  if (r.gray) {
    cv::cvtColor(*bgr, *work, cv::COLOR_BGR2GRAY);
    cv::cvtColor(*work, *bgr, cv::COLOR_GRAY2BGR);
  }
  const cv::Scalar mean = cv::mean(*bgr);
  const double m = (mean[0] + mean[1] + mean[2]) / 3.0;
  bgr->convertTo(*work, CV_32FC3, r.contrast, (1.0 - r.contrast) * m + r.brightness);
  if (r.blur_sigma >= 0.2) cv::GaussianBlur(*work, *work, cv::Size(0, 0), r.blur_sigma);
  if (r.noise_sigma > 0) {
    cv::Mat noise(work->size(), CV_32FC3);
    cv::RNG(r.noise_seed).fill(noise, cv::RNG::NORMAL, 0.0, r.noise_sigma);
    *work += noise;
  }
  work->convertTo(*bgr, CV_8UC3);  // saturating
}

}  // namespace

void RenderOptions::Check() const {
  const common::Violation violated("RenderOptions");
  if (!(min_height_px >= 16)) violated("min_height_px", min_height_px, ">= 16");
  if (!(max_height_px >= min_height_px))
    violated("max_height_px", max_height_px, ">= min_height_px");
  if (!(brightness_max >= 0 && brightness_max <= 128))
    violated("brightness_max", brightness_max, "in [0, 128]");
  if (!(contrast_min > 0 && contrast_min <= 1)) violated("contrast_min", contrast_min, "in (0, 1]");
  if (!(contrast_max >= 1 && contrast_max <= 4))
    violated("contrast_max", contrast_max, "in [1, 4]");
  if (!(blur_max_px >= 0 && blur_max_px <= 5)) violated("blur_max_px", blur_max_px, "in [0, 5]");
  if (!(noise_max >= 0 && noise_max <= 50)) violated("noise_max", noise_max, "in [0, 50]");
  if (!(gray_probability >= 0 && gray_probability <= 1))
    violated("gray_probability", gray_probability, "in [0, 1]");
  if (!(plain_probability >= 0 && plain_probability <= 1))
    violated("plain_probability", plain_probability, "in [0, 1]");
}

Rendering DrawPositiveRendering(const RenderOptions& o, const BoxJitter& j, bool photometric,
                                std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Rendering r;
  r.target_height_px = o.min_height_px * std::pow(o.max_height_px / o.min_height_px, u(*rng));
  r.dx = TruncatedNormal(j.mean_dx, j.sd_dx, rng);
  r.dy = TruncatedNormal(j.mean_dy, j.sd_dy, rng);
  r.log_scale = TruncatedNormal(j.mean_log_scale, j.sd_log_scale, rng);
  if (photometric) DrawCamera(o, rng, &r);
  return r;
}

Rendering DrawNegativeRendering(const RenderOptions& o, std::mt19937_64* rng) {
  Rendering r;
  DrawCamera(o, rng, &r);
  return r;
}

cv::Rect2d RenderedBox(const cv::Rect2d& box, const Rendering& r) {
  const double h = box.height * std::exp(r.log_scale), w = box.width * std::exp(r.log_scale);
  const double cx = box.x + box.width / 2 + r.dx * box.height;
  const double cy = box.y + box.height / 2 + r.dy * box.height;
  return {cx - w / 2, cy - h / 2, w, h};
}

double RenderedHeight(const cv::Rect2d& box, const Rendering& r) {
  return box.height * ShrinkFactor(box, r);
}

void RenderView(const cv::Mat& image, const cv::Rect2d& box, const Rendering& r,
                const verifier::JointDeepInputOptions& input, cv::Mat* view, cv::Rect2d* view_box,
                RenderScratch* scratch) {
  RenderScratch* const t = scratch;
  const cv::Rect2d v = RenderedBox(box, r);
  const double k = ShrinkFactor(box, r);
  if (k == 1.0 && !r.photometric) {
    *view = image;
    *view_box = v;
    return;
  }
  // The pixels MakeJointDeepInput reads (the context crop about v), plus 4 rendered pixels for
  // the blur and the resampling, cut at the rendered size.
  const double cw = v.width * (input.cols + 2 * input.margin_cols()) / input.cols;
  const double ch = v.height * (input.rows + 2 * input.margin_rows()) / input.rows;
  const double pad = 4.0 / k;
  cv::Rect2d region(v.x + v.width / 2 - cw / 2 - pad, v.y + v.height / 2 - ch / 2 - pad,
                    cw + 2 * pad, ch + 2 * pad);
  if (k == 1.0) {  // whole pixels: the crop is a copy, not a resampling
    const double x0 = std::floor(region.x), y0 = std::floor(region.y);
    region = cv::Rect2d(x0, y0, std::ceil(region.x + region.width) - x0,
                        std::ceil(region.y + region.height) - y0);
  }
  const cv::Size size(std::max(1, static_cast<int>(std::lround(region.width * k))),
                      std::max(1, static_cast<int>(std::lround(region.height * k))));
  verifier::CropWindow(image, region, size, &t->region);
  if (r.photometric) ApplyCamera(r, &t->region, &t->work);
  const double kx = size.width / region.width, ky = size.height / region.height;
  *view = t->region;
  *view_box = cv::Rect2d((v.x - region.x) * kx, (v.y - region.y) * ky, v.width * kx, v.height * ky);
}

void RenderInput(const cv::Mat& image, const cv::Rect2d& box, const Rendering& r,
                 const verifier::JointDeepInputOptions& input, bool mirror, float* out,
                 RenderScratch* scratch) {
  RenderScratch* const t = scratch;
  cv::Mat view;
  cv::Rect2d view_box;
  RenderView(image, box, r, input, &view, &view_box, t);
  verifier::MakeJointDeepInput(view, view_box, input, mirror, out, &t->input);
}

}  // namespace stereoped::training
