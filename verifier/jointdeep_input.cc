#include "verifier/jointdeep_input.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "common/options_check.h"
#include "verifier/window_crop.h"

namespace stereoped::verifier {
namespace {

int EvenMargin(double context, int side) {
  return 2 * static_cast<int>(std::lround((context - 1.0) * side / 4.0));
}

void Standardise(float* x, size_t n, double epsilon) {
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < n; ++i) sum += x[i];
  const double mean = sum / n;
  for (size_t i = 0; i < n; ++i) sum2 += (x[i] - mean) * (x[i] - mean);
  const double inv = 1.0 / (std::sqrt(sum2 / n) + epsilon);
  for (size_t i = 0; i < n; ++i) x[i] = static_cast<float>((x[i] - mean) * inv);
}

}  // namespace

int JointDeepInputOptions::margin_rows() const { return EvenMargin(context, rows); }
int JointDeepInputOptions::margin_cols() const { return EvenMargin(context, cols); }

void JointDeepInputOptions::Check() const {
  const common::Violation violated("JointDeepInputOptions");
  if (rows < 4 || rows % 2 != 0) violated("rows", rows, "even, >= 4");
  if (cols < 4 || cols % 2 != 0) violated("cols", cols, "even, >= 4");
  if (!(context >= 1.0 && context <= 3.0)) violated("context", context, "in [1, 3]");
  if (!(std_epsilon > 0 && std_epsilon < 1)) violated("std_epsilon", std_epsilon, "in (0, 1)");
}

void MakeJointDeepInput(const cv::Mat& image, const cv::Rect2d& box, const JointDeepInputOptions& o,
                        bool mirror, float* out) {
  JointDeepInputScratch scratch;
  MakeJointDeepInput(image, box, o, mirror, out, &scratch);
}

void MakeJointDeepInput(const cv::Mat& image, const cv::Rect2d& box, const JointDeepInputOptions& o,
                        bool mirror, float* out, JointDeepInputScratch* t) {
  const int mr = o.margin_rows(), mc = o.margin_cols();
  const int ctx_rows = o.rows + 2 * mr, ctx_cols = o.cols + 2 * mc;
  // The box maps onto the central rows x cols; the context crop extends it by the margins.
  const double bw = std::max(box.width, 1.0), bh = std::max(box.height, 1.0);
  const double cw = bw * ctx_cols / o.cols, chh = bh * ctx_rows / o.rows;
  const cv::Rect2d context(box.x + box.width / 2 - cw / 2, box.y + box.height / 2 - chh / 2, cw,
                           chh);
  CropWindow(image, context, cv::Size(ctx_cols, ctx_rows), &t->crop, &t->shrunk);
  if (mirror) cv::flip(t->crop, t->crop, 1);
  t->crop.convertTo(t->crop_f, CV_32F, 1.0 / 255.0);
  cv::cvtColor(t->crop_f, t->yuv, cv::COLOR_BGR2YUV);
  cv::split(t->yuv, t->planes);

  const int rows = o.rows, cols = o.cols, hr = rows / 2, hc = cols / 2;
  const size_t plane_size = static_cast<size_t>(rows) * cols;
  cv::Mat ch1(rows, cols, CV_32F, out);
  cv::Mat ch2(rows, cols, CV_32F, out + plane_size);
  cv::Mat ch3(rows, cols, CV_32F, out + 2 * plane_size);
  t->planes[0](cv::Rect(mc, mr, cols, rows)).copyTo(ch1);

  const cv::Rect half_window(mc / 2, mr / 2, hc, hr);
  const cv::Rect tiles[4] = {cv::Rect(0, 0, hc, hr), cv::Rect(hc, 0, hc, hr),
                             cv::Rect(0, hr, hc, hr), cv::Rect(hc, hr, hc, hr)};
  for (int p = 0; p < 3; ++p) {
    cv::resize(t->planes[p], t->half, cv::Size(ctx_cols / 2, ctx_rows / 2), 0, 0, cv::INTER_AREA);
    t->half(half_window).copyTo(ch2(tiles[p]));
    Sobel3x3(t->half, &t->gx, &t->gy, &t->sobel);
    cv::magnitude(t->gx, t->gy, t->magnitude);
    const cv::Mat e = t->magnitude(half_window);
    e.copyTo(ch3(tiles[p]));
    if (p == 0) {
      e.copyTo(t->edge_max);
    } else {
      cv::max(t->edge_max, e, t->edge_max);
    }
  }
  ch2(tiles[3]).setTo(0);
  t->edge_max.copyTo(ch3(tiles[3]));
  for (int c = 0; c < 3; ++c) Standardise(out + c * plane_size, plane_size, o.std_epsilon);
}

std::vector<float> MakeJointDeepInput(const cv::Mat& image, const cv::Rect2d& box,
                                      const JointDeepInputOptions& options, bool mirror) {
  std::vector<float> out(JointDeepInputSize(options));
  MakeJointDeepInput(image, box, options, mirror, out.data());
  return out;
}

}  // namespace stereoped::verifier
