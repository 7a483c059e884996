// Conservation laws and the order of the integrator on an intact disc (MODEL.md 2, 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/random.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

// An intact disc of R = 5 cm, random velocities of a few cm/s on top of a drift and a spin,
// no damping, no breaking.
World shaken_disc(double c_dt) {
  static const BodyGeometry disc = make_disc(LatticeDef{}, 5.0, 3, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const MaterialDef m = scenes::unbreakable();
  const BodyPlacement p[] = {{&disc, {0.0, 0.0}, {0.0, 0.0}}};
  World w(p, m);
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

TEST(Conservation, EnergyDriftBelow1e4Over10kSteps) {
  World w = shaken_disc(0.1);
  ASSERT_GT(w.poly.size(), 60u);
  const double E0 = scenes::total_energy(w);
  const double worst = max_energy_error(w, 10000);
  EXPECT_LT(worst, 1e-4) << "E0 = " << E0;
  EXPECT_TRUE(w.breaks.empty());
  // The state did deform: some elastic energy was exchanged with kinetic energy.
  EXPECT_GT(w.U_beams + w.U_contacts, 1e-3 * E0);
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
  // Same simulated time with dt and dt / 2; velocity Verlet is second order.
  const int steps = 2000;
  World a = shaken_disc(0.2);
  World b = shaken_disc(0.1);
  const double ea = max_energy_error(a, steps);
  const double eb = max_energy_error(b, 2 * steps);
  ASSERT_GT(eb, 0.0);
  const double ratio = ea / eb;
  EXPECT_GT(ratio, 3.0) << ea << " " << eb;
  EXPECT_LT(ratio, 5.3) << ea << " " << eb;
}

TEST(Stability, DtEstimateIsPositiveAndBelowTheSmallestPeriod) {
  World w = shaken_disc(0.1);
  // sqrt(m/k) of any polygon with its beam stiffness alone is at least the estimate.
  const double est = w.dt_estimate();
  EXPECT_GT(est, 0.0);
  for (std::size_t b = 0; b < w.beams.size(); ++b) {
    const std::uint32_t i = w.beams.i[b];
    EXPECT_LE(est, std::sqrt(w.poly.m[i] / w.beams.k_a[b]) * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace fragsim
