// Whole collisions of small discs (MODEL.md 6-9): rebound below the damage threshold,
// breaking and a closed energy ledger above it, fragments that add up, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "run/world_access.hpp"
#include "analysis/fragments.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/output/outputs.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

/// Speeds in the tests are fractions of the elastic wave speed c = sqrt(Y_b / rho), so
/// that they keep their meaning when the default material changes.
double wave_speed() { return std::sqrt(MaterialDef{}.Y_b / MaterialDef{}.rho); }

RunConfig small_collision(double R, double v0, std::uint64_t seed = 1) {
  RunConfig c;
  c.collision.R_A = R;
  c.collision.v0 = v0;
  c.collision.seed = seed;
  return c;
}

TEST(Collision, BelowDamageThresholdDiscsReboundIntact) {
  // R = 5 cm discs (seed 1) break no beam at v0 = 800 cm/s = 0.010 c and 3 at 1200 cm/s
  // (fragsim run, 2026-12-17); at 0.0018 c, far below, they bounce off intact.
  // Undamped (relax = "none"), so that the rebound is the elastic one.
  // The quiet time is long enough for the rebound to finish: at this speed the rough
  // surfaces meet corner on edge and the soft contact lasts about 25 wave crossings (the
  // default quiet time, one crossing, ends the undamped run while they are pressed together).
  RunConfig cfg = small_collision(5.0, 0.0018 * wave_speed());
  cfg.run.relax = "none";
  cfg.run.t_quiet = 45.0 * 2.0 * 5.0 / wave_speed();
  cfg.run.t_cap = 60.0 * 2.0 * 5.0 / wave_speed();
  Simulation col(cfg);
  const RunResult r = col.run();
  EXPECT_TRUE(r.relaxed);
  EXPECT_EQ(r.end.rule, "quiet");
  EXPECT_GE(r.first_contact, 0.0);
  EXPECT_EQ(r.broken_A + r.broken_B, 0u);
  EXPECT_EQ(r.E_R, 0.0);
  ASSERT_EQ(r.fragments.size(), 2u);
  // A rebound: the two discs now move apart (relative velocity along their separation > 0).
  const Fragment& a = r.fragments[0].body == 0 ? r.fragments[0] : r.fragments[1];
  const Fragment& b = r.fragments[0].body == 0 ? r.fragments[1] : r.fragments[0];
  EXPECT_GT((b.vx - a.vx) * (b.cx - a.cx) + (b.vy - a.vy) * (b.cy - a.cy), 0.0);
  // Without breaking nothing leaves the mechanical energy: the ledger closes tightly.
  EXPECT_LT(r.max_rel_error, 1e-4);
}

TEST(Collision, DampedGentleCollisionEndsWhileTheDiscsStillTouch) {
  // The default end of a run: the same gentle impact ends by the relaxation rule long before
  // the cap, and no contact between the pieces keeps it going (MODEL.md section 7).
  Simulation col(small_collision(5.0, 0.0018 * wave_speed()));
  const RunResult r = col.run();
  EXPECT_EQ(r.relax, "damped");
  EXPECT_EQ(r.phase1.rule, "quiet");
  EXPECT_EQ(r.end.rule, "relaxed");
  EXPECT_LT(r.t_sim, 0.25 * r.t_cap);
  EXPECT_GT(r.final_energy.E_diss_relax, 0.0);
  EXPECT_TRUE(world_of(col).bodies_touch);  // the discs are pressed together at the end
  EXPECT_LT(world_of(col).U_beams + world_of(col).U_contacts, 1e-3 * r.E_0);
  EXPECT_LT(r.max_rel_error, 1e-4);
}

/// A collision of unbreakable discs, undamped, for a fixed number of wave crossings.
RunResult elastic_collision(double R_A, double R_B, double b, double v0_over_c, double c_dt, double crossings) {
  RunConfig cfg = small_collision(R_A, v0_over_c * wave_speed());
  cfg.collision.R_B = R_B;
  cfg.collision.b = b;
  cfg.material.t_eps = 1e9;
  cfg.material.t_theta_deg = 1e9;
  cfg.run.relax = "none";
  cfg.run.c_dt = c_dt;
  cfg.run.t_quiet = 1.0;  // longer than the cap: only the cap ends the run
  cfg.run.t_cap = crossings * 2.0 * std::max(R_A, R_B) / wave_speed();
  cfg.run.sample_every = 1;
  Simulation col(cfg);
  return col.run();
}

struct ElasticCase {
  const char* name;
  double R_A, R_B, b, v0_over_c;
};

TEST(Collision, ElasticCollisionsConserveEnergyAndConvergeInDt) {
  // Hard and gentle, head-on, off-centre with unequal discs, grazing: without breaking the
  // total energy stays within 1e-3 E_0 at every step at the default time step, and the
  // largest error falls about fourfold each time dt is halved (second order, no floor).
  for (const ElasticCase& k : {ElasticCase{"hard head-on", 5.0, 5.0, 0.0, 0.03},
                               ElasticCase{"gentle head-on", 5.0, 5.0, 0.0, 0.002},
                               ElasticCase{"off-centre, R_B = 3", 5.0, 3.0, 3.0, 0.03},
                               ElasticCase{"grazing", 4.0, 4.0, 7.0, 0.03}}) {
    double e[3];
    for (int h = 0; h < 3; ++h) {
      const RunResult r = elastic_collision(k.R_A, k.R_B, k.b, k.v0_over_c, 0.1 / (1 << h), 4.0);
      ASSERT_GE(r.first_contact, 0.0) << k.name;
      EXPECT_EQ(r.E_R, 0.0) << k.name;
      e[h] = r.max_rel_error;
    }
    std::printf("[elastic %s] largest ledger error at c_dt 0.1, 0.05, 0.025: %.3e %.3e %.3e\n", k.name, e[0], e[1],
                e[2]);
    EXPECT_LT(e[0], 1e-3) << k.name;
    EXPECT_GT(e[0] / e[1], 2.5) << k.name;
    EXPECT_GT(e[1] / e[2], 2.5) << k.name;
    EXPECT_GT(e[0] / e[2], 10.0) << k.name;
  }
}

TEST(Collision, FragmentingLedgerClosesAndConvergesInDt) {
  // R = 10 cm discs at v0 = 1423 cm/s (eta about 0.5): the ledger closes to 2e-3 E_0, at the
  // end and at its worst, by default, and the worst error falls when dt is halved.
  RunConfig cfg = small_collision(10.0, 1423.0);
  cfg.run.sample_every = 1;
  Simulation col(cfg);
  const RunResult r = col.run();
  EXPECT_GT(r.broken_A + r.broken_B, 50u);
  EXPECT_LT(std::fabs(r.final_energy.error()), 2e-3 * r.E_0);
  EXPECT_LT(r.max_rel_error, 2e-3);
  EXPECT_EQ(r.contained_contacts, 0u);
  // The same event undamped over 8 wave crossings, at dt and dt / 2.
  double e[2];
  for (int h = 0; h < 2; ++h) {
    RunConfig c = cfg;
    c.run.relax = "none";
    c.run.t_quiet = 1.0;
    c.run.t_cap = 8.0 * r.wave_time;
    c.run.c_dt = 0.1 / (1 << h);
    Simulation run(c);
    const RunResult q = run.run();
    EXPECT_GT(q.broken_A + q.broken_B, 50u);
    e[h] = q.max_rel_error;
  }
  std::printf("[fragmenting R = 10] largest ledger error at c_dt 0.1, 0.05: %.3e %.3e\n", e[0], e[1]);
  EXPECT_LT(e[0], 2e-3);
  EXPECT_GT(e[0] / e[1], 2.5);
}

TEST(Collision, MomentaOfOffCentreUnequalBreakingCollisions) {
  // b != 0, R_B != R_A, breaking, and the relaxation damping: the total momentum and the
  // angular momentum about the origin stay what they were at the start.
  for (const double b : {0.0, 2.5, 5.5}) {
    RunConfig cfg = small_collision(5.0, 0.03 * wave_speed(), 3);
    cfg.collision.R_B = 3.5;
    cfg.collision.b = b;
    Simulation col(cfg);
    const scenes::Momenta m0 = scenes::momenta(world_of(col));
    const RunResult r = col.run();
    const scenes::Momenta m1 = scenes::momenta(world_of(col));
    EXPECT_GT(r.broken_A + r.broken_B, 0u) << b;
    EXPECT_GT(r.final_energy.E_diss_relax, 0.0) << b;
    EXPECT_NEAR(m1.px, m0.px, 1e-10 * m0.scale_p) << b;
    EXPECT_NEAR(m1.py, m0.py, 1e-10 * m0.scale_p) << b;
    EXPECT_NEAR(m1.L, m0.L, 1e-10 * m0.scale_L) << b;
    EXPECT_LT(r.max_rel_error, 2e-3) << b;
  }
}

TEST(Collision, EachEndRuleEndsTheRunItNames) {
  // The collision phase ends at t_1 when breaks keep coming; the relaxation phase then ends
  // the run; with relax = "none" and no quiet end only the cap does. The summary records
  // each phase's end, and phase-2 breaks add up.
  RunConfig cfg = small_collision(5.0, 0.03 * wave_speed(), 2);
  const double wave = 2.0 * 5.0 / wave_speed();
  cfg.run.t_quiet = 0.5 * wave;
  cfg.run.t_1 = 1.5 * wave;  // during the impact: breaks are still coming
  Simulation col(cfg);
  const RunResult r = col.run();
  EXPECT_EQ(r.phase1.rule, "t_1");
  EXPECT_NEAR(r.phase1.time, cfg.run.t_1, 2.0 * r.dt);
  EXPECT_EQ(r.end.rule, "relaxed");
  EXPECT_GT(r.end.time, r.phase1.time);
  EXPECT_EQ(r.phase1.broken + r.breaks_phase2, r.broken_A + r.broken_B);
  EXPECT_EQ(r.end.broken, r.broken_A + r.broken_B);
  EXPECT_EQ(r.end.fragments, r.fragments.size());
  EXPECT_NEAR(r.end.E_R, r.E_R, 1e-12 * r.E_R);
  EXPECT_LE(r.phase1.E_R, r.end.E_R);

  // t_1 = 0: the collision phase's latest end is run.t_1_crossings wave crossings, the same run.
  RunConfig in_crossings = cfg;
  in_crossings.run.t_1 = 0.0;
  in_crossings.run.t_1_crossings = 1.5;
  Simulation by_crossings(in_crossings);
  EXPECT_NEAR(by_crossings.t_1(), cfg.run.t_1, 1e-12 * cfg.run.t_1);
  const RunResult rc = by_crossings.run();
  EXPECT_EQ(rc.phase1.rule, "t_1");
  EXPECT_EQ(rc.steps, r.steps);
  EXPECT_EQ(rc.E_R, r.E_R);

  RunConfig none = cfg;
  none.run.relax = "none";
  none.run.t_quiet = 1.0;
  none.run.t_cap = 3.0 * wave;
  Simulation capped(none);
  const RunResult c = capped.run();
  EXPECT_EQ(c.end.rule, "time cap");
  EXPECT_FALSE(c.relaxed);
  EXPECT_EQ(c.phase1.rule, "time cap");
  EXPECT_EQ(c.breaks_phase2, 0u);
  EXPECT_EQ(c.final_energy.E_diss_relax, 0.0);
  EXPECT_NEAR(c.t_sim, none.run.t_cap, 2.0 * c.dt);
}

TEST(Collision, WellAboveThresholdBeamsBreakAndLedgerCloses) {
  Simulation col(small_collision(5.0, 0.03 * wave_speed()));
  const RunResult r = col.run();
  EXPECT_GT(r.broken_A + r.broken_B, 10u);
  EXPECT_GT(r.E_R, 0.0);
  // The ledger closes to 2e-3 of E_0, at the end and at its worst.
  EXPECT_LT(std::fabs(r.final_energy.error()), 2e-3 * r.E_0);
  EXPECT_LT(r.max_rel_error, 2e-3);
  EXPECT_TRUE(r.relaxed);
  // E_R equals the sum of the recorded breaks.
  double sum = 0.0;
  for (const BreakRecord& b : r.breaks) sum += b.U;
  EXPECT_NEAR(sum, r.E_R, 1e-9 * r.E_R);
  // Fragment masses add up to M_A + M_B, and each body's fragments to its mass.
  double mA = 0.0, mB = 0.0;
  std::uint32_t polys = 0;
  for (const Fragment& f : r.fragments) {
    (f.body == 0 ? mA : mB) += f.mass;
    polys += f.polygons;
  }
  EXPECT_NEAR(mA + mB, r.M_A + r.M_B, 1e-12 * (r.M_A + r.M_B));
  EXPECT_NEAR(mA, r.M_A, 1e-12 * r.M_A);
  EXPECT_NEAR(mB, r.M_B, 1e-12 * r.M_B);
  EXPECT_EQ(polys, r.polygons_A + r.polygons_B);
  EXPECT_GT(r.fragments.size(), 2u);
}

TEST(Collision, FragmentsAreTheComponentsOfTheIntactBeams) {
  // MODEL.md section 8, recomputed here by a flood fill over the intact beams of the final
  // state: every fragment of the result is one such component (one body only, as beams never
  // join the discs), with its mass, polygon count, centre of mass, velocity and kinetic
  // energy, and they come heaviest first.
  Simulation col(small_collision(5.0, 0.05 * wave_speed(), 4));
  const RunResult r = col.run();
  const World& w = world_of(col);
  const Polygons& P = w.poly;
  ASSERT_GT(r.fragments.size(), 5u);
  std::vector<std::vector<std::uint32_t>> nb(P.size());
  for (std::size_t b = 0; b < w.beams.size(); ++b) {
    nb[w.beams.i[b]].push_back(w.beams.j[b]);
    nb[w.beams.j[b]].push_back(w.beams.i[b]);
  }
  std::vector<int> seen(P.size(), 0);
  std::vector<Fragment> mine;
  for (std::uint32_t s = 0; s < P.size(); ++s) {
    if (seen[s]) continue;
    std::vector<std::uint32_t> stack{s}, members;
    seen[s] = 1;
    while (!stack.empty()) {
      const std::uint32_t k = stack.back();
      stack.pop_back();
      members.push_back(k);
      for (const std::uint32_t j : nb[k])
        if (!seen[j]) seen[j] = 1, stack.push_back(j);
    }
    Fragment f;
    f.body = P.body[s];
    for (const std::uint32_t k : members) {
      EXPECT_EQ(P.body[k], P.body[s]) << "a fragment mixes the bodies";
      f.mass += P.m[k];
      f.cx += P.m[k] * P.x[k];
      f.cy += P.m[k] * P.y[k];
      f.vx += P.m[k] * P.vx[k];
      f.vy += P.m[k] * P.vy[k];
      f.kinetic += 0.5 * (P.m[k] * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k]);
    }
    f.polygons = static_cast<std::uint32_t>(members.size());
    f.cx /= f.mass;
    f.cy /= f.mass;
    f.vx /= f.mass;
    f.vy /= f.mass;
    mine.push_back(f);
  }
  ASSERT_EQ(mine.size(), r.fragments.size());
  for (std::size_t k = 1; k < r.fragments.size(); ++k) EXPECT_GE(r.fragments[k - 1].mass, r.fragments[k].mass);
  // Match each fragment of the result to the component with its polygon count and centre.
  std::vector<int> used(mine.size(), 0);
  for (const Fragment& f : r.fragments) {
    bool found = false;
    for (std::size_t q = 0; q < mine.size() && !found; ++q) {
      const Fragment& g = mine[q];
      if (used[q] || g.polygons != f.polygons || std::hypot(g.cx - f.cx, g.cy - f.cy) > 1e-9) continue;
      used[q] = 1;
      found = true;
      EXPECT_EQ(f.body, g.body);
      EXPECT_NEAR(f.mass, g.mass, 1e-12 * g.mass);
      EXPECT_NEAR(f.vx, g.vx, 1e-9 * (std::fabs(g.vx) + std::fabs(g.vy) + 1.0));
      EXPECT_NEAR(f.vy, g.vy, 1e-9 * (std::fabs(g.vx) + std::fabs(g.vy) + 1.0));
      EXPECT_NEAR(f.kinetic, g.kinetic, 1e-12 * g.kinetic + 1e-300);
    }
    EXPECT_TRUE(found) << "fragment of " << f.polygons << " polygons at (" << f.cx << ", " << f.cy << ")";
  }
}

TEST(Collision, EveryPolygonStartsWithoutSpinAtItsDiscsVelocity) {
  // MODEL.md section 6: the discs move rigidly at (+v0, 0) and (-v0, 0); no polygon spins or
  // is turned, also after set_speed.
  RunConfig cfg = small_collision(4.0, 700.0, 5);
  cfg.collision.R_B = 3.0;
  cfg.collision.b = 1.5;
  Simulation col(cfg);
  for (const double v0 : {700.0, 1300.0}) {
    if (v0 != 700.0) col.set_speed(v0);
    const Polygons& P = world_of(col).poly;
    for (std::size_t k = 0; k < P.size(); ++k) {
      EXPECT_EQ(P.w[k], 0.0) << k;
      EXPECT_EQ(P.phi[k], 0.0) << k;
      EXPECT_EQ(P.vx[k], P.body[k] == 0 ? v0 : -v0) << k;
      EXPECT_EQ(P.vy[k], 0.0) << k;
    }
    EXPECT_NEAR(col.E_0(), 0.5 * col.total_mass() * v0 * v0, 1e-12 * col.E_0());
  }
}

TEST(Collision, LargestLedgerErrorAtGentleMildAndViolentSpeeds) {
  // The ledger of MODEL.md section 9 closes during the whole run, not only at its end: with a
  // sample every step, the largest |error| / E_0 stays below the documented limit 2e-3
  // (docs/MATERIAL.md, "The time step") at the default c_dt, for breaking collisions just
  // above the damage threshold, well above it and far above it, head-on and off-centre with
  // unequal discs. max_rel_error is the largest over the samples, recomputed here. Halving
  // c_dt makes the largest error of the violent run fall (second order: by about 4).
  struct Case {
    const char* name;
    double v0_over_c, R_B, b;
    std::uint64_t seed;
  };
  // Seed 6 breaks its first beams near 0.0103 c (v0 = 800 cm/s: 2 breaks, 600 cm/s: none).
  for (const Case& k : {Case{"gentle", 0.012, 5.0, 0.0, 6}, Case{"mild", 0.03, 5.0, 0.0, 6},
                        Case{"violent", 0.1, 5.0, 0.0, 6}, Case{"violent, unequal, b = 2", 0.1, 3.5, 2.0, 6}}) {
    RunConfig cfg = small_collision(5.0, k.v0_over_c * wave_speed(), k.seed);
    cfg.collision.R_B = k.R_B;
    cfg.collision.b = k.b;
    cfg.run.sample_every = 1;
    Simulation col(cfg);
    const RunResult r = col.run();
    EXPECT_GT(r.broken_A + r.broken_B, 0u) << k.name;
    double worst = 0.0;
    for (const EnergySample& e : r.energy) worst = std::max(worst, std::fabs(e.error()) / r.E_0);
    EXPECT_EQ(r.max_rel_error, worst) << k.name;
    EXPECT_EQ(r.energy.size(), r.steps + 1) << k.name;
    std::printf("[ledger %s] %u breaks, largest error %.3e, final %.3e\n", k.name, r.broken_A + r.broken_B, worst,
                std::fabs(r.final_energy.error()) / r.E_0);
    EXPECT_LT(worst, 2e-3) << k.name;
    EXPECT_LE(std::fabs(r.final_energy.error()) / r.E_0, worst) << k.name;
  }
  // The violent head-on event undamped over 3 wave crossings, at c_dt 0.3 and 0.15.
  double e[2];
  for (int h = 0; h < 2; ++h) {
    RunConfig cfg = small_collision(5.0, 0.1 * wave_speed(), 6);
    cfg.run.sample_every = 1;
    cfg.run.relax = "none";
    cfg.run.t_quiet = 1.0;
    cfg.run.t_cap = 3.0 * 2.0 * 5.0 / wave_speed();
    cfg.run.c_dt = 0.3 / (1 << h);
    Simulation col(cfg);
    e[h] = col.run().max_rel_error;
  }
  std::printf("[ledger violent] largest error at c_dt 0.3, 0.15: %.3e %.3e\n", e[0], e[1]);
  EXPECT_GT(e[0] / e[1], 2.5);
}

/// Adds a rigid spin omega_k about its own centre of mass to every body k of the world.
void spin_bodies(World& w, const double omega[2]) {
  Polygons& P = w.poly;
  double m[2] = {0, 0}, cx[2] = {0, 0}, cy[2] = {0, 0};
  for (std::size_t k = 0; k < P.size(); ++k) {
    m[P.body[k]] += P.m[k];
    cx[P.body[k]] += P.m[k] * P.x[k];
    cy[P.body[k]] += P.m[k] * P.y[k];
  }
  for (std::size_t k = 0; k < P.size(); ++k) {
    const int b = P.body[k];
    P.vx[k] -= omega[b] * (P.y[k] - cy[b] / m[b]);
    P.vy[k] += omega[b] * (P.x[k] - cx[b] / m[b]);
    P.w[k] += omega[b];
  }
}

TEST(Collision, MomentaAndEnergyOfSpinningGlancingFastBreakingCollisions) {
  // Hard cases of MODEL.md section 2 and 4's conservation, all with breaking: unequal discs
  // (R_A = 5, R_B = 3.5 cm), fast (0.08 c), spinning (rim speeds of the order of v0, same and
  // opposite senses), head-on, off-centre and glancing. The world is stepped by hand over two
  // wave crossings after the first contact, then damped (the relaxation of section 7) for
  // 200 steps; at every step the momentum and the angular momentum about the origin stay at
  // their start to 1e-10 of their scale, and the energy (kinetic + stored + released +
  // dissipated) stays within the documented ledger limit 2e-3 of its start.
  struct Case {
    const char* name;
    double b, omega_A, omega_B;  // omega in units of v0 / R_A
  };
  for (const Case& k : {Case{"head-on, counter-spinning", 0.0, 0.5, -0.8},
                        Case{"off-centre, co-spinning", 3.0, 0.7, 0.7},
                        Case{"glancing, spinning", 6.5, -0.6, 1.0}}) {
    const double v0 = 0.08 * wave_speed();
    RunConfig cfg = small_collision(5.0, v0, 7);
    cfg.collision.R_B = 3.5;
    cfg.collision.b = k.b;
    Simulation col(cfg);
    World& w = world_of(col);
    const double omega[2] = {k.omega_A * v0 / 5.0, k.omega_B * v0 / 5.0};
    spin_bodies(w, omega);
    w.compute_forces();
    const scenes::Momenta m0 = scenes::momenta(w);
    const double E0 = scenes::total_energy(w);
    const int crossing = static_cast<int>(col.wave_time() / w.dt);
    double worst_p = 0.0, worst_L = 0.0, worst_E = 0.0;
    bool finite = true;  // std::max would skip a NaN
    int after_contact = -1;
    std::vector<std::int32_t> label;
    for (int s = 0; s < 40 * crossing; ++s) {
      w.step();
      if (after_contact < 0 && w.bodies_touch) after_contact = 0;
      if (after_contact >= 0) ++after_contact;
      if (after_contact > 2 * crossing) {
        // Relaxation: each fragment's relative motion decays.
        const Components c = connected_components(w.poly.size(), w.beams.i, w.beams.j);
        w.damp_internal(c.label, c.count, 0.99);
      }
      const scenes::Momenta m1 = scenes::momenta(w);
      worst_p = std::max({worst_p, std::fabs(m1.px - m0.px) / m0.scale_p, std::fabs(m1.py - m0.py) / m0.scale_p});
      worst_L = std::max(worst_L, std::fabs(m1.L - m0.L) / m0.scale_L);
      worst_E = std::max(worst_E, std::fabs(scenes::total_energy(w) - E0) / E0);
      finite = finite && std::isfinite(m1.px + m1.py + m1.L + scenes::total_energy(w));
      if (after_contact > 2 * crossing + 200) break;
    }
    ASSERT_GT(after_contact, 2 * crossing) << k.name << ": the discs did not meet";
    EXPECT_GT(w.breaks.size(), 0u) << k.name;
    EXPECT_GT(w.E_diss_relax, 0.0) << k.name;
    std::printf("[momenta %s] %zu breaks; largest errors: p %.2e, L %.2e, E %.2e\n", k.name, w.breaks.size(), worst_p,
                worst_L, worst_E);
    EXPECT_TRUE(finite) << k.name;
    EXPECT_LT(worst_p, 1e-10) << k.name;
    EXPECT_LT(worst_L, 1e-10) << k.name;
    EXPECT_LT(worst_E, 2e-3) << k.name;
  }
}

TEST(Collision, SameSeedSameSummaryBitForBit) {
  const RunConfig cfg = small_collision(4.0, 0.022 * wave_speed(), 9);
  Simulation a(cfg), b(cfg);
  const std::string sa = run_summary(cfg, a.run(), false).dump();
  const std::string sb = run_summary(cfg, b.run(), false).dump();
  EXPECT_EQ(sa, sb);
  Simulation c(small_collision(4.0, 0.022 * wave_speed(), 10));
  EXPECT_NE(run_summary(cfg, c.run(), false).dump(), sa);
}

}  // namespace
}  // namespace fragsim

namespace fragsim {
namespace {

TEST(Collision, DiscsStartAtTheRequestedGapWithTheImpactParameter) {
  RunConfig c = small_collision(5.0, 500.0);
  c.collision.b = 3.0;
  c.collision.R_B = 4.0;
  c.collision.gap_rel = 0.2;
  Simulation col(c);
  const World& w = world_of(col);
  const Polygons& P = w.poly;
  // Smallest horizontal distance from a vertex of A to an edge of B along +x (and back).
  double best = INFINITY;
  auto ray = [&](double px, double py, double dir, std::size_t k) {
    for (std::uint32_t v = P.vbeg[k]; v < P.vbeg[k + 1]; ++v) {
      const std::uint32_t u = v + 1 < P.vbeg[k + 1] ? v + 1 : P.vbeg[k];
      const double y0 = P.wy[v], y1 = P.wy[u];
      if (py < std::min(y0, y1) || py > std::max(y0, y1) || y0 == y1) continue;
      const double xq = P.wx[v] + (py - y0) * (P.wx[u] - P.wx[v]) / (y1 - y0);
      if ((xq - px) * dir >= 0) best = std::min(best, (xq - px) * dir);
    }
  };
  for (std::size_t a = 0; a < P.size(); ++a) {
    for (std::size_t b = 0; b < P.size(); ++b) {
      if (P.body[a] != 0 || P.body[b] != 1) continue;
      for (std::uint32_t v = P.vbeg[a]; v < P.vbeg[a + 1]; ++v) ray(P.wx[v], P.wy[v], +1.0, b);
      for (std::uint32_t v = P.vbeg[b]; v < P.vbeg[b + 1]; ++v) ray(P.wx[v], P.wy[v], -1.0, a);
    }
  }
  EXPECT_NEAR(best, 0.2, 1e-9);
  // Centres offset by b perpendicular to the motion; A moves +x, B -x.
  double ya = 0, yb = 0, ma = 0, mb = 0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    (P.body[k] == 0 ? ya : yb) += P.m[k] * P.y[k];
    (P.body[k] == 0 ? ma : mb) += P.m[k];
    EXPECT_EQ(P.vx[k], P.body[k] == 0 ? 500.0 : -500.0);
    EXPECT_EQ(P.vy[k], 0.0);
  }
  EXPECT_NEAR(yb / mb - ya / ma, 3.0, 0.5);  // centroid rule: centres of mass within a cell of b
  EXPECT_NEAR(col.E_0(), 0.5 * (ma + mb) * 500.0 * 500.0, 1e-9 * col.E_0());
  EXPECT_LT(mb, ma);  // R_B = 4 < R_A = 5
}

}  // namespace
}  // namespace fragsim

namespace fragsim {
namespace {

TEST(Collision, GlancingImpactStartsApartAndTouches) {
  // b close to R_A + R_B: the discs meet near their tops; they must start without overlap.
  RunConfig c = small_collision(4.0, 0.02 * wave_speed());
  c.collision.b = 6.5;
  Simulation col(c);
  world_of(col).compute_forces();
  EXPECT_FALSE(world_of(col).bodies_touch);
  RunHooks h;
  const RunResult r = col.run(h);
  EXPECT_GE(r.first_contact, 0.0);  // they do meet
}

}  // namespace
}  // namespace fragsim
