#include "common/grid_components.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "common/grid_filters.h"

namespace stereoped::common {
namespace {

// The first column at or after c whose cell is (non-zero if `set`, else zero), or cols; eight
// cells at a time across empty stretches.
int NextCell(const uchar* row, int c, int cols, bool set) {
  if (!set) {
    while (c < cols && row[c] != 0) ++c;
    return c;
  }
  while (c < cols && (c & 7) != 0 && row[c] == 0) ++c;
  for (; c + 8 <= cols; c += 8) {
    std::uint64_t word;
    std::memcpy(&word, row + c, sizeof word);
    if (word != 0) break;
  }
  while (c < cols && row[c] == 0) ++c;
  return c;
}

}  // namespace

int GridComponents::Root(int run) {
  while (parent_[run] != run) {
    parent_[run] = parent_[parent_[run]];  // path halving
    run = parent_[run];
  }
  return run;
}

int GridComponents::Label(const cv::Mat& grid) {
  if (grid.type() != CV_8UC1 || grid.empty()) {
    throw std::invalid_argument("GridComponents: expected a non-empty CV_8UC1 grid, got " +
                                cv::typeToString(grid.type()));
  }
  const int rows = grid.rows, cols = grid.cols;
  // Runs of non-zero cells, row by row; runs of consecutive rows that touch (8-connectivity:
  // their column ranges overlap once widened by one cell) are joined.
  runs_.clear();
  parent_.clear();
  int previous_row_begin = 0, previous_row_end = 0;
  for (int r = 0; r < rows; ++r) {
    const uchar* cells = grid.ptr<uchar>(r);
    const int row_begin = static_cast<int>(runs_.size());
    int above = previous_row_begin;
    for (int c = NextCell(cells, 0, cols, true); c < cols; c = NextCell(cells, c, cols, true)) {
      const int end = NextCell(cells, c, cols, false);
      const int id = static_cast<int>(runs_.size());
      runs_.push_back({r, c, end});
      parent_.push_back(id);
      // Runs above that end left of c - 1 touch no later run of this row either.
      while (above < previous_row_end && runs_[above].end < c) ++above;
      for (int j = above; j < previous_row_end && runs_[j].begin <= end; ++j) {
        const int a = Root(j), b = Root(id);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
      }
      c = end;
    }
    previous_row_begin = row_begin;
    previous_row_end = static_cast<int>(runs_.size());
  }
  // Each component's first block and area, on its root; then the roots ranked by first block.
  const int n_runs = static_cast<int>(runs_.size());
  const int blocks_per_row = (cols + 1) / 2;
  first_block_.assign(runs_.size(), 0);
  areas_.assign(runs_.size() + 1, 0);
  roots_.clear();
  for (int i = 0; i < n_runs; ++i) {
    const Run& run = runs_[i];
    const int block = (run.row / 2) * blocks_per_row + run.begin / 2;
    const int root = Root(i);
    if (root == i) {
      roots_.push_back(i);
      first_block_[i] = block;
    } else {
      first_block_[root] = std::min(first_block_[root], block);
    }
  }
  std::sort(roots_.begin(), roots_.end(),
            [this](int a, int b) { return first_block_[a] < first_block_[b]; });
  label_of_root_.assign(runs_.size(), 0);
  for (size_t k = 0; k < roots_.size(); ++k) label_of_root_[roots_[k]] = static_cast<int>(k) + 1;
  labels_.create(rows, cols, CV_32SC1);
  Fill<int>(&labels_, 0);
  for (int i = 0; i < n_runs; ++i) {
    const Run& run = runs_[i];
    const int label = label_of_root_[Root(i)];
    int* row = labels_.ptr<int>(run.row);
    std::fill(row + run.begin, row + run.end, label);
    areas_[label] += run.end - run.begin;
  }
  return static_cast<int>(roots_.size()) + 1;
}

}  // namespace stereoped::common
