// Google Benchmark kernels of the contact narrow phase: convex_overlap on
// hexagon pairs, the typical Voronoi cell of the lattice.
#include "dynamics/overlap.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

namespace {

using fragsim::Overlap;

struct Hex {
  double x[6], y[6];
  double cx, cy;
};

// Regular hexagon of circumradius 1 (flat sides left and right), centred at (cx, cy).
Hex hexagon(double cx, double cy) {
  Hex h{};
  for (int k = 0; k < 6; ++k) {
    const double t = std::numbers::pi / 6 + std::numbers::pi / 3 * k;
    h.x[k] = cx + std::cos(t);
    h.y[k] = cy + std::sin(t);
  }
  h.cx = cx;
  h.cy = cy;
  return h;
}

void run(benchmark::State& state, const Hex& a, const Hex& b) {
  Overlap ov;
  for (auto _ : state) {
    // Keep the inputs opaque so the call is not hoisted out of the loop.
    const Hex* pa = &a;
    const Hex* pb = &b;
    benchmark::DoNotOptimize(pa);
    benchmark::DoNotOptimize(pb);
    const bool hit = fragsim::convex_overlap(pa->x, pa->y, 6, pa->cx, pa->cy, pb->x, pb->y, 6,
                                             pb->cx, pb->cy, ov);
    benchmark::DoNotOptimize(hit);
    benchmark::DoNotOptimize(ov);
  }
}

// (a) Neighbours pressed together: centre distance 2% below contact across the
// flat sides, slightly off axis so the chord is not axis-aligned.
void BM_ConvexOverlap_HexOverlapping(benchmark::State& state) {
  const double r3 = std::sqrt(3.0);
  const Hex a = hexagon(0.0, 0.0);
  const Hex b = hexagon(0.98 * r3, 0.03);
  run(state, a, b);
}
BENCHMARK(BM_ConvexOverlap_HexOverlapping);

// (b) Separated by a gap of 5% across the flat sides: rejected by the SAT.
void BM_ConvexOverlap_HexSeparated(benchmark::State& state) {
  const double r3 = std::sqrt(3.0);
  const Hex a = hexagon(0.0, 0.0);
  const Hex b = hexagon(1.05 * r3, 0.03);
  run(state, a, b);
}
BENCHMARK(BM_ConvexOverlap_HexSeparated);

// (c) Honeycomb neighbours sharing an edge bitwise (b's edge 2 -> 3 is a's
// edge 5 -> 0 reversed): the at-rest state of a bonded pair.
void BM_ConvexOverlap_HexSharedEdge(benchmark::State& state) {
  const Hex a = hexagon(0.0, 0.0);
  Hex b = hexagon(std::sqrt(3.0), 0.0);
  b.x[2] = a.x[0];
  b.y[2] = a.y[0];
  b.x[3] = a.x[5];
  b.y[3] = a.y[5];
  run(state, a, b);
}
BENCHMARK(BM_ConvexOverlap_HexSharedEdge);

// (d) Shared edge only up to round-off (both hexagons rotated into place): the
// clip runs to the end and the area test rejects the sliver.
void BM_ConvexOverlap_HexRoundOffTouching(benchmark::State& state) {
  const double phi = 0.7, r3 = std::sqrt(3.0);
  Hex a{}, b{};
  for (int k = 0; k < 6; ++k) {
    const double t = std::numbers::pi / 6 + std::numbers::pi / 3 * k + phi;
    a.x[k] = std::cos(t);
    a.y[k] = std::sin(t);
    b.x[k] = r3 * std::cos(phi) + std::cos(t);
    b.y[k] = r3 * std::sin(phi) + std::sin(t);
  }
  a.cx = a.cy = 0.0;
  b.cx = r3 * std::cos(phi);
  b.cy = r3 * std::sin(phi);
  run(state, a, b);
}
BENCHMARK(BM_ConvexOverlap_HexRoundOffTouching);

}  // namespace
