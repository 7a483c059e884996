// Conservation laws and the order of the integrator on an intact disc (MODEL.md 2, 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "base/random.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

// An intact disc of R = 5 cm, random velocities of a few cm/s on top of a drift and a spin,
// no damping, no breaking. `contacts` false switches the contact law off (Y_p = 0).
World shaken_disc(double c_dt, bool contacts = true) {
  static const BodyGeometry disc = make_disc(LatticeDef{}, 5.0, 3, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const MaterialDef m = scenes::unbreakable();
  const BodyPlacement p[] = {{&disc, {0.0, 0.0}, {0.0, 0.0}}};
  World w(p, m);
  if (!contacts) w.contact.yh = 0.0;
  w.set_dt(c_dt * w.dt_estimate());
  scenes::randomise_velocities(w, 20.0, 20.0, 5, 30.0, -10.0, 3.0);
  w.compute_forces();
  return w;
}

/// Largest |E(t) - E(0)| over `steps` steps, relative to E(0).
double max_energy_error(World& w, int steps) {
  const double E0 = scenes::total_energy(w);
  double worst = 0.0;
  for (int s = 0; s < steps; ++s) {
    w.step();
    worst = std::max(worst, std::fabs(scenes::total_energy(w) - E0));
  }
  return worst / E0;
}

/// Largest energy error of the shaken disc over 2000 steps at c_dt = 0.2 and over 4000 at 0.1.
std::pair<double, double> errors_at_dt_and_half_dt(bool contacts) {
  World a = shaken_disc(0.2, contacts);
  World b = shaken_disc(0.1, contacts);
  const double ea = max_energy_error(a, 2000);
  const double eb = max_energy_error(b, 4000);
  EXPECT_GT(eb, 0.0);
  return {ea, eb};
}

TEST(Conservation, BeamNetworkEnergyErrorBelow1e4Over10kSteps) {
  // Beams alone are exactly conservative (forces are the gradient of U): the total energy
  // stays within 1e-4 of its start at every one of 10^4 steps.
  World w = shaken_disc(0.1, false);
  ASSERT_GT(w.poly.size(), 60u);
  const double E0 = scenes::total_energy(w);
  const double worst = max_energy_error(w, 10000);
  EXPECT_LT(worst, 1e-4);
  EXPECT_TRUE(w.breaks.empty());
  EXPECT_GT(w.U_beams, 1e-2 * E0);  // the disc did deform
}

TEST(Conservation, WithContactsEnergyErrorBelow1e4Over10kSteps) {
  // With the potential contact law (MODEL.md section 4, revision 2) beams and contacts
  // together derive from one potential: the total energy stays within 1e-4 of its start at
  // every step, as with beams alone, and the contacts carry energy of their own.
  World w = shaken_disc(0.1, true);
  const double E0 = scenes::total_energy(w);
  double worst = 0.0, uc_max = 0.0;
  for (int s = 0; s < 10000; ++s) {
    w.step();
    worst = std::max(worst, std::fabs(scenes::total_energy(w) - E0) / E0);
    uc_max = std::max(uc_max, w.U_contacts / E0);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(uc_max, 1e-3);  // contacts did carry energy
  EXPECT_EQ(w.contained_contacts, 0u);
  EXPECT_TRUE(w.breaks.empty());
}

TEST(Conservation, WithContactsHalvingDtReducesEnergyErrorFourfold) {
  // The contact law adds no floor to the integrator's error: beams and contacts together,
  // dt and dt / 2 over the same simulated time.
  const auto [ea, eb] = errors_at_dt_and_half_dt(true);
  EXPECT_GT(ea / eb, 3.0) << ea << " " << eb;
  EXPECT_LT(ea / eb, 5.3) << ea << " " << eb;
}

TEST(Conservation, LinearAndAngularMomentumExactly) {
  World w = shaken_disc(0.1);
  const scenes::Momenta m0 = scenes::momenta(w);
  for (int s = 0; s < 10000; ++s) w.step();
  const scenes::Momenta m1 = scenes::momenta(w);
  EXPECT_NEAR(m1.px, m0.px, 1e-10 * m0.scale_p);
  EXPECT_NEAR(m1.py, m0.py, 1e-10 * m0.scale_p);
  EXPECT_NEAR(m1.L, m0.L, 1e-10 * m0.scale_L);
}

TEST(Conservation, HalvingDtReducesEnergyErrorFourfold) {
  // Same simulated time with dt and dt / 2; velocity Verlet is second order. The beam
  // network alone, whose energy is exact, so that only the integrator's error is measured.
  const auto [ea, eb] = errors_at_dt_and_half_dt(false);
  EXPECT_GT(ea / eb, 3.0) << ea << " " << eb;
  EXPECT_LT(ea / eb, 5.3) << ea << " " << eb;
}

/// The time-step estimate of MODEL.md section 5 with c_dt = 1, computed here from the
/// geometry and the material alone (nothing read back from the World's beams):
///   dt = min_i min(sqrt(m_i / k_i), sqrt(J_i / k_rot_i)),
///   k_i     = sum over i's beams of k_a = Y_b w h / L0
///           + sum over the edges of i's polygon of the contact stiffness k_c = Y_p h w_e / L_c,
///   k_rot_i = sum over i's beams of dM_i/dtheta_i = (k_s + k_q) / 2
///           + sum over the edges of k_c w_e^2 / 12 (a spring spread along the edge),
/// with L_c of an edge taken against an equal polygon, 1 / L_c = 1 / r_i, r_i = sqrt(A_i / pi);
/// m_i = rho h A_i, J_i = rho h I_i, L0 = |c_j - c_i|, k_s = 6 Y_b I / (L0 (1 + Phi)),
/// k_q = 2 Y_b I / L0, I = h w^3 / 12, Phi = 12 Y_b I / (G_b w h L0^2).
struct DtParts {
  double lin = INFINITY, rot = INFINITY;  ///< min_i sqrt(m_i / k_i) and min_i sqrt(J_i / k_rot_i)
  [[nodiscard]] double dt() const { return std::min(lin, rot); }
};
DtParts independent_dt_parts(const BodyGeometry& g, const MaterialDef& mat) {
  const double h = mat.h, Y = mat.Y_b, G = Y / (2.0 * (1.0 + mat.nu_b));
  const double Yp = mat.Y_p > 0.0 ? mat.Y_p : Y;
  const std::size_t n = g.cells.size();
  std::vector<double> k(n, 0.0), kr(n, 0.0);
  for (const CellEdge& e : g.edges) {
    const double L0 = norm(g.cells[e.j].centroid - g.cells[e.i].centroid);
    const double S = e.w * h, I = h * e.w * e.w * e.w / 12.0;
    const double Phi = mat.euler_bernoulli ? 0.0 : 12.0 * Y * I / (G * S * L0 * L0);
    const double k_a = Y * S / L0, k_s = 6.0 * Y * I / (L0 * (1.0 + Phi)), k_q = 2.0 * Y * I / L0;
    for (const std::uint32_t c : {e.i, e.j}) {
      k[c] += k_a;
      kr[c] += 0.5 * (k_s + k_q);
    }
  }
  DtParts dt;
  for (std::size_t c = 0; c < n; ++c) {
    const Cell& cell = g.cells[c];
    const double r = std::sqrt(cell.area / std::numbers::pi);
    for (std::size_t v = 0; v < cell.verts.size(); ++v) {
      const double we = norm(cell.verts[(v + 1) % cell.verts.size()] - cell.verts[v]);
      const double kc = Yp * h * we / r;
      k[c] += kc;
      kr[c] += kc * we * we / 12.0;
    }
    const double m = mat.rho * h * cell.area, J = mat.rho * h * cell.inertia;
    dt.lin = std::min(dt.lin, std::sqrt(m / k[c]));
    dt.rot = std::min(dt.rot, std::sqrt(J / kr[c]));
  }
  return dt;
}
double independent_dt_estimate(const BodyGeometry& g, const MaterialDef& mat) { return independent_dt_parts(g, mat).dt(); }

TEST(Stability, DtEstimateMatchesAnIndependentComputation) {
  // Non-unit scenes (rho = 2.5, h = 0.3, Y_p = 4e9 != Y_b): a row of 0.7 x 0.5 cm
  // rectangles, and a Voronoi disc of R = 3 cm on a lattice of a = 0.5 cm, Timoshenko and
  // Euler-Bernoulli. The World's estimate equals the one computed above to 1e-12.
  const BodyGeometry row = scenes::rect_row(4, 0.7, 0.5);
  LatticeDef lat;
  lat.a = 0.5;
  const BodyGeometry disc = make_disc(lat, 3.0, 2, static_cast<std::uint64_t>(Stream::lattice_body_A));
  // Short, wide cells (L0 = 0.2 cm, w = 1 cm) with Euler-Bernoulli beams have stiff bending:
  // there the rotational limit sqrt(J / k_rot) is the smaller one, so both limits are tested.
  const BodyGeometry wide = scenes::rect_row(3, 0.2, 1.0);
  bool rotation_limited = false;
  for (const BodyGeometry* g : {&row, &disc, &wide}) {
    for (const bool eb : {false, true}) {
      MaterialDef m = scenes::scaled_material();
      m.euler_bernoulli = eb;
      const BodyPlacement p[] = {{g, {3.0, -1.0}, {10.0, 0.0}}};
      const World w(p, m);
      const DtParts parts = independent_dt_parts(*g, m);
      rotation_limited = rotation_limited || parts.rot < parts.lin;
      const double expected = parts.dt();
      EXPECT_NEAR(w.dt_estimate(), expected, 1e-12 * expected)
          << (g == &row ? "row" : g == &disc ? "disc" : "wide") << " eb " << eb;
    }
  }
  EXPECT_TRUE(rotation_limited);
  // Y_p = 0 means Y_p = Y_b: the contact stiffness follows.
  MaterialDef same = scenes::scaled_material();
  same.Y_p = 0.0;
  const BodyPlacement p[] = {{&disc, {0.0, 0.0}, {0.0, 0.0}}};
  const World w(p, same);
  EXPECT_NEAR(w.dt_estimate(), independent_dt_estimate(disc, same), 1e-12 * w.dt_estimate());
}

TEST(Stability, DtEstimateOfASquareByHand) {
  // One free square of side 0.5 cm (no beams), rho = 2.5, h = 0.3, Y_p = 4e9, by hand:
  // A = 0.25, m = 0.1875 g, I_p = A (a^2 + a^2) / 12 = 0.25 * 0.5 / 12 = 0.0104167 cm^4,
  // J = 0.75 I_p = 0.0078125 g cm^2; r = sqrt(0.25 / pi) = 0.28209479 cm;
  // four edges of k_c = Y_p h w / r = 4e9 * 0.3 * 0.5 / r = 6e8 / r each:
  // k = 2.4e9 / r, k_rot = 4 (6e8 / r) 0.25 / 12 = 5e7 / r.
  // sqrt(m / k) = sqrt(0.1875 r / 2.4e9), sqrt(J / k_rot) = sqrt(0.0078125 r / 5e7): the
  // first, 4.6946e-6 s, is the smaller (the second is 6.6389e-6 s).
  const BodyGeometry sq = scenes::square_row(1, 0.5);
  const BodyPlacement p[] = {{&sq, {0.0, 0.0}, {0.0, 0.0}}};
  const World w(p, scenes::scaled_material());
  const double r = std::sqrt(0.25 / std::numbers::pi);
  const double expected = std::sqrt(0.1875 * r / 2.4e9);
  EXPECT_NEAR(w.dt_estimate(), expected, 1e-12 * expected);
  EXPECT_LT(expected, std::sqrt(0.0078125 * r / 5e7));
}

}  // namespace
}  // namespace fragsim
