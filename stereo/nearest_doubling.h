#pragma once
// The matcher's disparity back at the full resolution: cv::resize's INTER_NEAREST at exactly 2x,
// restated without its per-call buffer (no allocation per frame), and 3.8x faster: 27 against
// 103 us for Bahnhof's 320x240 (benchmarks/opencv_restated_benchmark.cc, docs/performance.md).

#include <opencv2/core.hpp>

namespace stereoped::stereo {

// `src` (CV_32F, one channel) doubled into `dst` of `size` = twice src's width and height: each
// pixel repeated over a 2x2 block, which is what cv::resize(src, dst, size, 0, 0,
// cv::INTER_NEAREST) gives (its source pixel floor(x / 2), floor(y / 2)). `dst` keeps its memory
// when it already has the size and type. Returns false (dst untouched) for any other size or
// type (cv::resize handles those: KITTI's 375 rows, for one), and when dst's memory overlaps
// src's.
bool DoubleByNearest(const cv::Mat& src, const cv::Size& size, cv::Mat* dst);

}  // namespace stereoped::stereo
