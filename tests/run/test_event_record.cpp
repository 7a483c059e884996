// The event record of a run (fragsim/run/event.hpp): what the study stores is derived from the
// run's result, and the parts that are sums over the fragments add up to the run's totals.
#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "fragsim/run/event.hpp"
#include "fragsim/run/run.hpp"
#include "fracture/breaking.hpp"
#include "study/store.hpp"

namespace fragsim {
namespace {

struct Case {
  const char* name;
  double R_A, R_B, v0, b;  // cm, cm, cm/s, cm
};

// Gentle (a few breaks), violent (jets), unequal and off-centre.
const Case kCases[] = {
    {"gentle", 4.0, 0.0, 1500.0, 0.0},
    {"violent", 4.0, 0.0, 6000.0, 0.0},
    {"unequal_oblique", 4.0, 2.5, 4000.0, 2.0},
};

class EventRecordOfARun : public ::testing::TestWithParam<Case> {};

TEST_P(EventRecordOfARun, CopiesTheRunAndItsSumsAddUp) {
  const Case& k = GetParam();
  RunConfig cfg;
  cfg.collision.R_A = k.R_A;
  cfg.collision.R_B = k.R_B;
  cfg.collision.v0 = k.v0;
  cfg.collision.b = k.b;
  Simulation col(cfg);
  const RunResult r = col.run();
  const EventRecord e = event_record(cfg, r);

  EXPECT_EQ(e.N_c_breakable, r.N_c_A + r.N_c_B);
  EXPECT_EQ(e.broken, r.broken_A + r.broken_B);
  EXPECT_EQ(e.E_0, r.E_0);
  EXPECT_EQ(e.E_R, r.E_R);
  EXPECT_EQ(e.v0, k.v0);
  EXPECT_EQ(e.M_tot, r.M_A + r.M_B);
  EXPECT_EQ(e.ledger_error, r.final_energy.error());
  EXPECT_EQ(e.end.rule, r.end.rule);
  EXPECT_EQ(e.phase1.broken, r.phase1.broken);
  ASSERT_GT(e.broken, 0u) << k.name << ": every case must break beams, or the break modes test nothing";

  // The fragments are the run's, field for field, and their masses are the bodies' mass.
  ASSERT_EQ(e.fragments.size(), r.fragments.size());
  double mass = 0.0, K_frag = 0.0;
  for (std::size_t i = 0; i < e.fragments.size(); ++i) {
    EXPECT_EQ(e.fragments[i].mass, r.fragments[i].mass);
    EXPECT_EQ(e.fragments[i].spin, r.fragments[i].spin);
    EXPECT_EQ(e.fragments[i].cx, r.fragments[i].cx);
    mass += e.fragments[i].mass;
    K_frag += e.fragments[i].kinetic;
  }
  EXPECT_NEAR(mass, e.M_tot, 1e-12 * e.M_tot);
  // The split of K over the fragments adds up to the final ledger's K.
  EXPECT_NEAR(e.K_trans + e.K_rot + e.K_internal, e.final_energy.K, 1e-9 * e.E_0) << k.name;
  EXPECT_NEAR(K_frag, e.final_energy.K, 1e-9 * e.E_0) << k.name;
  EXPECT_GE(e.K_internal, -1e-9 * e.E_0);

  // The breaking modes, counted again from the breaks.
  const BreakRule rule =
      BreakRule::of(cfg.material.t_eps, cfg.material.t_theta_deg, cfg.material.break_in_compression);
  std::uint32_t bending = 0, compression = 0;
  for (const BreakRecord& b : r.breaks) {
    bending += rule.bend_term(b.theta_i, b.theta_j) > rule.stretch_term(b.eps);
    compression += b.eps < 0.0;
  }
  EXPECT_EQ(e.breaks_bending, bending);
  EXPECT_EQ(e.breaks_compression, compression);

  // The jets, counted again in the centre-of-mass frame.
  double Px = 0.0, Py = 0.0;
  for (const Fragment& f : r.fragments) {
    Px += f.mass * f.vx;
    Py += f.mass * f.vy;
  }
  std::uint32_t jets = 0;
  double jet_mass = 0.0;
  for (const Fragment& f : r.fragments) {
    if (std::hypot(f.vx - Px / mass, f.vy - Py / mass) > EventRecord::kJetSpeed * k.v0) {
      ++jets;
      jet_mass += f.mass;
    }
  }
  EXPECT_EQ(e.jet_fragments, jets);
  EXPECT_NEAR(e.jet_mass, jet_mass, 1e-12 * e.M_tot);
  if (std::string(k.name) == "violent") {
    EXPECT_GT(e.jet_fragments, 0u) << "the violent case must make jets";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, EventRecordOfARun, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

TEST(EventRecord, TheStoreKeepsEveryFragmentField) {
  RunConfig cfg;
  cfg.collision.R_A = 3.0;
  cfg.collision.v0 = 3000.0;
  Simulation col(cfg);
  EventRecord e = event_record(cfg, col.run());
  ASSERT_GT(e.fragments.size(), 1u);
  e.key = {"hash", 0, 3.0, 0, 1};
  const std::filesystem::path db =
      std::filesystem::temp_directory_path() / ("fragsim_event_record_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(db);
  {
    ResultsStore s = ResultsStore::open(db, "hash", "[study]\n", false);
    s.put(e);
    const std::vector<EventRecord> got = s.load_all();
    ASSERT_EQ(got.size(), 1u);
    ASSERT_EQ(got[0].fragments.size(), e.fragments.size());
    for (std::size_t i = 0; i < e.fragments.size(); ++i) {
      const Fragment &a = e.fragments[i], &b = got[0].fragments[i];
      // Schema 4: every field of a run's fragment, bit for bit.
      EXPECT_EQ(b.body, a.body);
      EXPECT_EQ(b.polygons, a.polygons);
      for (const auto m : {&Fragment::mass, &Fragment::vx, &Fragment::vy, &Fragment::cx, &Fragment::cy,
                           &Fragment::kinetic, &Fragment::spin, &Fragment::K_rot})
        EXPECT_EQ(std::bit_cast<std::uint64_t>(b.*m), std::bit_cast<std::uint64_t>(a.*m)) << "fragment " << i;
    }
    EXPECT_EQ(got[0].K_internal, e.K_internal);
  }
  std::filesystem::remove(db);
  std::filesystem::remove(db.string() + "-wal");
  std::filesystem::remove(db.string() + "-shm");
}

}  // namespace
}  // namespace fragsim
