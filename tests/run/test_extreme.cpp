// Extreme but legal set-ups (docs/RELIABILITY.md): each runs correctly (momentum and
// angular momentum kept, fragments adding up to the mass, the ledger closed) or is
// refused with a ConfigError that says why.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "run/world_access.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/config/config.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

double wave_speed() { return std::sqrt(MaterialDef{}.Y_b / MaterialDef{}.rho); }

/// Runs cfg and checks the laws every run must keep; returns the result.
RunResult run_and_check(const RunConfig& cfg, const std::string& what) {
  Simulation col(cfg);
  const scenes::Momenta m0 = scenes::momenta(world_of(col));
  const RunResult r = col.run();
  const scenes::Momenta m1 = scenes::momenta(world_of(col));
  EXPECT_NEAR(m1.px, m0.px, 1e-10 * m0.scale_p) << what;
  EXPECT_NEAR(m1.py, m0.py, 1e-10 * m0.scale_p) << what;
  EXPECT_NEAR(m1.L, m0.L, 1e-10 * m0.scale_L) << what;
  double mass = 0.0;
  for (const Fragment& f : r.fragments) mass += f.mass;
  EXPECT_NEAR(mass, r.M_A + r.M_B, 1e-12 * (r.M_A + r.M_B)) << what;
  EXPECT_TRUE(std::isfinite(r.E_R) && std::isfinite(r.final_energy.K)) << what;
  EXPECT_LT(r.max_rel_error, 2e-3) << what;  // the documented limit (docs/MATERIAL.md)
  return r;
}

TEST(Extreme, NearRegularLatticeWithDegenerateVoronoiVertices) {
  // xi = 1e-3: the sites are almost a square grid, so four sites are nearly co-circular
  // at every lattice vertex and the Voronoi vertices nearly coincide.
  RunConfig c;
  c.lattice.xi = 1e-3;
  c.collision.R_A = 4.0;
  c.collision.v0 = 0.03 * wave_speed();
  const RunResult r = run_and_check(c, "xi = 1e-3");
  EXPECT_GT(r.polygons_A, 40u);
}

TEST(Extreme, DiscsOfAFewPolygons) {
  RunConfig c;
  c.collision.R_A = 1.2;  // a handful of cells of a = 1 cm
  c.collision.v0 = 0.02 * wave_speed();
  Simulation probe(c);
  EXPECT_LE(world_of(probe).poly.size(), 20u);
  run_and_check(c, "R = 1.2 cm");
}

TEST(Extreme, GrazingImpact) {
  RunConfig c;
  c.collision.R_A = 4.0;
  c.collision.b = 0.95 * 8.0;
  c.collision.v0 = 0.03 * wave_speed();
  try {
    run_and_check(c, "b = 0.95 (R_A + R_B)");
  } catch (const ConfigError& e) {
    // The only acceptable refusal: the discs do not meet at this b, and the message says so.
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("collision.b"));
  }
  c.collision.b = 1.2 * 8.0;  // certainly apart: refused, naming the key and the bound
  try {
    Simulation col(c);
    ADD_FAILURE() << "discs that never meet were accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("|b| < R_A + R_B"));
  }
}

TEST(Extreme, SmallProjectile) {
  RunConfig c;
  c.collision.R_A = 8.0;
  c.collision.R_B = 0.8;  // R_B = 0.1 R_A: a few polygons against a large disc
  c.collision.v0 = 0.05 * wave_speed();
  const RunResult r = run_and_check(c, "R_B = 0.1 R_A");
  EXPECT_GT(r.polygons_A, 50u * r.polygons_B);
}

TEST(Extreme, ImpactAtEtaTen) {
  // eta = 10: E_0 = 100 times the binding energy N_c E_s, with E_s = 1.4e6 erg.
  RunConfig c;
  c.collision.R_A = 3.0;
  Simulation probe(c);
  const double E_b = probe.N_c() * 1.4e6;
  c.collision.v0 = std::sqrt(2.0 * 100.0 * E_b / probe.total_mass());
  const RunResult r = run_and_check(c, "eta = 10");
  EXPECT_GT(r.fragments.size(), 0.5 * (r.polygons_A + r.polygons_B)) << "shattered into mostly single polygons";
}

}  // namespace
}  // namespace fragsim
