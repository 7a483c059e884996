// The constants a World derives from its geometry and material (MODEL.md sections 1, 2), on
// scenes where no length, thickness or density is 1: L0 = 0.7 cm, w = 0.5 cm, h = 0.3 cm,
// rho = 2.5 g/cm^3, lattice a = 0.5 cm. A dropped h, rho or 1/L0 in a mass, S, I or k_a, or
// a width where a length belongs, changes every value checked here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "base/random.hpp"
#include "dynamics/world.hpp"
#include "geometry/geometry.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

constexpr double kRel = 1e-12;

TEST(Scales, MassAndInertiaOfRectangularCells) {
  // Cells 0.7 cm x 0.5 cm. By hand: A = 0.35 cm^2, m = rho h A = 2.5 * 0.3 * 0.35 = 0.2625 g;
  // polar second moment of a rectangle about its centroid A (dx^2 + dy^2) / 12
  // = 0.35 * 0.74 / 12 = 0.021583333 cm^4, J = rho h I_p = 0.75 * 0.021583333 = 0.0161875 g cm^2.
  const BodyGeometry row = scenes::rect_row(3, 0.7, 0.5);
  const BodyPlacement p[] = {{&row, {1.5, -2.0}, {3.0, 4.0}}};
  const World w(p, scenes::scaled_material());
  ASSERT_EQ(w.poly.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(w.poly.m[k], 0.2625, kRel * 0.2625) << k;
    EXPECT_NEAR(w.poly.J[k], 0.0161875, kRel * 0.0161875) << k;
    // Centroids of the placed cells: (1.5 + 0.35 + 0.7 k, -2 + 0.25).
    EXPECT_NEAR(w.poly.x[k], 1.85 + 0.7 * static_cast<double>(k), 1e-14) << k;
    EXPECT_NEAR(w.poly.y[k], -1.75, 1e-14) << k;
  }
  EXPECT_NEAR(w.mass_per_body[0], 3 * 0.2625, kRel);
  // Kinetic energy of the drift: M v^2 / 2 = 0.7875 * 25 / 2 = 9.84375 erg.
  EXPECT_NEAR(w.kinetic_energy(), 9.84375, kRel * 9.84375);
}

TEST(Scales, BeamConstantsOfAWorldBuiltFromGeometry) {
  // Beams of rect_row(3, 0.7, 0.5): L0 = 0.7 cm, w = 0.5 cm, h = 0.3 cm, Y_b = 6e9, nu_b = 0.2.
  // By hand: S = w h = 0.15 cm^2, I = h w^3 / 12 = 0.3 * 0.125 / 12 = 0.003125 cm^4,
  // k_a = Y_b S / L0 = 9e8 / 0.7 = 1.2857142857e9 dyn/cm,
  // G_b = Y_b / 2.4 = 2.5e9, Phi = 12 Y_b I / (G_b S L0^2) = 12 * 2.4 * 0.003125 / (0.15 * 0.49)
  //     = 0.09 / 0.0735 = 60 / 49,
  // k_s = 6 Y_b I / (L0 (1 + Phi)) = 1.125e8 / (0.7 * 109 / 49) = 7.2247706e7 dyn cm,
  // k_q = 2 Y_b I / L0 = 3.75e7 / 0.7 = 5.3571429e7 dyn cm.
  const BodyGeometry row = scenes::rect_row(3, 0.7, 0.5);
  const BodyPlacement p[] = {{&row, {-4.0, 2.0}, {0.0, 0.0}}};
  const double k_a = 9e8 / 0.7, k_s = 1.125e8 / (0.7 * 109.0 / 49.0), k_q = 3.75e7 / 0.7;
  for (const bool eb : {false, true}) {
    MaterialDef m = scenes::scaled_material();
    m.euler_bernoulli = eb;
    const World w(p, m);
    ASSERT_EQ(w.beams.size(), 2u);
    for (std::size_t b = 0; b < 2; ++b) {
      EXPECT_NEAR(w.beams.L0[b], 0.7, 1e-14) << b;
      EXPECT_NEAR(w.beams.alpha0[b], 0.0, 1e-15) << b;
      EXPECT_NEAR(w.beams.k_a[b], k_a, kRel * k_a) << b;
      // Euler-Bernoulli (Phi = 0): k_s = 6 Y_b I / L0 = 1.125e8 / 0.7.
      const double ks = eb ? 1.125e8 / 0.7 : k_s;
      EXPECT_NEAR(w.beams.k_s[b], ks, kRel * ks) << b;
      EXPECT_NEAR(w.beams.k_q[b], k_q, kRel * k_q) << b;
    }
  }
}

TEST(Scales, StretchedBeamForceAndEnergyInAWorld) {
  // The right cell of a pair pulled by 0.007 cm (eps = 1 %, below t_eps): the beam's
  // tension N = k_a (L - L0) = 1.2857142857e9 * 0.007 = 9e6 dyn pulls it back, and
  // U_beams = k_a (0.007)^2 / 2 = 31500 erg.
  const BodyGeometry row = scenes::rect_row(2, 0.7, 0.5);
  const BodyPlacement p[] = {{&row, {0.0, 0.0}, {0.0, 0.0}}};
  World w(p, scenes::scaled_material());
  w.poly.x[1] += 0.007;
  w.compute_forces();
  ASSERT_TRUE(w.breaks.empty());
  EXPECT_NEAR(w.poly.fx[1], -9e6, 1e-9 * 9e6);
  EXPECT_NEAR(w.poly.fx[0], 9e6, 1e-9 * 9e6);
  EXPECT_NEAR(w.U_beams, 31500.0, 1e-9 * 31500.0);
  // The shared edge now gapes open: no contact.
  EXPECT_EQ(w.U_contacts, 0.0);
}

/// Polar second moment of area of a polygon about its centroid, by triangles from the
/// centroid (independent of polygon_mass's shoelace sums): a triangle (c, p, q) contributes
/// A_t (|p'|^2 + |q'|^2 + p'.q') / 6 with p' = p - c, q' = q - c.
double polar_moment(const std::vector<Vec2>& v, Vec2 c) {
  double I = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Vec2 p = v[k] - c, q = v[(k + 1) % v.size()] - c;
    const double At = 0.5 * cross(p, q);
    I += At * (dot(p, p) + dot(q, q) + dot(p, q)) / 6.0;
  }
  return I;
}

double shoelace_area(const std::vector<Vec2>& v) {
  double a2 = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) a2 += cross(v[k], v[(k + 1) % v.size()]);
  return 0.5 * a2;
}

TEST(Scales, BeamsOnTheVoronoiEdgesOfARealBody) {
  // A disc of R = 3 cm on a lattice of a = 0.5 cm (xi = 1): for every beam, L0 is the
  // distance between the two cells' centroids (not their sites), S = w h and I = h w^3 / 12
  // with w the length of the shared Voronoi edge (both cells hold its end points), and the
  // masses are rho h A_i and rho h I_i (areas and moments recomputed here).
  LatticeDef lat;
  lat.a = 0.5;
  const BodyGeometry g = make_disc(lat, 3.0, 5, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const MaterialDef m = scenes::scaled_material();
  const BodyPlacement p[] = {{&g, {7.0, -3.0}, {0.0, 0.0}}};
  const World w(p, m);
  ASSERT_GT(g.edges.size(), 50u);
  ASSERT_EQ(w.beams.size(), g.edges.size());
  const double Y = m.Y_b, G = Y / (2.0 * 1.2), h = 0.3;
  auto holds = [](const std::vector<Vec2>& verts, Vec2 x) {
    for (const Vec2 v : verts)
      if (norm(v - x) < 1e-12) return true;
    return false;
  };
  for (std::size_t b = 0; b < w.beams.size(); ++b) {
    const CellEdge& e = g.edges[w.beams.id[b]];
    ASSERT_EQ(w.beams.i[b], e.i);
    ASSERT_EQ(w.beams.j[b], e.j);
    const Cell& ci = g.cells[e.i];
    const Cell& cj = g.cells[e.j];
    // The shared Voronoi edge: its end points are vertices of both cells, w = |q - p|.
    EXPECT_TRUE(holds(ci.verts, e.p) && holds(ci.verts, e.q) && holds(cj.verts, e.p) && holds(cj.verts, e.q)) << b;
    const double wl = norm(e.q - e.p);
    EXPECT_NEAR(e.w, wl, 1e-14) << b;
    const Vec2 d = cj.centroid - ci.centroid;
    const double L0 = norm(d);
    EXPECT_NEAR(w.beams.L0[b], L0, kRel * L0) << b;
    EXPECT_NEAR(w.beams.alpha0[b], std::atan2(d.y, d.x), 1e-12) << b;
    const double S = wl * h, I = h * wl * wl * wl / 12.0;
    const double Phi = 12.0 * Y * I / (G * S * L0 * L0);
    EXPECT_NEAR(w.beams.k_a[b], Y * S / L0, kRel * Y * S / L0) << b;
    EXPECT_NEAR(w.beams.k_s[b], 6.0 * Y * I / (L0 * (1.0 + Phi)), kRel * 6.0 * Y * I / L0) << b;
    EXPECT_NEAR(w.beams.k_q[b], 2.0 * Y * I / L0, kRel * 2.0 * Y * I / L0) << b;
  }
  double M = 0.0;
  for (std::size_t k = 0; k < g.cells.size(); ++k) {
    const Cell& c = g.cells[k];
    const double A = shoelace_area(c.verts);
    const double mk = 2.5 * 0.3 * A, Jk = 2.5 * 0.3 * polar_moment(c.verts, c.centroid);
    EXPECT_NEAR(w.poly.m[k], mk, kRel * mk) << k;
    EXPECT_NEAR(w.poly.J[k], Jk, 1e-10 * Jk) << k;
    M += mk;
  }
  EXPECT_NEAR(w.mass_per_body[0], M, kRel * M);
}

}  // namespace
}  // namespace fragsim
