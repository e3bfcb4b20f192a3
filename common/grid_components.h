#pragma once
// Connected components of a grid's non-zero cells (8-connectivity), for the ROI extractor's
// occupancy grid: the labels and areas cv::connectedComponentsWithStats(grid, labels, stats,
// centroids, 8, CV_32S) gives, numbered in its order, into buffers kept from call to call.
// OpenCV's call allocates its label tables, statistics and centroids on every call (issue 17: no
// allocation per frame) and labels cell by cell; these grids are mostly empty, and this skips
// empty stretches eight cells at a time and labels runs of occupied cells (it still writes the
// whole label grid).
//
// The order: OpenCV's default 8-connected algorithm (Spaghetti) labels 2x2 blocks of cells in
// raster order of the blocks and keeps the smaller label when two meet, so a component's label
// is the rank of its first block. The four cells of a block touch each other, so no two
// components share a first block, and the order is total.

#include <opencv2/core.hpp>
#include <vector>

namespace stereoped::common {

class GridComponents {
 public:
  // Labels `grid` (CV_8UC1, non-empty) and returns the number of labels, the background 0
  // included, as OpenCV returns it.
  int Label(const cv::Mat& grid);
  // CV_32S, the grid's size, continuous: 0 on the background, 1 .. count - 1 on the components.
  const cv::Mat& labels() const { return labels_; }
  // Cells of component `label` (1 .. count - 1).
  int area(int label) const { return areas_[static_cast<size_t>(label)]; }

 private:
  struct Run {
    int row, begin, end;  // cells [begin, end) of the row
  };
  int Root(int run);

  std::vector<Run> runs_;
  std::vector<int> parent_;       // union-find over runs; a root is its set's smallest run
  std::vector<int> first_block_;  // per root: its first 2x2 block in raster order
  std::vector<int> roots_;
  std::vector<int> label_of_root_;
  std::vector<int> areas_;
  cv::Mat labels_;
};

}  // namespace stereoped::common
