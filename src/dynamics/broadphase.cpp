#include "dynamics/broadphase.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace fragsim {

void BroadPhase::init(std::size_t n, double r_max) {
  inv_cell_ = 1.0 / (2.0 * r_max);
  const std::size_t buckets = std::bit_ceil(std::max<std::size_t>(2 * n, 64));
  mask_ = static_cast<std::uint32_t>(buckets - 1);
  cx_.assign(n, 0);
  cy_.assign(n, 0);
  bucket_of_.assign(n, 0);
  start_.assign(buckets + 1, 0);
  items_.assign(n, 0);
}

void BroadPhase::build(const double* x, const double* y, std::size_t n) {
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t k = 0; k < n; ++k) {
    cx_[k] = static_cast<std::int64_t>(std::floor(x[k] * inv_cell_));
    cy_[k] = static_cast<std::int64_t>(std::floor(y[k] * inv_cell_));
    bucket_of_[k] = hash(cx_[k], cy_[k], mask_);
    ++start_[bucket_of_[k] + 1];
  }
  for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  // Counting sort in place: start_[b + 1] is the end of bucket b; filling each bucket
  // from its end (polygons in descending order) moves it down to the bucket's begin and
  // leaves every bucket sorted by ascending polygon index.
  for (std::size_t k = n; k-- > 0;) {
    const std::uint32_t b = bucket_of_[k];
    items_[--start_[b + 1]] = static_cast<std::uint32_t>(k);
  }
  // Now start_[b + 1] holds the begin of bucket b: shift down by one.
  for (std::size_t b = 0; b + 1 < start_.size(); ++b) start_[b] = start_[b + 1];
  start_.back() = static_cast<std::uint32_t>(n);
}

}  // namespace fragsim
