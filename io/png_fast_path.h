#pragma once
// The PNGs the frame loop reads, decoded faster (issue 17, item 5: decoding a Bahnhof pair was
// the largest cost of a one-thread run): 8-bit RGB, not interlaced, without transparency, as the
// ETH and KITTI colour pairs are. libdeflate inflates the image data (about twice zlib's speed)
// and the rows are unfiltered a pixel at a time in SSE2 lanes; the pixels are libpng's (tests
// compare them). Any other PNG, and any file in which this path finds anything amiss (a critical
// chunk's CRC, the inflated size, a filter type, an unknown critical chunk), is left to libpng,
// which decodes it or says what is wrong, as before. A Bahnhof PNG: 2.75 ms, cv::imdecode 5.44 ms
// (benchmarks/opencv_restated_benchmark.cc, docs/performance.md).

#include <opencv2/core.hpp>
#include <string>

namespace stereoped::io {

// `bytes` (a whole PNG file) into `bgr` (CV_8UC3, BGR) when it is such a PNG of at most
// `max_bytes` decoded bytes; returns false, `bgr` untouched, otherwise.
bool DecodeRgb8Png(const std::string& bytes, double max_bytes, cv::Mat* bgr);

}  // namespace stereoped::io
