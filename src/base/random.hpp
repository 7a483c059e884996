#pragma once
// Every random stream of fragsim is named here. A stream is keyed by
// (run seed, stream id, index), so any run can be reproduced exactly and no two
// parts of a run share draws. Uniform doubles are made from the raw 64-bit
// output by hand, so they are the same with every standard library.
#include <cstdint>

namespace fragsim {

enum class Stream : std::uint64_t {
  lattice_body_A = 1,      ///< sites of disc A (or of a single test body)
  lattice_body_B = 2,      ///< sites of disc B
  test_velocities = 100,   ///< random velocities of test scenes
};

/// SplitMix64 finaliser: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Small, fast, reproducible generator (SplitMix64 sequence).
class Rng {
 public:
  Rng(std::uint64_t seed, Stream stream, std::uint64_t index = 0)
      : state_(mix64(mix64(seed) ^ mix64(static_cast<std::uint64_t>(stream) * 0x632be59bd9b4e019ULL + index))) {}
  std::uint64_t next_u64() {
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

}  // namespace fragsim
