// Conservation laws and the order of the integrator on an intact disc (MODEL.md 2, 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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

TEST(Conservation, WithContactsNoEnergyDriftOver10kSteps) {
  // With contacts the ledger term U_c = F_n delta / 2 of MODEL.md section 4 is an estimate,
  // not the exact potential of the contact force (for a triangular overlap it is 3/4 of the
  // work), so K + U_beams + U_c fluctuates with U_c. Fitting the error as
  //   E(t) - E(0) = a + b t + c U_c(t)
  // separates that estimate error (c) from a drift of the dynamics (b); the drift over
  // 10^4 steps must stay below 1e-4 of E, and the estimate must not be far off.
  World w = shaken_disc(0.1, true);
  const double E0 = scenes::total_energy(w);
  const int steps = 10000;
  // Normal equations of the three-parameter least-squares fit, skipping the first 500
  // steps in which the contacts of the initially unstressed disc form.
  double S[3][3] = {}, r[3] = {};
  double uc_mean = 0.0;
  int n = 0;
  for (int s = 0; s < steps; ++s) {
    w.step();
    if (s < 500) continue;
    const double t = static_cast<double>(s) / steps, uc = w.U_contacts / E0;
    const double e = scenes::total_energy(w) / E0 - 1.0;
    const double x[3] = {1.0, t, uc};
    for (int i = 0; i < 3; ++i) {
      r[i] += x[i] * e;
      for (int j = 0; j < 3; ++j) S[i][j] += x[i] * x[j];
    }
    uc_mean += uc;
    ++n;
  }
  // Solve the 3x3 system by Cramer's rule.
  auto det = [](double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  double coef[3];
  const double D = det(S);
  for (int k = 0; k < 3; ++k) {
    double M[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) M[i][j] = (j == k) ? r[i] : S[i][j];
    }
    coef[k] = det(M) / D;
  }
  std::printf("[conservation] drift over 1e4 steps b = %.2e E, U_c estimate bias c = %.3f, <U_c> = %.2e E\n",
              coef[1], coef[2], uc_mean / n);
  EXPECT_LT(std::fabs(coef[1]), 1e-4);
  EXPECT_GT(uc_mean / n, 1e-3);           // contacts did carry energy
  EXPECT_LT(std::fabs(coef[2]), 0.35);   // the estimate is within 35 % of the contacts' energy
  EXPECT_TRUE(w.breaks.empty());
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
  const int steps = 2000;
  World a = shaken_disc(0.2, false);
  World b = shaken_disc(0.1, false);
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
