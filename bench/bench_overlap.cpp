// Google Benchmark kernels of the contact narrow phase: convex_overlap on
// hexagon pairs, the typical Voronoi cell of the lattice.
#include "dynamics/overlap.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <vector>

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

// (e) A stream of 1024 different pairs, as in a step of the simulation: jittered
// hexagons at random orientations, centre distance 95% to 100% of the
// flat-to-flat contact distance (almost all overlap). Unlike the fixed pairs
// above, the branch predictor cannot learn one path; time is per pair.
struct PairSet {
  std::vector<Hex> a, b;
};

Hex jittered_hexagon(double cx, double cy, double phi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> jit(-0.1, 0.1);
  Hex h{};
  double a2 = 0.0, sx = 0.0, sy = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double t = phi + std::numbers::pi / 3 * k + jit(rng);
    h.x[k] = cx + std::cos(t);
    h.y[k] = cy + std::sin(t);
  }
  for (int k = 0; k < 6; ++k) {
    const int l = (k + 1) % 6;
    const double c = h.x[k] * h.y[l] - h.x[l] * h.y[k];
    a2 += c;
    sx += c * (h.x[k] + h.x[l]);
    sy += c * (h.y[k] + h.y[l]);
  }
  h.cx = sx / (3.0 * a2);
  h.cy = sy / (3.0 * a2);
  return h;
}

PairSet random_pairs(double dist_lo, double dist_hi) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PairSet p;
  for (int k = 0; k < 1024; ++k) {
    const double phi = 2.0 * std::numbers::pi * u(rng), dir = 2.0 * std::numbers::pi * u(rng);
    const double dist = std::sqrt(3.0) * (dist_lo + (dist_hi - dist_lo) * u(rng));
    p.a.push_back(jittered_hexagon(10.0, 20.0, phi, rng));
    p.b.push_back(jittered_hexagon(10.0 + dist * std::cos(dir), 20.0 + dist * std::sin(dir),
                                   phi + 0.3 * u(rng), rng));
  }
  return p;
}

void run_set(benchmark::State& state, const PairSet& p) {
  Overlap ov;
  std::size_t hits = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < p.a.size(); ++k) {
      const Hex& a = p.a[k];
      const Hex& b = p.b[k];
      hits += fragsim::convex_overlap(a.x, a.y, 6, a.cx, a.cy, b.x, b.y, 6, b.cx, b.cy, ov);
      benchmark::DoNotOptimize(ov);
    }
  }
  const double pairs = static_cast<double>(state.iterations()) * static_cast<double>(p.a.size());
  state.counters["overlapping"] = static_cast<double>(hits) / pairs;
  state.counters["per_pair"] =
      benchmark::Counter(pairs, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ConvexOverlap_HexRandomNearContact(benchmark::State& state) {
  static const PairSet p = random_pairs(0.95, 1.0);
  run_set(state, p);
}
BENCHMARK(BM_ConvexOverlap_HexRandomNearContact);

// (f) Candidate pairs of a broad phase: centre distance 90% to 120% of contact,
// about half of them separated.
void BM_ConvexOverlap_HexRandomCandidates(benchmark::State& state) {
  static const PairSet p = random_pairs(0.9, 1.2);
  run_set(state, p);
}
BENCHMARK(BM_ConvexOverlap_HexRandomCandidates);

}  // namespace
