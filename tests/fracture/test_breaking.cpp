// The breaking rule of MODEL.md section 3, on one consistent state, applied in a batch.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dynamics/world.hpp"
#include "fracture/breaking.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

TEST(BreakRule, LoadFormula) {
  BreakRule r;
  r.inv_t_eps = 1.0 / 0.03;
  r.inv_t_theta = 1.0 / (4.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(r.load(0.03, 0.0, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(r.load(0.0, 0.0, -4.0 * std::numbers::pi / 180.0), 1.0, 1e-12);
  EXPECT_NEAR(r.load(0.015, 0.01, -0.02), 0.25 + 0.02 * r.inv_t_theta, 1e-12);
  EXPECT_DOUBLE_EQ(r.load(-0.05, 0.0, 0.0), 0.0);  // compression does not count by default
  r.compression = true;
  EXPECT_NEAR(r.load(-0.05, 0.0, 0.0), (0.05 / 0.03) * (0.05 / 0.03), 1e-12);
}

// Four squares in a row (three beams). Pulling the two outer squares outwards stretches
// the outer beams; the middle one stays at rest length.
World stretched_row(double stretch, bool compression) {
  static const BodyGeometry row = scenes::square_row(4);
  MaterialDef m;
  m.break_in_compression = compression;
  const BodyPlacement p[] = {{&row, {0, 0}, {0, 0}}};
  World w(p, m);
  w.set_dt(1e-8);
  w.poly.x[0] -= stretch;
  w.poly.x[3] += stretch;
  return w;
}

TEST(Breaking, AllBeamsOverThresholdBreakInOneBatchInIndexOrder) {
  World w = stretched_row(0.05, false);  // eps = 5 % on beams 0 and 2
  ASSERT_EQ(w.beams.size(), 3u);
  w.compute_forces();
  ASSERT_EQ(w.breaks.size(), 2u);
  EXPECT_EQ(w.breaks[0].beam, 0u);
  EXPECT_EQ(w.breaks[1].beam, 2u);
  ASSERT_EQ(w.beams.size(), 1u);
  EXPECT_EQ(w.beams.id[0], 1u);
  // Released energy is the elastic energy each beam held: k_a (eps L0)^2 / 2.
  const double k_a = MaterialDef{}.Y_b * 1.0 * 1.0 / 1.0;  // Y_b S / L0, S = w h = 1 cm^2
  EXPECT_NEAR(w.E_R, 2 * 0.5 * k_a * 0.05 * 0.05, 1e-9 * w.E_R);
  EXPECT_NEAR(w.breaks[0].eps, 0.05, 1e-12);
  EXPECT_NEAR(w.breaks[0].U + w.breaks[1].U, w.E_R, 1e-9 * w.E_R);
  // Broken beams exert no force: the outer squares feel nothing from beams.
  EXPECT_NEAR(w.poly.fx[0], 0.0, 1e-6);
  EXPECT_NEAR(w.poly.fx[3], 0.0, 1e-6);
}

TEST(Breaking, BelowThresholdNothingBreaks) {
  World w = stretched_row(0.029, false);
  w.compute_forces();
  EXPECT_TRUE(w.breaks.empty());
  EXPECT_EQ(w.beams.size(), 3u);
  // Square 3 is pulled back towards the row by N = k_a * 0.029 cm.
  EXPECT_NEAR(w.poly.fx[3], -MaterialDef{}.Y_b * 0.029, 1e-9 * MaterialDef{}.Y_b);
}

TEST(Breaking, CompressionCountsOnlyWithTheSwitch) {
  World off = stretched_row(-0.05, false);
  off.compute_forces();
  EXPECT_TRUE(off.breaks.empty());
  World on = stretched_row(-0.05, true);
  on.compute_forces();
  EXPECT_EQ(on.breaks.size(), 2u);
}

TEST(Breaking, BendingBreaksABeam) {
  World w = stretched_row(0.0, false);
  w.poly.phi[3] = 5.0 * std::numbers::pi / 180.0;  // theta_j of beam 2 = 5 degrees > 4
  w.compute_forces();
  ASSERT_EQ(w.breaks.size(), 1u);
  EXPECT_EQ(w.breaks[0].beam, 2u);
  EXPECT_NEAR(w.breaks[0].theta_j, 5.0 * std::numbers::pi / 180.0, 1e-12);
}

// ---- Non-unit scenes: a row of 0.7 x 0.5 cm rectangles (L0 = 0.7, w = 0.5), h = 0.3,
// rho = 2.5, Y_b = 6e9, nu_b = 0.2 (scenes::scaled_material). By hand (see test_scales.cpp):
// k_a = Y_b w h / L0 = 9e8 / 0.7, k_s = 1.125e8 * 49 / (0.7 * 109), k_q = 3.75e7 / 0.7.
constexpr double kKa = 9e8 / 0.7;
constexpr double kKs = 1.125e8 * 49.0 / (0.7 * 109.0);
constexpr double kKq = 3.75e7 / 0.7;

World scaled_row() {
  static const BodyGeometry row = scenes::rect_row(4, 0.7, 0.5);
  const BodyPlacement p[] = {{&row, {0, 0}, {0, 0}}};
  World w(p, scenes::scaled_material());
  w.set_dt(0.1 * w.dt_estimate());
  return w;
}

TEST(Breaking, StretchBreakReleasesTheBeamsEnergyOnANonUnitScene) {
  // The outer cells pulled out by 0.035 cm: eps = 0.035 / 0.7 = 5 % > t_eps = 3 % on beams 0
  // and 2. Each releases k_a (0.035)^2 / 2 = 1.2857143e9 * 1.225e-3 / 2 = 7.875e5 erg.
  World w = scaled_row();
  w.poly.x[0] -= 0.035;
  w.poly.x[3] += 0.035;
  w.compute_forces();
  ASSERT_EQ(w.breaks.size(), 2u);
  EXPECT_NEAR(w.breaks[0].eps, 0.05, 1e-12);
  EXPECT_NEAR(w.breaks[0].U, 7.875e5, 1e-9 * 7.875e5);
  EXPECT_NEAR(w.E_R, 2.0 * 7.875e5, 1e-9 * 1.575e6);
}

TEST(Breaking, BendingBreakReleasesTheBeamsStoredEnergy) {
  // Cell 3 turned by 5 degrees in place: beam 2 has theta_i = 0, theta_j = 5 deg > t_theta = 4,
  // so s = theta / 2, q = -theta / 2 and the beam held U = k_s s^2 + k_q q^2
  // = (k_s + k_q) theta^2 / 4 = (7.2248e7 + 5.3571e7) * 0.0076154 / 4 = 2.3954e5 erg, all of
  // which goes to E_R (the contact of the turned corners is a separate term).
  const double th = 5.0 * std::numbers::pi / 180.0;
  World w = scaled_row();
  w.poly.phi[3] = th;
  w.compute_forces();
  ASSERT_EQ(w.breaks.size(), 1u);
  EXPECT_EQ(w.breaks[0].beam, 2u);
  const double U = (kKs + kKq) * th * th / 4.0;
  EXPECT_NEAR(w.breaks[0].U, U, 1e-9 * U);
  EXPECT_NEAR(w.E_R, U, 1e-9 * U);
  EXPECT_EQ(w.U_beams, 0.0);  // the other beams are at rest

  // Stretched below t_eps (eps = 1.5 %, stretch term 0.25) and turned by 3.2 degrees (bending
  // term 0.8): p = 1.05 breaks it; E_R = k_a (0.0105)^2 / 2 + (k_s + k_q) theta^2 / 4.
  const double t2 = 3.2 * std::numbers::pi / 180.0;
  World v = scaled_row();
  v.poly.x[3] += 0.0105;
  v.poly.phi[3] = t2;
  v.compute_forces();
  ASSERT_EQ(v.breaks.size(), 1u);
  const double U2 = 0.5 * kKa * 0.0105 * 0.0105 + (kKs + kKq) * t2 * t2 / 4.0;
  EXPECT_NEAR(v.E_R, U2, 1e-9 * U2);
  EXPECT_NEAR(v.breaks[0].eps, 0.015, 1e-12);
  EXPECT_NEAR(v.breaks[0].theta_j, t2, 1e-12);
}

TEST(Breaking, BreaksAreIrreversibleAcrossSteps) {
  // Beams 0 and 2 break; the cells are then put back exactly at their rest positions and
  // the world is stepped. A broken beam never comes back: the beam list keeps only beam 1,
  // no new break is recorded, E_R stays, and a cell pulled off by 1.4 % strain (well
  // below t_eps) feels no beam force from its old neighbour.
  World w = scaled_row();
  const std::vector<double> x0 = w.poly.x;
  w.poly.x[0] -= 0.05;
  w.poly.x[3] += 0.05;
  w.compute_forces();
  ASSERT_EQ(w.breaks.size(), 2u);
  const double E_R = w.E_R;
  w.poly.x = x0;
  w.compute_forces();
  for (int s = 0; s < 200; ++s) w.step();
  ASSERT_EQ(w.beams.size(), 1u);
  EXPECT_EQ(w.beams.id[0], 1u);
  EXPECT_EQ(w.breaks.size(), 2u);
  EXPECT_EQ(w.E_R, E_R);
  EXPECT_EQ(w.U_beams, 0.0);
  w.poly.x[0] = x0[0] - 0.01;
  w.poly.x[3] = x0[3] + 0.01;
  w.compute_forces();
  EXPECT_EQ(w.poly.fx[0], 0.0);
  EXPECT_EQ(w.poly.fx[3], 0.0);
  EXPECT_EQ(w.breaks.size(), 2u);
  // The intact beam still acts: pulling cell 2 by 0.007 cm gives N = k_a 0.007 = 9e6 dyn.
  w.poly.x[2] = x0[2] + 0.007;
  w.compute_forces();
  EXPECT_NEAR(w.poly.fx[2], -9e6, 1e-9 * 9e6);
}

}  // namespace
}  // namespace fragsim
