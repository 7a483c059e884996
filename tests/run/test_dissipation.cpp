// Optional normal damping and Coulomb friction (MODEL.md section 4): off by default; when
// on, what they take goes to E_diss and the ledger still closes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"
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
    Simulation col(c);
    const RunResult r = col.run();
    EXPECT_LT(r.max_rel_error, 2e-3);
    EXPECT_GT(r.final_energy.E_diss_contact, 0.0);  // friction took something
  }
}

TEST(Dissipation, ContactAndRelaxationDampingHaveSeparateLedgerEntries) {
  // MODEL.md section 9: E_diss = E_diss_contact (contact damping and friction) + E_diss_relax
  // (the relaxation damping of section 7), each in its own entry.
  // (1) Friction alone, no relaxation: all that is dissipated is in the contact entry, and it
  // is what the mechanical energy lost (K0 = K + U_c + E_diss_contact, up to Verlet's error).
  {
    static const BodyGeometry one = scenes::square_row(1);
    MaterialDef m = scenes::unbreakable();
    m.mu = 0.5;
    const BodyPlacement p[] = {{&one, {0.0, 0.0}, {0.0, 0.0}}, {&one, {1.001, 0.2}, {-100.0, 50.0}}};
    World w(p, m);
    w.set_dt(0.02 * w.dt_estimate());
    w.compute_forces();
    const double K0 = w.kinetic_energy();
    bool touched = false;
    for (int s = 0; s < 2000000 && !(touched && w.contacts.empty()); ++s) {
      w.step();
      touched = touched || !w.contacts.empty();
    }
    ASSERT_TRUE(touched);
    EXPECT_EQ(w.E_diss_relax, 0.0);
    EXPECT_GT(w.E_diss_contact, 0.01 * K0);
    EXPECT_EQ(w.E_diss(), w.E_diss_contact);
    EXPECT_NEAR(w.kinetic_energy() + w.U_contacts + w.E_diss_contact, K0, 2e-3 * K0);
    const EnergySample l = w.ledger(K0);
    EXPECT_EQ(l.E_diss_contact, w.E_diss_contact);
    EXPECT_EQ(l.E_diss_relax, 0.0);
  }
  // (2) Relaxation damping alone, on a free vibrating row (no contact pass): exactly the kinetic
  // energy it removes goes to the relaxation entry, nothing to the contact entry.
  {
    static const BodyGeometry row = scenes::rect_row(3, 0.7, 0.5);
    MaterialDef m = scenes::unbreakable(scenes::scaled_material());
    m.mu = 0.5;  // friction and damping on: they act only in contacts, and none is evaluated
    m.gamma_n = 1e3;
    const BodyPlacement p[] = {{&row, {0.0, 0.0}, {0.0, 0.0}}};
    World w(p, m);
    w.set_dt(0.1 * w.dt_estimate());
    w.poly.vx = {3.0, -1.0, 0.5};
    w.poly.vy = {0.2, 1.0, -2.0};
    w.poly.w = {4.0, -3.0, 1.0};
    const std::vector<std::int32_t> label(3, 0);
    const double K0 = w.kinetic_energy();
    w.damp_internal(label, 1, 0.5);
    const double K1 = w.kinetic_energy();
    EXPECT_LT(K1, K0);
    EXPECT_NEAR(w.E_diss_relax, K0 - K1, 1e-12 * K0);
    EXPECT_EQ(w.E_diss_contact, 0.0);
    EXPECT_EQ(w.E_diss(), w.E_diss_relax);
  }
  // (3) Whole runs of R = 4 cm discs at v0 = 2000 cm/s: with friction and the default
  // (damped) end both entries fill and add up to E_diss; undamped, the relaxation entry stays
  // 0; damped without friction, the contact entry stays 0.
  auto run = [](double mu, const char* relax) {
    RunConfig c;
    c.collision.R_A = 4.0;
    c.collision.v0 = 2000.0;
    c.material.mu = mu;
    c.run.relax = relax;
    if (std::string(relax) == "none") c.run.t_cap = 6.0 * 2.0 * 4.0 / std::sqrt(c.material.Y_b / c.material.rho);
    Simulation col(c);
    return col.run();
  };
  const RunResult both = run(0.3, "damped");
  EXPECT_GT(both.final_energy.E_diss_contact, 0.0);
  EXPECT_GT(both.final_energy.E_diss_relax, 0.0);
  EXPECT_NEAR(both.final_energy.E_diss, both.final_energy.E_diss_contact + both.final_energy.E_diss_relax,
              1e-14 * both.E_0);
  const RunResult friction_only = run(0.3, "none");
  EXPECT_GT(friction_only.final_energy.E_diss_contact, 0.0);
  EXPECT_EQ(friction_only.final_energy.E_diss_relax, 0.0);
  const RunResult relax_only = run(0.0, "damped");
  EXPECT_EQ(relax_only.final_energy.E_diss_contact, 0.0);
  EXPECT_GT(relax_only.final_energy.E_diss_relax, 0.0);
}

}  // namespace
}  // namespace fragsim
