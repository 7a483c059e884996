// Whole collisions of small discs (MODEL.md 6-9): rebound below the damage threshold,
// breaking and a closed energy ledger above it, fragments that add up, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "analysis/fragments.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run.hpp"
#include "io/run_output.hpp"

namespace fragsim {
namespace {

RunConfig small_collision(double R, double v0, std::uint64_t seed = 1) {
  RunConfig c;
  c.collision.R_A = R;
  c.collision.v0 = v0;
  c.collision.seed = seed;
  return c;
}

TEST(Collision, BelowDamageThresholdDiscsReboundIntact) {
  // R = 5 cm discs first break a beam near v0 = 150 cm/s; at 100 cm/s they bounce off intact.
  Collision col(small_collision(5.0, 100.0));
  const RunResult r = col.run();
  EXPECT_TRUE(r.relaxed);
  EXPECT_GE(r.first_contact, 0.0);
  EXPECT_EQ(r.broken_A + r.broken_B, 0u);
  EXPECT_EQ(r.E_R, 0.0);
  ASSERT_EQ(r.fragments.size(), 2u);
  // A rebound: the two discs now move apart (relative velocity along their separation > 0).
  const FragmentInfo& a = r.fragments[0].body == 0 ? r.fragments[0] : r.fragments[1];
  const FragmentInfo& b = r.fragments[0].body == 0 ? r.fragments[1] : r.fragments[0];
  EXPECT_GT((b.vx - a.vx) * (b.cx - a.cx) + (b.vy - a.vy) * (b.cy - a.cy), 0.0);
  // Without breaking nothing leaves the mechanical energy: the ledger closes tightly.
  EXPECT_LT(std::fabs(r.final_energy.error), 0.01 * r.E_0);
}

TEST(Collision, WellAboveThresholdBeamsBreakAndLedgerCloses) {
  Collision col(small_collision(5.0, 1500.0));
  const RunResult r = col.run();
  EXPECT_GT(r.broken_A + r.broken_B, 10u);
  EXPECT_GT(r.E_R, 0.0);
  // Once relaxed the ledger closes to 1 % of E_0. (While bodies are pressed together the
  // contact estimate U_c of MODEL.md section 4 runs low, so the error is larger then.)
  EXPECT_LT(std::fabs(r.final_energy.error), 0.01 * r.E_0);
  EXPECT_TRUE(r.relaxed);
  // E_R equals the sum of the recorded breaks.
  double sum = 0.0;
  for (const BreakInfo& b : r.breaks) sum += b.U;
  EXPECT_NEAR(sum, r.E_R, 1e-9 * r.E_R);
  // Fragment masses add up to M_A + M_B, and each body's fragments to its mass.
  double mA = 0.0, mB = 0.0;
  std::uint32_t polys = 0;
  for (const FragmentInfo& f : r.fragments) {
    (f.body == 0 ? mA : mB) += f.mass;
    polys += f.polygons;
  }
  EXPECT_NEAR(mA + mB, r.M_A + r.M_B, 1e-12 * (r.M_A + r.M_B));
  EXPECT_NEAR(mA, r.M_A, 1e-12 * r.M_A);
  EXPECT_NEAR(mB, r.M_B, 1e-12 * r.M_B);
  EXPECT_EQ(polys, r.polygons_A + r.polygons_B);
  EXPECT_GT(r.fragments.size(), 2u);
}

TEST(Collision, NoFragmentMixesBodies) {
  Collision col(small_collision(5.0, 1500.0, 4));
  RunHooks hooks;
  bool checked = false;
  hooks.on_final = [&](const Snapshot&) { checked = true; };
  const RunResult r = col.run(hooks);
  ASSERT_TRUE(checked);
  // Recompute from the world: every polygon of a fragment has the fragment's body.
  const World& w = col.world();
  EXPECT_GT(r.fragments.size(), 2u);
  const FragmentSet fs = find_fragments(w);
  ASSERT_EQ(fs.fragments.size(), r.fragments.size());
  std::map<std::int32_t, int> body_of;
  for (std::size_t k = 0; k < fs.of_polygon.size(); ++k) {
    const int body = w.poly.body[k];
    auto [it, fresh] = body_of.emplace(fs.of_polygon[k], body);
    if (!fresh) {
      EXPECT_EQ(it->second, body) << "polygon " << k;
    }
    EXPECT_EQ(fs.fragments[fs.of_polygon[k]].body, body);
  }
}

TEST(Collision, SameSeedSameSummaryBitForBit) {
  const RunConfig cfg = small_collision(4.0, 1200.0, 9);
  Collision a(cfg), b(cfg);
  const std::string sa = run_summary(cfg, a.run(), false).dump();
  const std::string sb = run_summary(cfg, b.run(), false).dump();
  EXPECT_EQ(sa, sb);
  Collision c(small_collision(4.0, 1200.0, 10));
  EXPECT_NE(run_summary(cfg, c.run(), false).dump(), sa);
}

}  // namespace
}  // namespace fragsim
