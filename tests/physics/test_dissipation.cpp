// Optional normal damping and Coulomb friction (MODEL.md section 4): off by default; when
// on, what they take goes to E_diss and the ledger still closes.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/world.hpp"
#include "fragsim/run.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

/// Two single squares, j moving onto i at speed v with a sideways slip, until they part.
struct PairResult {
  double K0 = 0, K1 = 0, E_diss = 0, max_rel_error = 0;
  bool attractive = false;
};

PairResult square_pair(double gamma_n, double mu, double v = 100.0, double slip = 50.0, double offset = 0.2) {
  static const BodyGeometry one = scenes::square_row(1);
  MaterialDef m = scenes::unbreakable();
  m.gamma_n = gamma_n;
  m.mu = mu;
  const BodyPlacement p[] = {{&one, {0.0, 0.0}, {0.0, 0.0}}, {&one, {1.001, offset}, {-v, slip}}};
  World w(p, m);
  w.set_dt(0.02 * w.dt_estimate());
  w.compute_forces();
  PairResult r;
  r.K0 = w.kinetic_energy();
  bool touched = false;
  double fx_max = 0.0;
  for (int s = 0; s < 2000000; ++s) {
    w.step();
    if (!w.contacts.empty()) {
      touched = true;
      // The force on j along the normal must push j away from i (x > 0 here), up to the
      // round-off of the clamp (damping force = -elastic force when it would attract).
      fx_max = std::max(fx_max, std::fabs(w.poly.fx[1]));
      if (w.poly.fx[1] < -1e-9 * fx_max) r.attractive = true;
    } else if (touched) {
      break;
    }
    const double err = std::fabs(r.K0 - (w.kinetic_energy() + w.U_contacts + w.E_diss())) / r.K0;
    r.max_rel_error = std::max(r.max_rel_error, err);
  }
  r.K1 = w.kinetic_energy();
  r.E_diss = w.E_diss();
  return r;
}

TEST(Dissipation, OffByDefault) {
  // Squares face to face, head on: the overlap is a rectangle of fixed chord, for which the
  // area law is conservative, so all kinetic energy comes back.
  const PairResult r = square_pair(0.0, 0.0, 100.0, 0.0, 0.0);
  EXPECT_EQ(r.E_diss, 0.0);
  EXPECT_NEAR(r.K1, r.K0, 2e-5 * r.K0);  // what is left is Verlet's error as contact switches on/off
  EXPECT_LT(r.max_rel_error, 1e-3);
}

TEST(Dissipation, NormalDampingTakesEnergyAndLedgerCloses) {
  const PairResult r = square_pair(2e4, 0.0, 100.0, 0.0);
  EXPECT_GT(r.E_diss, 0.05 * r.K0);
  EXPECT_LT(r.K1, r.K0 - 0.05 * r.K0);
  EXPECT_NEAR(r.K1 + r.E_diss, r.K0, 1e-3 * r.K0);
  EXPECT_FALSE(r.attractive);
}

TEST(Dissipation, FrictionTakesEnergyFromSlip) {
  const PairResult r = square_pair(0.0, 0.5, 100.0, 50.0);
  EXPECT_GT(r.E_diss, 0.01 * r.K0);
  EXPECT_NEAR(r.K1 + r.E_diss, r.K0, 2e-3 * r.K0);
}

TEST(Dissipation, FrictionInCollisionsKeepsTheLedgerAtTheDefaultStep) {
  // Discs with mu = 0.3 at the default c_dt, gentle and violent. The viscous part of the
  // regularised friction (mu F_n / v_slip) is stiff where F_n is large; uncapped it made
  // the explicit step gain energy (ledger errors of 9 % at R = 4, a blow-up at R = 15).
  for (const double v0 : {200.0, 2000.0}) {
    SCOPED_TRACE("v0 = " + std::to_string(v0));
    RunConfig c;
    c.collision.R_A = 4.0;
    c.collision.v0 = v0;
    c.material.mu = 0.3;
    Collision col(c);
    const RunResult r = col.run();
    EXPECT_LT(r.max_rel_error, 2e-3);
    EXPECT_GT(r.final_energy.E_diss_contact, 0.0);  // friction took something
  }
}

}  // namespace
}  // namespace fragsim
