// The narrow phase's hints (PairHint): a given first axis and clip edge, the shallow rule
// and a precomputed circumradius give the overlap of the general path up to round-off, on
// random convex pairs from grazing to deep, and on the bonded slivers of a pressed lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "base/random.hpp"
#include "dynamics/overlap.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

struct Poly {
  std::vector<double> x, y;
  double cx = 0.0, cy = 0.0;
};

/// A random convex polygon of n vertices on an ellipse (semi-axes a, b) turned by phi and
/// centred at (cx, cy): counter-clockwise, irregular angles, so that some vertex may lie
/// close behind an edge (a small d_f).
Poly random_convex(Rng& rng, int n, double a, double b, double phi, double cx, double cy) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (auto& v : t) v = rng.uniform(0.0, 2.0 * std::numbers::pi);
  std::sort(t.begin(), t.end());
  Poly p;
  const double c = std::cos(phi), s = std::sin(phi);
  double sx = 0.0, sy = 0.0;
  for (double v : t) {
    const double ux = a * std::cos(v), uy = b * std::sin(v);
    p.x.push_back(cx + c * ux - s * uy);
    p.y.push_back(cy + s * ux + c * uy);
    sx += p.x.back();
    sy += p.y.back();
  }
  // The vertex mean is inside a convex polygon: a valid reference centre for the kernel.
  p.cx = sx / n;
  p.cy = sy / n;
  return p;
}

double twice_area(const Poly& p) {
  double a2 = 0.0;
  const std::size_t n = p.x.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t q = (k + 1) % n;
    a2 += p.x[k] * p.y[q] - p.x[q] * p.y[k];
  }
  return a2;
}

bool degenerate(const Poly& p) {
  // Vertices drawn too close together make round-off-sized edges; skip those draws.
  const std::size_t n = p.x.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t q = (k + 1) % n;
    if (std::hypot(p.x[q] - p.x[k], p.y[q] - p.y[k]) < 1e-3) return true;
  }
  return twice_area(p) < 1e-2;
}

TEST(PairHints, RandomConvexPairsGiveTheGeneralOverlap) {
  Rng rng(7, Stream::test_velocities);
  int compared = 0, shallow_taken = 0, shallow_refused = 0, overlapping = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const int ni = 3 + static_cast<int>(rng.uniform(0.0, 6.0));
    const int nj = 3 + static_cast<int>(rng.uniform(0.0, 6.0));
    const Poly i = random_convex(rng, ni, 1.0, rng.uniform(0.3, 1.0), rng.uniform(0.0, 7.0), 0.0, 0.0);
    // j at a random direction and a distance from deep overlap to just touching.
    const double dir = rng.uniform(0.0, 2.0 * std::numbers::pi), d = rng.uniform(0.2, 2.0);
    const Poly j = random_convex(rng, nj, 1.0, rng.uniform(0.3, 1.0), rng.uniform(0.0, 7.0), d * std::cos(dir),
                                 d * std::sin(dir));
    if (degenerate(i) || degenerate(j)) continue;
    std::vector<double> shallow(static_cast<std::size_t>(nj));
    shallow_table(j.x.data(), j.y.data(), nj, shallow.data());
    double ri2 = 0.0;
    for (int m = 0; m < ni; ++m) ri2 = std::max(ri2, std::pow(i.x[m] - i.cx, 2) + std::pow(i.y[m] - i.cy, 2));
    Overlap want, got;
    const bool w = convex_overlap(i.x.data(), i.y.data(), ni, i.cx, i.cy, j.x.data(), j.y.data(), nj, j.cx, j.cy, want);
    // Any edge is a valid first axis and clip start: draw them at random too.
    PairHint h;
    h.edge_i = trial % 3 == 0 ? static_cast<int>(rng.uniform(0.0, ni - 1e-9)) : -1;
    h.edge_j = trial % 3 == 0 ? static_cast<int>(rng.uniform(0.0, nj - 1e-9)) : -1;
    h.shallow_j = shallow.data();
    h.ri2 = ri2 * (1.0 + 1e-12);
    const bool g = convex_overlap(i.x.data(), i.y.data(), ni, i.cx, i.cy, j.x.data(), j.y.data(), nj, j.cx, j.cy, got, h);
    const double scale = std::min(twice_area(i), twice_area(j));
    ++compared;
    if (w != g) {
      // Only a round-off sliver may be seen by one path and not the other.
      EXPECT_LT(std::max(want.area, got.area), 1e-10 * scale) << "trial " << trial;
      continue;
    }
    if (!w) continue;
    ++overlapping;
    EXPECT_NEAR(got.area, want.area, 1e-11 * scale) << "trial " << trial;
    EXPECT_NEAR(got.gx, want.gx, 1e-10) << "trial " << trial;
    EXPECT_NEAR(got.gy, want.gy, 1e-10) << "trial " << trial;
    EXPECT_NEAR(got.gq, want.gq, 1e-10) << "trial " << trial;
    EXPECT_NEAR(got.cx, want.cx, 1e-9) << "trial " << trial;
    EXPECT_NEAR(got.cy, want.cy, 1e-9) << "trial " << trial;
    if (want.area > 1e-8 * scale) {
      EXPECT_EQ(got.crossings, want.crossings) << "trial " << trial;
    }
    // Whether the shallow rule applied: the deepest vertex of i behind j's first clip edge
    // against half the least depth of j's other vertices (the kernel's own test).
    const int f = h.edge_j >= 0 ? h.edge_j : -1;
    if (f >= 0) {
      const int a = (f == 0 ? nj : f) - 1;
      const double ex = j.x[f] - j.x[a], ey = j.y[f] - j.y[a];
      double hi = -1e300;
      for (int m = 0; m < ni; ++m) hi = std::max(hi, ex * (i.y[m] - j.y[a]) - ey * (i.x[m] - j.x[a]));
      (hi < shallow[f] ? shallow_taken : shallow_refused) += 1;
    }
  }
  EXPECT_GT(compared, 30000);
  EXPECT_GT(overlapping, 10000);
  // Both sides of the rule were exercised with many vertices (more than three lines to skip).
  EXPECT_GT(shallow_taken, 200);
  EXPECT_GT(shallow_refused, 200);
}

TEST(PairHints, ShallowTableIsHalfTheLeastDepthBehindEachEdge) {
  // A unit square: behind each edge the other two vertices lie at depth 1, |e| = 1.
  const double x[] = {0.0, 1.0, 1.0, 0.0}, y[] = {0.0, 0.0, 1.0, 1.0};
  double s[4];
  shallow_table(x, y, 4, s);
  for (double v : s) EXPECT_DOUBLE_EQ(v, 0.5);
  // A convex quadrilateral (0,0) (1,0.1) (1,2) (0,1). Edge t runs from vertex t - 1 to t.
  // Edge 0, (0,1) -> (0,0), e = (0,-1): vertices 1 and 2 at cross = x = 1. Edge 1, e = (1,0.1):
  // vertex 3 at 1 * 1 - 0.1 * 0 = 1, vertex 2 at 1.9. Edge 2, e = (0,1.9): both others at
  // 1.9. Edge 3, e = (-1,-1): vertex 0 at 2 - 1 = 1, vertex 1 at 1.9.
  const double kx[] = {0.0, 1.0, 1.0, 0.0}, ky[] = {0.0, 0.1, 2.0, 1.0};
  double k[4];
  shallow_table(kx, ky, 4, k);
  EXPECT_DOUBLE_EQ(k[0], 0.5);
  EXPECT_DOUBLE_EQ(k[1], 0.5);
  EXPECT_DOUBLE_EQ(k[2], 0.95);
  EXPECT_DOUBLE_EQ(k[3], 0.5);
}

TEST(PairHints, PressedLatticeForcesEqualTheGeneralPath) {
  // Two R = 5 cm discs pressed together and shaken: hundreds of bonded slivers and some
  // deeper contacts. The forces with hints and without agree to round-off, on the same pairs.
  static const BodyGeometry disc = make_disc(LatticeDef{}, 5.0, 3, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const MaterialDef m = scenes::unbreakable();
  const BodyPlacement p[] = {{&disc, {-5.0, 0.0}, {300.0, 0.0}}, {&disc, {5.05, 0.0}, {-300.0, 0.0}}};
  World a(p, m);
  a.set_dt(0.3 * a.dt_estimate());
  scenes::randomise_velocities(a, 200.0, 200.0, 3);
  a.compute_forces();
  for (int s = 0; s < 1500; ++s) a.step();
  World b = a;
  b.pair_hints = false;
  a.compute_forces();
  b.compute_forces();
  ASSERT_GT(a.contacts.size(), 150u);
  EXPECT_EQ(a.contacts, b.contacts);
  double fmax = 0.0, tmax = 0.0;
  for (std::size_t k = 0; k < a.poly.size(); ++k) {
    fmax = std::max({fmax, std::fabs(b.poly.fx[k]), std::fabs(b.poly.fy[k])});
    tmax = std::max(tmax, std::fabs(b.poly.tq[k]));
  }
  ASSERT_GT(fmax, 0.0);
  for (std::size_t k = 0; k < a.poly.size(); ++k) {
    EXPECT_NEAR(a.poly.fx[k], b.poly.fx[k], 1e-9 * fmax) << k;
    EXPECT_NEAR(a.poly.fy[k], b.poly.fy[k], 1e-9 * fmax) << k;
    EXPECT_NEAR(a.poly.tq[k], b.poly.tq[k], 1e-9 * tmax) << k;
  }
  EXPECT_NEAR(a.U_contacts, b.U_contacts, 1e-9 * b.U_contacts);
  EXPECT_GT(b.U_contacts, 0.0);
}

}  // namespace
}  // namespace fragsim
