// ringpatch/core/disjoint_sets.hpp — union-find over the indices 0..n-1: the groups of touching
// members of a body, and the movers that share a body in the collision drift.
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

namespace ringpatch {

// Path halving, and the smaller root kept on a union, so a group's root is its lowest index
// whatever order the unions come in.
template <class Index>
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), Index{0});
  }
  Index find(Index k) {
    while (parent_[k] != k) k = parent_[k] = parent_[parent_[k]];
    return k;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent_[b] = a;
    else if (b < a)
      parent_[a] = b;
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace ringpatch
