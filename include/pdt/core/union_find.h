// Union-find over indices whose sets keep their smallest index as the root: region growing
// and the wall pieces' labelling unite runs in raster order, so a set's root is its first
// run, and numbering the roots in order numbers the sets by their first pixel.
#pragma once

#include <algorithm>
#include <vector>

namespace pdt {

// With path halving.
inline int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

inline void unite(std::vector<int>& parent, int a, int b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

}  // namespace pdt
