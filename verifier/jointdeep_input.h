#pragma once
// The jointDeep input: the box resized to an 84x28 window (rows x cols) and three channels,
//   ch1: luma Y;
//   ch2: the Y, U, V planes at half size tiled as [Y U; V 0];
//   ch3: the Sobel gradient magnitude of each half-size plane, tiled as [eY eU; eV max],
// each standardised per sample, (x - mean) / (std + epsilon).
// The channels are computed on a crop enlarged by `context` about the box centre and the central
// window is kept, so resizing and gradients see real pixels at the window border. Parts of the
// crop outside the image repeat the image border.

#include <opencv2/core.hpp>
#include <vector>

#include "verifier/sobel3x3.h"

namespace stereoped::verifier {

struct JointDeepInputOptions {
  int rows = 84;  // window rows; even (half-size tiles); the network's input_rows
  int cols = 28;  // window cols; even
  // The crop is enlarged 1.4x (the reference); the margin is rounded to an even number of window
  // pixels per side: 16 rows and 6 cols for 84x28.
  double context = 1.4;
  // Per-sample standardisation (x - mean) / (std + epsilon); 1e-5 as the reference.
  double std_epsilon = 1e-5;

  int margin_rows() const;
  int margin_cols() const;
  void Check() const;
};

// The number of floats of one input: 3 x rows x cols.
inline size_t JointDeepInputSize(const JointDeepInputOptions& o) {
  return static_cast<size_t>(3) * o.rows * o.cols;
}

// image: 8-bit BGR, BGRA or gray (gray gives flat U and V). box: full-body box in image pixels
// (x, y = its top-left corner); it may lie partly or wholly outside the image and be tiny
// (sides below 1 px are raised to 1 px). `mirror` flips the window left-right (training).
// Writes JointDeepInputSize floats to `out`. Throws std::invalid_argument for an empty image,
// an unsupported pixel type or a non-finite box.
void MakeJointDeepInput(const cv::Mat& image, const cv::Rect2d& box,
                        const JointDeepInputOptions& options, bool mirror, float* out);

// Intermediate images, kept between calls so that repeated windows allocate nothing (freeing and
// re-growing them every call cost half the time in page faults). One per thread.
struct JointDeepInputScratch {
  cv::Mat crop, crop_f, yuv, planes[3], half, gx, gy, magnitude, edge_max;
  std::vector<unsigned char> shrunk;  // CropWindow's area-averaged crop
  Sobel3x3Scratch sobel;
};
void MakeJointDeepInput(const cv::Mat& image, const cv::Rect2d& box, const JointDeepInputOptions& o,
                        bool mirror, float* out, JointDeepInputScratch* t);
std::vector<float> MakeJointDeepInput(const cv::Mat& image, const cv::Rect2d& box,
                                      const JointDeepInputOptions& options, bool mirror = false);

}  // namespace stereoped::verifier
