#pragma once
// SGBM's speckle filter (cv::filterSpeckles), restated over pixel runs (issue 17): OpenCV's
// flood fill visits each pixel's four neighbours one by one and cost 0.65 ms of the matcher's
// 9.8 on the Bahnhof pair at half scale; the same pixels come out.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace stereoped::stereo {

// Buffers reused from call to call (one per thread).
struct SpeckleScratch {
  struct Run {
    int row, begin, end;  // pixels [begin, end) of one row, connected along it
  };
  std::vector<Run> runs;
  std::vector<int> parent, size;  // union-find over the runs, and each region's pixels
  // Bits per column (64 to a word) of the current row: valid, joined to the left neighbour, to
  // the upper one; and the previous row's valid.
  std::vector<uint64_t> valid, valid_above, joins_left, joins_up;
};

// `disparity` (CV_16SC1) with every speckle set to `new_value`. A pixel other than new_value
// belongs to the 4-connected region of pixels other than new_value whose neighbours differ by at
// most max_diff; a region of at most max_size pixels is a speckle. Equal, pixel for pixel, to
// cv::filterSpeckles(disparity, new_value, max_size, max_diff, buffer), whose flood fill finds
// the same regions whatever order it visits them in (ctest -R stereo/speckle_filter), for any
// map and any values: differences are taken in int, a new_value no short holds makes every pixel
// valid, and a speckle is set to new_value cast to short, as OpenCV does.
void FilterSpeckles(int new_value, int max_size, int max_diff, cv::Mat* disparity,
                    SpeckleScratch* scratch);

}  // namespace stereoped::stereo
