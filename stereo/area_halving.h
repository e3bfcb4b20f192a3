#pragma once
// The matcher's half-scale pair: cv::resize's INTER_AREA at exactly 1/2, restated without its
// per-call buffers (issue 17: no allocation per frame).

#include <opencv2/core.hpp>

namespace stereoped::stereo {

// `src` (8-bit, one channel, even width and height) halved into `dst`: each output pixel the
// rounded mean of its 2x2 block, (a + b + c + d + 2) >> 2, which is what cv::resize(src, dst,
// {}, 0.5, 0.5, cv::INTER_AREA) gives for such an image. `dst` keeps its memory when it already
// has the size. Returns false (dst untouched) for any other image, and for dst == src:
// cv::resize handles those.
bool HalveByArea(const cv::Mat& src, cv::Mat* dst);

}  // namespace stereoped::stereo
