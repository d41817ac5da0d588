#pragma once
/// \file
/// Disjoint sets over 0 ... n-1 with path halving (the sector overlay's
/// faces, the roadmap's components). unite(a, b) hangs a's root under b's,
/// so that the result of a sequence of unions is deterministic.

#include <cstddef>
#include <numeric>
#include <vector>

namespace sectornav {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }
  bool same(std::size_t a, std::size_t b) { return find(a) == find(b); }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace sectornav
