// The rigid, frictionless wall (World::add_wall, World::wall_pass) and unbreakable bodies
// (BodyPlacement::breakable). The wall's potential is U = Y_p h A^2 / (2 L_c l_0) of the area
// A of a polygon inside the half-plane, with 1/L_c = 1/r_k: its force and torque must be minus
// the gradient of U (checked against central differences of an independently clipped area),
// the ledger must stay closed through gentle and violent impacts, the momentum along the wall
// must be kept (no friction), and the polygons' momentum plus wall_impulse must be conserved.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "base/random.hpp"
#include "dynamics/overlap.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------
// The law alone: wall_overlap + wall_contact against central differences.

/// A rigid convex polygon: vertices relative to its centroid, and its pose.
struct Rigid {
  std::vector<double> lx, ly;  // counter-clockwise, centroid at the origin
  double x = 0.0, y = 0.0, phi = 0.0;

  void world(std::vector<double>& wx, std::vector<double>& wy) const {
    wx.resize(lx.size());
    wy.resize(ly.size());
    const double c = std::cos(phi), s = std::sin(phi);
    for (std::size_t k = 0; k < lx.size(); ++k) {
      wx[k] = x + c * lx[k] - s * ly[k];
      wy[k] = y + s * lx[k] + c * ly[k];
    }
  }
};

Rigid make_rigid(const std::vector<double>& x, const std::vector<double>& y) {
  const PolygonMass pm = polygon_mass([&] {
    std::vector<Vec2> v;
    for (std::size_t k = 0; k < x.size(); ++k) v.push_back({x[k], y[k]});
    return v;
  }());
  Rigid r;
  for (std::size_t k = 0; k < x.size(); ++k) {
    r.lx.push_back(x[k] - pm.centroid.x);
    r.ly.push_back(y[k] - pm.centroid.y);
  }
  return r;
}

Rigid regular(int n, double radius, double phase = 0.0) {
  std::vector<double> x, y;
  for (int k = 0; k < n; ++k) {
    const double t = phase + 2.0 * kPi * k / n;
    x.push_back(radius * std::cos(t));
    y.push_back(radius * std::sin(t));
  }
  return make_rigid(x, y);
}

Rigid random_convex(std::mt19937_64& rng, int n, double a, double b) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi);
  std::vector<double> t(static_cast<std::size_t>(n));
  for (auto& v : t) v = ang(rng);
  std::sort(t.begin(), t.end());
  std::vector<double> x, y;
  for (double v : t) {
    x.push_back(a * std::cos(v));
    y.push_back(b * std::sin(v));
  }
  return make_rigid(x, y);
}

struct TestWall {
  double qx = 0.0, qy = 0.0, nx = 0.0, ny = 1.0;
};

/// Area of the polygon inside the wall, by a plain Sutherland-Hodgman clip into vectors and
/// the shoelace formula: independent of wall_overlap.
double clipped_area(const Rigid& r, const TestWall& w) {
  std::vector<double> x, y;
  r.world(x, y);
  std::vector<Vec2> out;
  const std::size_t n = x.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t l = (k + 1) % n;
    const Vec2 a{x[k], y[k]}, b{x[l], y[l]};
    const double sa = w.nx * (a.x - w.qx) + w.ny * (a.y - w.qy);
    const double sb = w.nx * (b.x - w.qx) + w.ny * (b.y - w.qy);
    if (sa < 0.0) out.push_back(a);
    if ((sa < 0.0) != (sb < 0.0)) out.push_back(a + (sa / (sa - sb)) * (b - a));
  }
  double a2 = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) a2 += cross(out[k], out[(k + 1) % out.size()]);
  return 0.5 * a2;
}

constexpr double kYh = 5.9e9;    // Y_p h (dyn/cm)
constexpr double kInvLc = 1.7;   // 1 / L_c (1/cm)
constexpr double kInvL = 1.3;    // 1 / l_0 (1/cm)

double wall_energy(const Rigid& r, const TestWall& w) {
  const double A = clipped_area(r, w);
  return 0.5 * kYh * kInvLc * kInvL * A * A;
}

struct LawEval {
  bool touching = false;
  WallOverlap o;
  WallForce f;
};

LawEval evaluate(const Rigid& r, const TestWall& w) {
  std::vector<double> x, y;
  r.world(x, y);
  LawEval e;
  e.touching = wall_overlap(x.data(), y.data(), static_cast<int>(x.size()), r.x, r.y, w.qx, w.qy, w.nx, w.ny, e.o);
  if (e.touching) e.f = wall_contact(e.o, r.x, r.y, w.nx, w.ny, kYh, kInvLc, kInvL);
  return e;
}

/// Largest difference between (F_x, F_y, T) of the law and -grad U by central differences,
/// over the largest of them (torque compared per cm, the polygons being about 1 cm).
double gradient_mismatch(Rigid r, const TestWall& w, double step, double* chord = nullptr) {
  const LawEval e = evaluate(r, w);
  EXPECT_TRUE(e.touching);
  EXPECT_FALSE(e.o.contained);
  EXPECT_NEAR(e.o.area, clipped_area(r, w), 1e-13);
  EXPECT_NEAR(e.f.energy, wall_energy(r, w), 1e-12 * (1.0 + e.f.energy));
  if (chord) *chord = e.o.chord;
  const std::array<double, 3> law{e.f.fx, e.f.fy, e.f.tq};
  std::array<double*, 3> coord{&r.x, &r.y, &r.phi};
  double scale = 0.0, worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double keep = *coord[c];
    *coord[c] = keep + step;
    const double up = wall_energy(r, w);
    *coord[c] = keep - step;
    const double down = wall_energy(r, w);
    *coord[c] = keep;
    const double fd = -(up - down) / (2.0 * step);
    scale = std::max(scale, std::fabs(law[c]));
    worst = std::max(worst, std::fabs(fd - law[c]));
  }
  return worst / scale;
}

TEST(Wall, ForceAndTorqueAreMinusTheGradientOfTheEnergy) {
  // Random convex polygons (5 to 9 vertices, elongated), random orientations, four walls of
  // different normals; the centroid placed so that the wall reaches from a sliver to nearly
  // the whole polygon (depth over the polygon's extent 0.02 .. 0.97 along the normal).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::array<TestWall, 4> walls{TestWall{0.0, 0.0, 0.0, 1.0}, TestWall{0.3, -0.2, 1.0, 0.0},
                                      TestWall{-1.0, 2.0, std::cos(2.0), std::sin(2.0)},
                                      TestWall{5.0, 5.0, std::cos(-0.7), std::sin(-0.7)}};
  int cases = 0, shallow = 0, deep = 0;
  double worst = 0.0;
  for (int t = 0; t < 120; ++t) {
    const TestWall& w = walls[static_cast<std::size_t>(t) % walls.size()];
    Rigid r = random_convex(rng, 5 + t % 5, 0.4 + 0.5 * u(rng), 0.3 + 0.3 * u(rng));
    r.phi = 2.0 * kPi * u(rng);
    // Extent of the polygon along the normal at this orientation.
    r.x = 0.0;
    r.y = 0.0;
    std::vector<double> x, y;
    r.world(x, y);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double s = w.nx * x[k] + w.ny * y[k];
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    const double depth = 0.02 + 0.95 * u(rng);  // fraction of the extent inside the wall
    const double s_c = -lo - depth * (hi - lo);  // centroid's side so that the lowest vertex is that deep
    const double tang = 3.0 * (u(rng) - 0.5);
    r.x = w.qx + s_c * w.nx - tang * w.ny;
    r.y = w.qy + s_c * w.ny + tang * w.nx;
    const double m = gradient_mismatch(r, w, 1e-6);
    worst = std::max(worst, m);
    EXPECT_LT(m, 1e-5) << "case " << t << " depth " << depth;
    ++cases;
    shallow += depth < 0.2;
    deep += depth > 0.8;
  }
  EXPECT_EQ(cases, 120);
  EXPECT_GT(shallow, 10);
  EXPECT_GT(deep, 10);
  std::printf("wall gradient: %d cases, worst mismatch %.3g\n", cases, worst);
}

TEST(Wall, GradientOfAVertexJustInsideAndOfAFlatEdge) {
  // A hexagon standing on one vertex 1e-3 cm inside the wall (a small triangle: A ~ d^2,
  // L ~ d, F ~ d^3), tilted a little so that the torque is not zero; and a square resting on
  // a flat edge 0.1 cm deep, where dA/dx = -a n exactly and the force is known by hand.
  const TestWall w{0.0, 0.0, 0.0, 1.0};
  Rigid hex = regular(6, 0.5, 0.5 * kPi);  // a vertex at the bottom
  hex.phi = 0.05;
  std::vector<double> x, y;
  hex.world(x, y);
  const double lowest = *std::min_element(y.begin(), y.end());
  hex.x = 0.2;
  hex.y = -lowest - 1e-3;
  double chord = 0.0;
  EXPECT_LT(gradient_mismatch(hex, w, 1e-8, &chord), 1e-5);
  EXPECT_GT(chord, 0.0);
  EXPECT_LT(chord, 4e-3);  // 2 d tan(60 degrees) = 3.5e-3 at a 120-degree vertex
  const LawEval eh = evaluate(hex, w);
  EXPECT_GT(eh.f.fy, 0.0);
  EXPECT_NE(eh.f.tq, 0.0);

  Rigid sq = make_rigid({0.0, 0.5, 0.5, 0.0}, {0.0, 0.0, 0.5, 0.5});
  sq.x = 3.0;
  sq.y = 0.25 - 0.1;  // bottom edge at y = -0.1
  const LawEval e = evaluate(sq, w);
  ASSERT_TRUE(e.touching);
  EXPECT_NEAR(e.o.area, 0.05, 1e-15);
  EXPECT_NEAR(e.o.chord, 0.5, 1e-15);
  EXPECT_NEAR(e.o.mx, 3.0, 1e-15);
  EXPECT_NEAR(e.o.my, 0.0, 1e-15);
  const double F = kYh * 0.05 * kInvLc * kInvL * 0.5;
  EXPECT_NEAR(e.f.fx, 0.0, 1e-12 * F);
  EXPECT_NEAR(e.f.fy, F, 1e-12 * F);
  EXPECT_NEAR(e.f.tq, 0.0, 1e-12 * F);
  EXPECT_LT(gradient_mismatch(sq, w, 1e-6), 1e-6);
}

TEST(Wall, NoContactOutsideAndContainmentPushesOut) {
  const TestWall w{0.0, 0.0, 0.0, 1.0};
  Rigid sq = make_rigid({0.0, 0.5, 0.5, 0.0}, {0.0, 0.0, 0.5, 0.5});
  sq.y = 0.25;  // resting exactly on the wall line: no vertex strictly inside
  EXPECT_FALSE(evaluate(sq, w).touching);
  sq.y = 0.25 + 1e-3;
  EXPECT_FALSE(evaluate(sq, w).touching);
  sq.y = -1.0;  // wholly inside: pushed out along n through the centroid
  const LawEval e = evaluate(sq, w);
  ASSERT_TRUE(e.touching);
  EXPECT_TRUE(e.o.contained);
  EXPECT_NEAR(e.o.area, 0.25, 1e-15);
  EXPECT_GT(e.f.fy, 0.0);
  EXPECT_EQ(e.f.fx, 0.0);
  EXPECT_EQ(e.f.tq, 0.0);
}

// ---------------------------------------------------------------------------------------
// The wall in the World.

TEST(Wall, AddWallNormalisesAndRefusesAZeroNormal) {
  const BodyGeometry sq = scenes::square_row(1, 0.5);
  const BodyPlacement p[] = {{&sq, {0.0, 0.0}, {0.0, 0.0}}};
  World w(p, scenes::scaled_material());
  EXPECT_THROW(w.add_wall({{0.0, 0.0}, {0.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(w.add_wall({{0.0, 0.0}, {NAN, 1.0}}), std::invalid_argument);
  EXPECT_TRUE(w.walls.empty());
  w.add_wall({{1.0, 2.0}, {3.0, -4.0}});
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_NEAR(w.walls[0].normal.x, 0.6, 1e-15);
  EXPECT_NEAR(w.walls[0].normal.y, -0.8, 1e-15);
  EXPECT_EQ(w.walls[0].point.x, 1.0);
  EXPECT_EQ(w.walls[0].point.y, 2.0);
}

TEST(Wall, WorldForceOfARowPressedOnAWallByHand) {
  // A row of two 0.7 x 0.5 cm cells (one beam, w = 0.5 cm, so l_0 = 0.5 cm), non-unit
  // material (Y_p h = 4e9 * 0.3 = 1.2e9 dyn/cm). The wall x > 1.35 (normal -x, given as
  // (-2, 0)) reaches 0.05 cm into the right cell [0.7, 1.4] x [0, 0.5] over its height:
  // A = 0.025 cm^2, L = 0.5 cm, 1/L_c = 1/r, r = sqrt(0.35 / pi),
  // F = Y_p h A L / (L_c l_0) along -x at the chord's midpoint (1.35, 0.25), on the line
  // through the centroid: no torque. U = Y_p h A^2 / (2 L_c l_0) goes into U_contacts.
  const BodyGeometry row = scenes::rect_row(2, 0.7, 0.5);
  {
    // The same wall 1 cm further: nothing touches it, no energy, no force.
    const BodyPlacement far[] = {{&row, {-1.0, 0.0}, {0.0, 0.0}}};
    World w(far, scenes::scaled_material());
    w.add_wall({{1.35, 7.0}, {-2.0, 0.0}});
    w.compute_forces();
    EXPECT_FALSE(w.wall_touch);
    EXPECT_EQ(w.U_contacts, 0.0);
    EXPECT_EQ(w.wall_force().x, 0.0);
    EXPECT_EQ(w.poly.fx[1], 0.0);
  }
  const BodyPlacement p[] = {{&row, {0.0, 0.0}, {0.0, 0.0}}};
  World w(p, scenes::scaled_material());
  w.add_wall({{1.35, 7.0}, {-2.0, 0.0}});
  w.compute_forces();
  const double r = std::sqrt(0.35 / kPi), yh = 1.2e9, A = 0.05 * 0.5, L = 0.5, l0 = 0.5;
  const double F = yh * A * L / (r * l0), U = yh * A * A / (2.0 * r * l0);
  EXPECT_TRUE(w.wall_touch);
  EXPECT_FALSE(w.bodies_touch);
  EXPECT_NEAR(w.poly.fx[1], -F, 1e-9 * F);
  EXPECT_NEAR(w.poly.fy[1], 0.0, 1e-9 * F);
  EXPECT_NEAR(w.poly.tq[1], 0.0, 1e-9 * F);
  EXPECT_EQ(w.poly.fx[0], 0.0);
  EXPECT_NEAR(w.U_contacts, U, 1e-9 * U);
  EXPECT_NEAR(w.wall_force().x, -F, 1e-9 * F);
  EXPECT_EQ(w.wall_force().y, 0.0);
  // One step: the wall receives minus what the polygons gained.
  w.set_dt(0.3 * w.dt_estimate());
  const scenes::Momenta m0 = scenes::momenta(w);
  w.step();
  const scenes::Momenta m1 = scenes::momenta(w);
  EXPECT_NEAR(m1.px - m0.px + w.wall_impulse.x, 0.0, 1e-12 * F * w.dt);
  EXPECT_NEAR(w.wall_impulse.x, F * w.dt, 1e-2 * F * w.dt);  // ~ F dt, F barely changed
  EXPECT_EQ(w.wall_impulse.y, 0.0);
}

/// A disc of radius R (3 or 4 cm) on the default lattice (a = 1 cm, default material) that
/// moves at v0 towards a wall whose normal n = (sin tilt, cos tilt) is tilted from +y, at
/// `alpha` from -n towards the wall's tangent t = (n_y, -n_x), spinning at `omega` (rigidly),
/// its nearest vertex starting `gap` cm from the wall.
struct WallShot {
  double R = 4.0;
  double v0 = 500.0;
  double alpha_deg = 0.0;
  double tilt = 0.3;  // rad, so that no axis of the lattice lines up with the wall
  double omega = 0.0;
  double gap = 0.05;
  double c_dt = 0.3;
  bool breakable = true;
  MaterialDef material{};
};

struct ShotResult {
  double max_ledger_err = 0.0;   ///< max over the steps of World::ledger(E_0).rel_error()
  double max_p_par_err = 0.0;    ///< max |P . t - P_0 . t| over the scale of the momentum
  double max_p_tot_err = 0.0;    ///< max |P + wall_impulse - P_0| over the scale of the momentum
  double v_n_end = 0.0;          ///< centre-of-mass velocity along n at the end (cm/s)
  double v_t_end = 0.0, v_t_0 = 0.0;
  double impulse_n = 0.0;        ///< -wall_impulse . n at the end (g cm/s), what the wall gave
  double M = 0.0;                ///< mass of the disc (g)
  double omega_end = 0.0;        ///< angular momentum about the centre of mass over I (1/s)
  double omega_0 = 0.0;
  std::size_t broken = 0;
  std::uint32_t n_beams = 0, n_beams_breakable = 0;
  bool touched = false, left = false;
  std::uint64_t contained = 0;
  int steps = 0;
};

ShotResult shoot(const WallShot& s) {
  static const BodyGeometry disc3 = make_disc(LatticeDef{}, 3.0, 5, static_cast<std::uint64_t>(Stream::lattice_body_A));
  static const BodyGeometry disc4 = make_disc(LatticeDef{}, 4.0, 5, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const BodyGeometry& g = s.R == 3.0 ? disc3 : disc4;
  const Vec2 n{std::sin(s.tilt), std::cos(s.tilt)}, t{n.y, -n.x};
  const double al = s.alpha_deg * kPi / 180.0;
  const Vec2 v = s.v0 * std::cos(al) * Vec2{-n.x, -n.y} + s.v0 * std::sin(al) * t;
  BodyPlacement p[] = {{&g, {0.0, 0.0}, v}};
  p[0].breakable = s.breakable;
  World w(p, s.material);
  // Wall through the disc's lowest vertex along n, moved `gap` further away.
  double lowest = INFINITY;
  for (std::size_t k = 0; k < w.poly.wx.size(); ++k) lowest = std::min(lowest, n.x * w.poly.wx[k] + n.y * w.poly.wy[k]);
  w.add_wall({(lowest - s.gap) * n, n});
  const double omega_rigid = s.omega;
  for (std::size_t k = 0; k < w.poly.size(); ++k) {
    w.poly.vx[k] = v.x - omega_rigid * w.poly.y[k];
    w.poly.vy[k] = v.y + omega_rigid * w.poly.x[k];
    w.poly.w[k] = omega_rigid;
  }
  w.set_dt(s.c_dt * w.dt_estimate());
  w.compute_forces();
  ShotResult r;
  r.n_beams = w.n_beams_initial;
  r.n_beams_breakable = w.n_beams_breakable;
  const double E0 = scenes::total_energy(w);
  const scenes::Momenta m0 = scenes::momenta(w);
  const double p0t = m0.px * t.x + m0.py * t.y;
  double M = 0.0;
  for (double m : w.poly.m) M += m;
  r.M = M;
  const auto spin = [&] {
    // Angular momentum about the centre of mass over the moment of inertia about it.
    const Polygons& P = w.poly;
    double X = 0.0, Y = 0.0, VX = 0.0, VY = 0.0;
    for (std::size_t k = 0; k < P.size(); ++k) {
      X += P.m[k] * P.x[k] / M;
      Y += P.m[k] * P.y[k] / M;
      VX += P.m[k] * P.vx[k] / M;
      VY += P.m[k] * P.vy[k] / M;
    }
    double L = 0.0, I = 0.0;
    for (std::size_t k = 0; k < P.size(); ++k) {
      const double rx = P.x[k] - X, ry = P.y[k] - Y;
      L += P.m[k] * (rx * (P.vy[k] - VY) - ry * (P.vx[k] - VX)) + P.J[k] * P.w[k];
      I += P.m[k] * (rx * rx + ry * ry) + P.J[k];
    }
    return L / I;
  };
  r.omega_0 = spin();
  r.v_t_0 = p0t / M;
  // Run until the disc has been off the wall for as long as it takes to cross 2 gaps, or a cap.
  const double t_contact_cap = 2.0 * s.gap / (s.v0 * std::cos(al)) + 5e-3;
  const int cap = static_cast<int>(t_contact_cap / w.dt);
  int off_steps = 0;
  for (int k = 0; k < cap; ++k) {
    w.step();
    ++r.steps;
    r.max_ledger_err = std::max(r.max_ledger_err, w.ledger(E0).rel_error());
    const scenes::Momenta m = scenes::momenta(w);
    const double pt = m.px * t.x + m.py * t.y;
    r.max_p_par_err = std::max(r.max_p_par_err, std::fabs(pt - p0t) / m0.scale_p);
    const double ex = m.px + w.wall_impulse.x - m0.px, ey = m.py + w.wall_impulse.y - m0.py;
    r.max_p_tot_err = std::max(r.max_p_tot_err, std::hypot(ex, ey) / m0.scale_p);
    r.touched = r.touched || w.wall_touch;
    if (r.touched && !w.wall_touch) {
      if (++off_steps > 200) {
        r.left = true;
        break;
      }
    } else {
      off_steps = 0;
    }
  }
  const scenes::Momenta m = scenes::momenta(w);
  r.v_n_end = (m.px * n.x + m.py * n.y) / M;
  r.v_t_end = (m.px * t.x + m.py * t.y) / M;
  r.impulse_n = -(w.wall_impulse.x * n.x + w.wall_impulse.y * n.y);
  r.omega_end = spin();
  r.broken = w.breaks.size();
  r.contained = w.contained_contacts;
  return r;
}

void print(const char* name, const WallShot& s, const ShotResult& r) {
  std::printf(
      "%s: v0 %.0f alpha %.0f omega %.0f c_dt %.2f: %d steps, ledger %.2e, P_par %.2e, P+J %.2e, v_n_end/v_n0 %.4f, "
      "J_n/(2 M v0 cos) %.4f, broken %zu of %u, omega %.1f -> %.1f\n",
      name, s.v0, s.alpha_deg, s.omega, s.c_dt, r.steps, r.max_ledger_err, r.max_p_par_err, r.max_p_tot_err,
      r.v_n_end / (s.v0 * std::cos(s.alpha_deg * kPi / 180.0)), r.impulse_n / (2.0 * r.M * s.v0 * std::cos(s.alpha_deg * kPi / 180.0)), r.broken, r.n_beams,
      r.omega_0, r.omega_end);
}

// The ledger tolerance of tests/run/test_conservation.cpp: |E(t) - E_0| < 1e-4 E_0 at every step.
constexpr double kLedgerTol = 1e-4;
// With beams breaking, the ledger error grows as dt^2 with every break; the documented limit
// at the default c_dt (docs/MATERIAL.md, Collision.LargestLedgerErrorAtGentleMildAndViolentSpeeds).
constexpr double kLedgerTolBreaking = 2e-3;
// Momentum to round-off, as in Conservation.LinearAndAngularMomentumExactly.
constexpr double kMomentumTol = 1e-10;

TEST(Wall, GentleImpactsReboundWithTheLedgerClosed) {
  for (const double alpha : {0.0, 30.0, 60.0}) {
    WallShot s;
    s.v0 = 500.0;
    s.alpha_deg = alpha;
    const ShotResult r = shoot(s);
    print("gentle", s, r);
    SCOPED_TRACE(alpha);
    EXPECT_TRUE(r.touched);
    EXPECT_TRUE(r.left);
    EXPECT_EQ(r.broken, 0u);
    EXPECT_EQ(r.contained, 0u);
    EXPECT_LT(r.max_ledger_err, kLedgerTol);
    EXPECT_LT(r.max_p_par_err, kMomentumTol);
    EXPECT_LT(r.max_p_tot_err, kMomentumTol);
    const double vn0 = s.v0 * std::cos(alpha * kPi / 180.0);
    // The disc rebounds: the normal velocity reverses, most of it kept (some energy stays in
    // the vibration of the disc), the tangential one is untouched (frictionless wall).
    EXPECT_GT(r.v_n_end, 0.85 * vn0);
    EXPECT_LT(r.v_n_end, 1.0 * vn0);
    EXPECT_NEAR(r.v_t_end, r.v_t_0, 1e-9 * s.v0);
    // What the wall gave is (1 + e) M v_n0, e the restitution: within a few % of 2 M v_n0.
    EXPECT_NEAR(r.impulse_n / (2.0 * r.M * vn0), 1.0, 0.06);
    EXPECT_NEAR(r.impulse_n, r.M * (r.v_n_end + vn0), 1e-9 * r.M * vn0);
  }
}

TEST(Wall, ViolentImpactsKeepTheLedgerClosed) {
  // v0 = 6000 cm/s at the default c_dt = 0.3, where the wall contact is the stiffest the
  // time-step estimate has to cover (World::estimate_time_step adds no wall term). An
  // unbreakable disc (the hardest impact: it does not crush) keeps the ledger within the
  // intact-disc tolerance 1e-4; a breakable one within the limit for breaking runs, and its
  // error falls as dt^2 (halving c_dt divides it by more than 2.5), so the wall adds no
  // first-order floor. Momentum as before, both ways.
  double err_breaking_normal = 0.0;
  for (const double alpha : {0.0, 30.0, 60.0}) {
    for (const bool breakable : {false, true}) {
      WallShot s;
      s.v0 = 6000.0;
      s.alpha_deg = alpha;
      s.breakable = breakable;
      const ShotResult r = shoot(s);
      print(breakable ? "violent" : "violent, unbreakable", s, r);
      SCOPED_TRACE(alpha);
      SCOPED_TRACE(breakable);
      EXPECT_TRUE(r.touched);
      EXPECT_EQ(r.contained, 0u);
      EXPECT_LT(r.max_ledger_err, breakable ? kLedgerTolBreaking : kLedgerTol);
      EXPECT_LT(r.max_p_par_err, kMomentumTol);
      EXPECT_LT(r.max_p_tot_err, kMomentumTol);
      if (breakable) {
        EXPECT_GT(r.broken, 10u);
      } else {
        EXPECT_EQ(r.broken, 0u);
        EXPECT_TRUE(r.left);
        EXPECT_GT(r.v_n_end, 0.8 * s.v0 * std::cos(alpha * kPi / 180.0));
      }
      if (breakable && alpha == 0.0) err_breaking_normal = r.max_ledger_err;
    }
  }
  WallShot half;
  half.v0 = 6000.0;
  half.c_dt = 0.15;
  const ShotResult r = shoot(half);
  print("violent", half, r);
  EXPECT_GT(err_breaking_normal / r.max_ledger_err, 2.5);
}

TEST(Wall, SpinningDiscKeepsItsTangentialMomentum) {
  // A disc spinning at 300 rad/s (rim speed 1200 cm/s) hits the wall at 500 cm/s along the
  // normal: the frictionless wall cannot change its velocity along the wall, whatever the
  // spin (a wall with friction would), nor much the spin; the ledger stays closed.
  WallShot s;
  s.v0 = 500.0;
  s.omega = 300.0;
  const ShotResult r = shoot(s);
  print("spinning", s, r);
  EXPECT_TRUE(r.touched);
  EXPECT_TRUE(r.left);
  EXPECT_EQ(r.broken, 0u);
  EXPECT_LT(r.max_ledger_err, kLedgerTol);
  EXPECT_LT(r.max_p_par_err, kMomentumTol);
  EXPECT_LT(r.max_p_tot_err, kMomentumTol);
  EXPECT_NEAR(r.v_t_end, r.v_t_0, 1e-9 * s.v0);
  EXPECT_GT(r.v_n_end, 0.85 * s.v0);
  EXPECT_NEAR(r.omega_end, r.omega_0, 0.1 * std::fabs(r.omega_0));
  EXPECT_GT(std::fabs(r.omega_0), 250.0);
}

TEST(Wall, UnbreakableBodyLosesNoBeam) {
  // The same violent shot, once with breakable = true (beams break) and once with false
  // (none does, and the ledger closes with E_R = 0).
  WallShot s;
  s.v0 = 6000.0;
  s.breakable = true;
  const ShotResult brittle = shoot(s);
  s.breakable = false;
  const ShotResult rigid = shoot(s);
  print("breakable", s, brittle);
  print("unbreakable", s, rigid);
  EXPECT_GT(brittle.broken, 10u);
  EXPECT_EQ(brittle.n_beams_breakable, brittle.n_beams);
  EXPECT_EQ(rigid.broken, 0u);
  EXPECT_EQ(rigid.n_beams_breakable, 0u);
  EXPECT_GT(rigid.n_beams, 100u);
  EXPECT_TRUE(rigid.touched);
  EXPECT_LT(rigid.max_ledger_err, kLedgerTol);
  EXPECT_LT(rigid.max_p_tot_err, kMomentumTol);
}

TEST(Wall, UnbreakableBodyBesideABreakableOne) {
  // Two bodies pressed together; only the breakable one's beams count in n_beams_breakable,
  // and only they break. Row A (breakable) is pulled apart by its end velocities; row B
  // (unbreakable) the same.
  const BodyGeometry row = scenes::square_row(4, 0.5);
  BodyPlacement p[] = {{&row, {0.0, 0.0}, {0.0, 0.0}}, {&row, {0.0, 5.0}, {0.0, 0.0}, false}};
  World w(p, MaterialDef{});
  EXPECT_EQ(w.n_beams_initial, 6u);
  EXPECT_EQ(w.n_beams_breakable, 3u);
  ASSERT_EQ(w.breakable_per_body.size(), 2u);
  EXPECT_EQ(int{w.breakable_per_body[0]}, 1);
  EXPECT_EQ(int{w.breakable_per_body[1]}, 0);
  // Stretch both rows by 10 % (t_eps = 0.03): every beam is over its threshold.
  for (std::size_t k = 0; k < w.poly.size(); ++k) w.poly.x[k] *= 1.1;
  w.compute_forces();
  EXPECT_EQ(w.breaks.size(), 3u);
  EXPECT_EQ(w.beams.size(), 3u);
  for (const BreakRecord& b : w.breaks) EXPECT_EQ(b.body, 0);
  for (std::size_t b = 0; b < w.beams.size(); ++b) EXPECT_EQ(int{w.poly.body[w.beams.i[b]]}, 1);
  EXPECT_GT(w.U_beams, 0.0);  // B's stretched beams keep their energy
}

}  // namespace
}  // namespace fragsim
