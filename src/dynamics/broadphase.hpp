#pragma once
// O(N) broad phase: a hashed uniform grid rebuilt every step by counting sort.
// Cell side = twice the largest bounding radius, so every pair whose bounding
// circles overlap sits in the same or in adjacent cells. Hashing keeps memory
// fixed however far fragments fly. Allocation-free after construction.
#include <cstdint>
#include <vector>

namespace fragsim {

class BroadPhase {
 public:
  BroadPhase() = default;
  /// n polygons, largest bounding radius r_max (unit: cm).
  void init(std::size_t n, double r_max);

  /// Bins the centroids. Must be called before for_each_candidate.
  void build(const double* x, const double* y, std::size_t n);

  /// Calls f(i, j), i < j, once for every pair in the same or adjacent cells whose
  /// bounding circles overlap.
  template <class F>
  void for_each_candidate(const double* x, const double* y, const double* r, F&& f) const;

 private:
  static std::uint32_t hash(std::int64_t ix, std::int64_t iy, std::uint32_t mask) {
    const auto h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                   static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL;
    return static_cast<std::uint32_t>((h ^ (h >> 29)) & mask);
  }
  double inv_cell_ = 1.0;
  std::uint32_t mask_ = 0;
  std::vector<std::int64_t> cx_, cy_;       // cell of each polygon
  std::vector<std::uint32_t> bucket_of_;    // hash of each polygon's cell
  std::vector<std::uint32_t> start_;        // bucket -> first slot (size buckets + 1)
  std::vector<std::uint32_t> items_;        // polygons sorted by bucket, ascending index within a bucket
};

template <class F>
void BroadPhase::for_each_candidate(const double* x, const double* y, const double* r, F&& f) const {
  const std::size_t n = cx_.size();
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t seen[9];
    int n_seen = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const std::int64_t nx = cx_[i] + dx, ny = cy_[i] + dy;
        const std::uint32_t b = hash(nx, ny, mask_);
        bool dup = false;
        for (int s = 0; s < n_seen; ++s) dup = dup || (seen[s] == b);
        if (dup) continue;  // two neighbouring cells share a bucket: visit it once
        seen[n_seen++] = b;
        for (std::uint32_t s = start_[b]; s < start_[b + 1]; ++s) {
          const std::uint32_t j = items_[s];
          if (j <= i) continue;
          // Hash collisions bring far cells into the bucket; keep true neighbours only.
          if (cx_[j] - cx_[i] > 1 || cx_[i] - cx_[j] > 1 || cy_[j] - cy_[i] > 1 || cy_[i] - cy_[j] > 1) continue;
          const double ddx = x[j] - x[i], ddy = y[j] - y[i], rr = r[i] + r[j];
          if (ddx * ddx + ddy * ddy < rr * rr) f(i, j);
        }
      }
    }
  }
}

}  // namespace fragsim
