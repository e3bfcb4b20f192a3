#pragma once
// The matcher's half-scale pair in one pass (issue 17): a bilinear remap of a raw image halved by
// area, HalveByArea(cv::remap(src, map1, map2, cv::INTER_LINEAR)) pixel for pixel, without making
// the full-size image. On CPUs with AVX-512 (F and BW) 16 remapped pixels per step, their four
// taps fetched by two gathers: 0.58 -> 0.26 ms per 640x480 Bahnhof image here; elsewhere, and
// when STEREOPED_CPU names another path (common/cpu_paths.h), cv::remap into a scratch image and
// then HalveByArea.

#include <opencv2/core.hpp>
#include <string>

namespace stereoped::stereo {

// `src` 8-bit gray; `map1` CV_16SC2 and `map2` CV_16UC1 (cv::convertMaps' fixed-point maps) of
// one even size; the border is constant 0, as cv::remap's default. `dst` keeps its memory when
// it already has the half size; `scratch` is the generic path's full-size image. Returns false
// (dst untouched) for other inputs: the caller remaps and reduces them itself.
bool RemapAndHalve(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2, cv::Mat* scratch,
                   cv::Mat* dst);

// "avx512" or "generic": the path RemapAndHalve takes on this machine.
std::string RemapAndHalvePath();

// The arithmetic the AVX-512 path restates, one pixel at a time (it takes the border pixels this
// way): exposed so that tests check it on any CPU. Same inputs as RemapAndHalve (asserted).
void RemapAndHalvePerPixel(const cv::Mat& src, const cv::Mat& map1, const cv::Mat& map2,
                           cv::Mat* dst);

}  // namespace stereoped::stereo
