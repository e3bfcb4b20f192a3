#pragma once
// Area averaging for the images the rectifier shrinks: cv::resize's INTER_AREA at exactly 1/2,
// restated without its per-call buffers (issue 17: no allocation per frame), and whole-block
// averaging into a buffer with a one-block border for a remap to read.

#include <opencv2/core.hpp>

namespace stereoped::stereo {

// `src` (8-bit, one channel, even width and height) halved into `dst`: each output pixel the
// rounded mean of its 2x2 block, (a + b + c + d + 2) >> 2, which is what cv::resize(src, dst,
// {}, 0.5, 0.5, cv::INTER_AREA) gives for such an image. `dst` keeps its memory when it already
// has the size. Returns false (dst untouched) for any other image, and for dst == src:
// cv::resize handles those.
bool HalveByArea(const cv::Mat& src, cv::Mat* dst);

// `raw(crop)` averaged over whole k x k blocks (k >= 2, crop a multiple of k on each side) into
// the inside of `padded`, one block larger on each side, whose border repeats the edge blocks:
// raw pixel x is at (x - crop.x - (k - 1) / 2) / k + 1 in it, in real numbers (the same for y). A
// remap from it reads the raw pixels beyond whole blocks (less than one block at each edge) as
// their nearest block. Any 8-bit image; `padded` keeps its memory when it already has the size, and
// nothing is allocated per call for one channel at k = 2 (HalveByArea).
void AverageBlocksWithBorder(const cv::Mat& raw, const cv::Rect& crop, int k, cv::Mat* padded);

}  // namespace stereoped::stereo
