// The set-ups (src/setup/, docs/EXPERIMENTS.md) run through the whole Simulation: each one
// conserves momentum (the wall's: with the impulse it took), closes its ledger, and its
// fragments add up to its bodies, on gentle, violent and oblique cases.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "fragsim/config/config.hpp"
#include "fragsim/run/run.hpp"
#include "run/world_access.hpp"
#include "setup/setup.hpp"

namespace fragsim {
namespace {

struct Momentum {
  double x = 0.0, y = 0.0, M = 0.0;
};

Momentum momentum(const World& w) {
  Momentum p;
  for (std::size_t k = 0; k < w.poly.size(); ++k) {
    p.x += w.poly.m[k] * w.poly.vx[k];
    p.y += w.poly.m[k] * w.poly.vy[k];
    p.M += w.poly.m[k];
  }
  return p;
}

struct Case {
  const char* name;
  std::vector<std::string> set;  // overrides
};

void PrintTo(const Case& k, std::ostream* os) { *os << k.name; }

RunConfig config_of(const Case& k) {
  RunConfig c;
  c.collision.R_A = 4.0;
  apply_overrides(c, k.set);
  return c;
}

const Case kCases[] = {
    {"wall_gentle", {"setup.kind=wall", "collision.v0=500"}},
    {"wall_gentle_undamped", {"setup.kind=wall", "collision.v0=500", "run.relax=none"}},
    {"wall_violent", {"setup.kind=wall", "collision.v0=6000"}},
    {"wall_oblique60", {"setup.kind=wall", "collision.v0=3000", "wall.alpha_deg=60"}},
    {"explosion_gentle", {"setup.kind=explosion", "collision.v0=1000", "explosion.r0_rel=0.5"}},
    {"explosion_violent", {"setup.kind=explosion", "collision.v0=8000", "explosion.r0_rel=0.5"}},
    {"projectile_gentle", {"setup.kind=projectile", "collision.R_B_rel=0.5", "collision.v0=1000"}},
    {"projectile_violent", {"setup.kind=projectile", "collision.R_B_rel=0.5", "collision.v0=8000"}},
    {"projectile_oblique_soft",
     {"setup.kind=projectile", "collision.R_B_rel=0.5", "collision.v0=5000", "projectile.alpha_deg=40",
      "projectile.x_hit=-3", "projectile.rigid=false"}},
    {"collision_unequal_offcentre", {"collision.R_B_rel=0.5", "collision.b_rel=0.5", "collision.v0=4000"}},
};

class SetupRun : public ::testing::TestWithParam<Case> {};

TEST_P(SetupRun, ConservesMomentumClosesItsLedgerAndItsFragmentsAddUp) {
  const Case& k = GetParam();
  const RunConfig cfg = config_of(k);
  Simulation col(cfg);
  World& w = world_of(col);
  const Momentum p0 = momentum(w);
  const double v0 = cfg.collision.v0;
  const double scale = p0.M * v0;  // a momentum the size of the set-up's
  EXPECT_NEAR(col.E_0(), 0.5 * col.effective_mass() * v0 * v0, 1e-12 * col.E_0()) << k.name;

  const RunResult r = col.run();
  const Momentum p1 = momentum(w);
  // Every force is a pair force or the wall's; the relaxation keeps each fragment's momentum.
  EXPECT_NEAR(p1.x + r.wall_impulse_x, p0.x, 1e-9 * scale) << k.name;
  EXPECT_NEAR(p1.y + r.wall_impulse_y, p0.y, 1e-9 * scale) << k.name;
  // The explosion starts with a jump of velocity v0 across r_0, between bonded polygons: its
  // first steps carry a second-order error of a few 1e-3 at c_dt = 0.3 (see
  // Setup.TheExplosionsLedgerErrorIsSecondOrderInDt); the others stay within the collisions' 2e-3.
  EXPECT_LT(r.max_rel_error, cfg.setup.kind == "explosion" ? 5e-3 : 2e-3) << k.name;
  EXPECT_TRUE(r.end.rule == "relaxed" || r.end.rule == "quiet") << k.name << ": ended by " << r.end.rule;
  EXPECT_GE(r.first_contact, 0.0) << k.name << ": the bodies never engaged";

  double mass = 0.0;
  for (const Fragment& f : r.fragments) mass += f.mass;
  EXPECT_NEAR(mass, col.total_mass(), 1e-12 * col.total_mass()) << k.name;
  EXPECT_EQ(r.setup, cfg.setup.kind);

  if (cfg.setup.kind == "wall") {
    // A frictionless wall pushes along its normal (x) only, and does no work.
    EXPECT_NEAR(r.wall_impulse_y, 0.0, 1e-12 * scale) << k.name;
    EXPECT_GT(r.wall_impulse_x, 0.5 * p0.x) << k.name << ": the disc pushed the wall";
    EXPECT_NEAR(p1.y, p0.y, 1e-9 * scale) << k.name << ": momentum along the wall";
  } else {
    EXPECT_EQ(r.wall_impulse_x, 0.0);
    EXPECT_EQ(r.wall_impulse_y, 0.0);
  }
  if (std::string(k.name).rfind("wall_gentle", 0) == 0) {
    EXPECT_EQ(r.E_R, 0.0) << "the gentle case must not break (or it tests a different thing)";
    // The collision phase waits until the disc has left the wall: a gentle rebound gives back
    // nearly all of E_0 as motion (the end rule alone stopped it at its deepest point, with
    // 0.29 E_0 left as motion and the rest in the contact). A small disc is rough on the scale
    // of a: the wall's push off its centre line spins it, so part of that motion is rotation.
    EXPECT_LT(p1.x, 0.0) << "the disc rebounds";
    EXPECT_GT(r.final_energy.K, 0.95 * r.E_0) << "the rebound gives back the energy";
  }
  if (cfg.setup.kind == "explosion") {
    EXPECT_NEAR(p0.x, 0.0, 1e-12 * scale);
    EXPECT_NEAR(p0.y, 0.0, 1e-12 * scale);
  }
  if (cfg.setup.kind == "projectile" && cfg.projectile.rigid) {
    EXPECT_EQ(r.broken_B, 0u) << "a rigid projectile's beams never break";
    EXPECT_EQ(r.N_c_breakable, r.N_c_A);
  }
  if (std::string(k.name).find("violent") != std::string::npos) {
    EXPECT_GT(r.fragments.size(), 3u) << k.name << ": the violent case must fragment";
  }
}

INSTANTIATE_TEST_SUITE_P(AllSetups, SetupRun, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(Setup, TheCollisionIsTheDefaultAndRelativeKeysGiveTheSameDiscs) {
  RunConfig a;
  a.collision.R_A = 4.0;
  a.collision.R_B = 2.0;
  a.collision.b = 1.5;
  RunConfig b;
  b.collision.R_A = 4.0;
  b.collision.R_B_rel = 0.5;
  b.collision.b_rel = 1.5 / 6.0;
  EXPECT_EQ(a.setup.kind, "collision");
  Simulation ca(a), cb(b);
  EXPECT_EQ(ca.polygons_of(1), cb.polygons_of(1));
  EXPECT_EQ(ca.E_0(), cb.E_0());
  const World& wa = world_of(ca);
  const World& wb = world_of(cb);
  ASSERT_EQ(wa.poly.size(), wb.poly.size());
  for (std::size_t k = 0; k < wa.poly.size(); ++k) {
    EXPECT_NEAR(wa.poly.x[k], wb.poly.x[k], 1e-12);
    EXPECT_NEAR(wa.poly.y[k], wb.poly.y[k], 1e-12);
  }
}

TEST_P(SetupRun, ItsExtentIsThatOfTheBodiesItBuilds) {
  // The resource estimate and the outputs ask the set-up for its extent and title before
  // anything is built: the size is the plan's, the area that of the polygons it cuts (the
  // lattice's cells along the rim are clipped, so within a few per cent at R = 4 a).
  const Case& k = GetParam();
  const RunConfig cfg = config_of(k);
  const auto setup = make_setup(cfg.setup.kind);
  const SetupExtent x = setup->extent(cfg);
  const SetupPlan p = setup->plan(cfg);
  EXPECT_EQ(x.size, p.size) << k.name;
  double area = 0.0, cells = 0.0;
  for (const BodyGeometry& g : p.bodies) {
    for (const Cell& c : g.cells) area += c.area;
    cells += static_cast<double>(g.cells.size());
  }
  EXPECT_NEAR(x.area, area, 0.06 * area) << k.name;
  EXPECT_GT(x.lattice_cells, cells) << k.name;
  const std::string title = setup->title(cfg);
  EXPECT_NE(title.find("v0 = " + std::to_string(static_cast<int>(cfg.collision.v0)) + " cm/s"), std::string::npos)
      << k.name << ": " << title;
  if (cfg.setup.kind != "collision") {
    EXPECT_NE(title.find(cfg.setup.kind), std::string::npos) << title;
  }
}

TEST(Setup, TheSpeedSetsEnergyAsTheSquareForEverySetup) {
  for (const char* kind : {"collision", "wall", "explosion", "projectile"}) {
    RunConfig c;
    c.collision.R_A = 4.0;
    c.setup.kind = kind;
    Simulation col(c);
    col.set_speed(1000.0);
    const double E1 = col.E_0(), M1 = col.effective_mass();
    col.set_speed(3000.0);
    EXPECT_NEAR(col.E_0(), 9.0 * E1, 1e-12 * col.E_0()) << kind;
    EXPECT_NEAR(col.effective_mass(), M1, 1e-12 * M1) << kind;
    EXPECT_GT(E1, 0.0) << kind;
  }
}

TEST(Setup, TheExplosionsLedgerErrorIsSecondOrderInDt) {
  double e[2] = {0.0, 0.0};
  for (int h = 0; h < 2; ++h) {
    RunConfig c;
    c.collision.R_A = 4.0;
    c.collision.v0 = 3000.0;
    c.setup.kind = "explosion";
    c.explosion.r0_rel = 0.5;
    c.run.c_dt = h == 0 ? 0.3 : 0.15;
    Simulation col(c);
    e[h] = col.run().max_rel_error;
  }
  EXPECT_GT(e[1], 0.0);
  EXPECT_LT(e[1], 0.4 * e[0]) << "halving dt should quarter the error: " << e[0] << " -> " << e[1];
}

TEST(Setup, TheExplosionMovesOnlyTheChargeOutward) {
  RunConfig c;
  c.collision.R_A = 5.0;
  c.collision.v0 = 1000.0;
  c.setup.kind = "explosion";
  c.explosion.r0_rel = 0.4;
  Simulation col(c);
  const World& w = world_of(col);
  int moving = 0, outward = 0;
  for (std::size_t k = 0; k < w.poly.size(); ++k) {
    const double r = std::hypot(w.poly.x[k], w.poly.y[k]);
    const double v = std::hypot(w.poly.vx[k], w.poly.vy[k]);
    if (r > 2.0) {
      EXPECT_EQ(v, 0.0) << "polygon " << k << " outside r_0 moves";
      continue;
    }
    ++moving;
    outward += w.poly.vx[k] * w.poly.x[k] + w.poly.vy[k] * w.poly.y[k] > 0.0;
    EXPECT_LT(v, 1.2 * 1000.0);
  }
  EXPECT_GE(moving, 8);
  EXPECT_GE(outward, moving - 1);  // the polygon at the centre may be pushed in by the mean's removal
}

TEST(Setup, TheProjectileStartsAboveTheBlockAtTheGapAndMovesAlongItsAngle) {
  RunConfig c;
  c.collision.R_A = 4.0;
  c.collision.R_B_rel = 0.5;
  c.collision.v0 = 2000.0;
  c.setup.kind = "projectile";
  c.projectile.alpha_deg = 30.0;
  Simulation col(c);
  const World& w = world_of(col);
  double top = -1e9, low = 1e9;
  for (std::size_t k = 0; k < w.poly.size(); ++k) {
    if (w.poly.body[k] == 0) {
      EXPECT_EQ(w.poly.vx[k], 0.0);
      top = std::max(top, w.poly.y[k]);
    } else {
      EXPECT_NEAR(w.poly.vx[k], 2000.0 * 0.5, 1e-9);
      EXPECT_NEAR(w.poly.vy[k], -2000.0 * std::sqrt(3.0) / 2.0, 1e-9);
      low = std::min(low, w.poly.y[k]);
    }
  }
  EXPECT_GT(low, top) << "the projectile starts inside the block";
  EXPECT_LT(low - top, 2.0 * 2.0 + 2.0) << "the projectile starts far from the block";
}

void expect_config_error(const std::vector<std::string>& set, const std::string& names) {
  RunConfig c;
  c.collision.R_A = 4.0;
  try {
    apply_overrides(c, set);
    Simulation col(c);
    ADD_FAILURE() << "no error for " << set.back();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(Setup, BadInputNamesTheKey) {
  expect_config_error({"setup.kind=explosion", "explosion.r0_rel=1.5"}, "explosion.r0_rel = 1.5 is out of range");
  expect_config_error({"setup.kind=explosion", "explosion.r0_rel=0.01"}, "explosion.r0_rel = 0.01");
  expect_config_error({"setup.kind=wall", "wall.alpha_deg=90"}, "wall.alpha_deg = 90");
  expect_config_error({"wall.alpha_deg=30"}, "setup.kind = \"collision\", which does not read [wall]");
  expect_config_error({"setup.kind=projectile", "projectile.x_hit=9"}, "projectile.x_hit = 9");
  expect_config_error({"setup.kind=projectile", "collision.gap_rel=-1"}, "collision.gap_rel = -1 is out of range");
  expect_config_error({"setup.kind=wall", "collision.gap_rel=0"}, "collision.gap_rel = 0 is out of range");
  expect_config_error({"collision.b=1", "collision.b_rel=0.5"}, "are both set");
  expect_config_error({"collision.R_B=1", "collision.R_B_rel=0.5"}, "are both set");
  expect_config_error({"setup.kind=cannon"}, "setup.kind");
}

}  // namespace
}  // namespace fragsim
