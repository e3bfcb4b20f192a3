#pragma once
// Indices grouped by a key, without a vector per group: the ROI extractor groups object points
// by connected component, the person proposals by ROI.

#include <vector>

namespace stereoped::detector {

// After Build(key, groups): members[offsets[g], offsets[g + 1]) are the indices i with
// key[i] == g, in increasing order (a counting sort). A key outside [0, groups) is in no group.
// The vectors are reused by the next Build: no allocation once they have grown.
struct IndexGroups {
  std::vector<int> offsets, members, next;

  void Build(const std::vector<int>& key, int groups);
  int begin(int group) const { return offsets[group]; }
  int end(int group) const { return offsets[group + 1]; }
};

}  // namespace stereoped::detector
