// Conservation laws and the order of the integrator on an intact disc (MODEL.md 2, 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/random.hpp"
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
