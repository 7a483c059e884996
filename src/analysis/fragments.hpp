#pragma once
// Fragments: sets of polygons connected by intact beams (MODEL.md section 8).
#include <cstdint>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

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

class World;

struct Fragment {
  std::uint8_t body = 0;        ///< 0 = A, 1 = B
  double mass = 0.0;            ///< (unit: g)
  std::uint32_t polygons = 0;
  double cx = 0.0, cy = 0.0;    ///< centre of mass (unit: cm)
  double vx = 0.0, vy = 0.0;    ///< velocity of the centre of mass (unit: cm/s)
  double kinetic = 0.0;         ///< kinetic energy of its polygons, translation and rotation (unit: erg)
  double spin = 0.0;            ///< rigid angular velocity L / I about the centre of mass (unit: rad/s)
  double K_rot = 0.0;           ///< rigid rotation energy L^2 / (2 I) about the centre of mass (unit: erg)
  /// Translation energy M v^2 / 2 of the centre of mass (unit: erg).
  [[nodiscard]] double K_trans() const { return 0.5 * mass * (vx * vx + vy * vy); }
  /// The rest of its kinetic energy: motion of its polygons relative to its rigid motion,
  /// its internal vibration (unit: erg, >= 0 up to rounding).
  [[nodiscard]] double K_internal() const { return kinetic - K_trans() - K_rot; }
};

/// Fragments of the world's current state, ranked by mass (heaviest first; ties by
/// smallest polygon index), and the rank of the fragment of every polygon.
struct FragmentSet {
  std::vector<Fragment> fragments;
  std::vector<std::int32_t> of_polygon;
};
FragmentSet find_fragments(const World& w);

}  // namespace fragsim
