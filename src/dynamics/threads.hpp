#pragma once
// How many threads one run's step uses when the configuration leaves it to fragsim
// (run.threads = 0).

#include <cstddef>

namespace fragsim {

/// Polygons each thread must have before a further thread pays: below this the fork and join
/// of the step's parallel loops (eight per step) cost more than the work they share. Measured
/// with bench/fixed_run.sh on 2 cores (BENCHMARKS.md, 2026-12-22): 155 polygons run 13 %
/// slower on 2 threads, 632 polygons 13 % faster, 1417 polygons 37 % faster.
inline constexpr std::size_t kPolygonsPerThread = 500;

/// Cores this process may run on (its CPU affinity, as OpenMP reads it; >= 1).
[[nodiscard]] int available_cores();

/// The threads for `run.threads = 0`: OMP_NUM_THREADS when it is set to a positive integer,
/// else every available core; then no more than one per kPolygonsPerThread polygons, and at
/// least 1. Results are the same bit for bit for any count, so this changes only the speed.
[[nodiscard]] int automatic_threads(std::size_t polygons);

/// `requested` > 0 as given; 0 as automatic_threads(polygons).
[[nodiscard]] int resolve_threads(int requested, std::size_t polygons);

}  // namespace fragsim
