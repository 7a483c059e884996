#pragma once
// Fragments: sets of polygons connected by intact beams (MODEL.md section 8).
#include <cstdint>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#include "fragsim/base/records.hpp"

namespace fragsim {

/// Union-find with path halving and union by size.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];
      a = parent_[a];
    }
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

/// Connected components of n nodes joined by edges; labels are 0..count-1 in order of
/// the smallest node of each component.
struct Components {
  std::vector<std::int32_t> label;
  std::uint32_t count = 0;
};
Components connected_components(std::size_t n, std::span<const std::uint32_t> ei, std::span<const std::uint32_t> ej);

/// The polygons of a state as the fragment search reads them: one entry per polygon in
/// each span, and the intact beams as the pairs (beam_i[b], beam_j[b]).
struct PolygonsView {
  std::span<const double> m, J;          ///< mass (unit: g), moment of inertia (unit: g cm^2)
  std::span<const double> x, y;          ///< centroid (unit: cm)
  std::span<const double> vx, vy, w;     ///< velocity (unit: cm/s), angular velocity (unit: rad/s)
  std::span<const std::uint8_t> body;    ///< 0 = A, 1 = B
  std::span<const std::uint32_t> beam_i, beam_j;
};

/// Fragments of a state, ranked by mass (heaviest first; ties by
/// smallest polygon index), and the rank of the fragment of every polygon.
struct FragmentSet {
  std::vector<Fragment> fragments;
  std::vector<std::int32_t> of_polygon;
};
FragmentSet find_fragments(const PolygonsView& p);

}  // namespace fragsim
