// The breaking rule of MODEL.md section 3, on one consistent state, applied in a batch.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

}  // namespace
}  // namespace fragsim
