// [study.refine] (src/study/refine.*, the refinement rounds of runner.cpp): its keys are
// checked and named; a plan covers both estimates of eta_c with their errors and adds no
// point twice; a refining study run twice, or killed and resumed, stores the same events and
// the same plans.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/config/config.hpp"
#include "study/event_fixtures.hpp"
#include "study/study_fixtures.hpp"
#include "study/refine.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace fragsim {
namespace {

const char* kBase = "[study]\nradii = [3.0]\neta = [0.3, 0.6, 0.9, 1.2]\n";

using testing_study::refusal;

TEST(StudyRefineKeys, KeysHaveDefaultsAndRoundTrip) {
  const StudyDef plain = parse_study(kBase, "plain");
  EXPECT_FALSE(plain.refine.has_value());
  // A study without [study.refine] keeps its canonical text, so its stores keep their hash.
  EXPECT_EQ(study_to_toml(plain).find("refine"), std::string::npos);

  const StudyDef d = parse_study(std::string(kBase) + "[study.refine]\n", "defaults");
  ASSERT_TRUE(d.refine.has_value());
  EXPECT_EQ(d.refine->spacing, 0.02);
  EXPECT_EQ(d.refine->half_width, 0.02);
  EXPECT_EQ(d.refine->n_events, 10);
  EXPECT_EQ(d.refine->rounds, 1);
  EXPECT_EQ(d.refine->max_points, 25);

  const StudyDef s = parse_study(std::string(kBase) +
                                     "[study.refine]\nspacing = 0.05\nhalf_width = 0.0\nn_events = 4\nrounds = 2\n"
                                     "max_points = 7\n",
                                 "set");
  const StudyDef back = parse_study(study_to_toml(s), "round trip");
  ASSERT_TRUE(back.refine.has_value());
  EXPECT_EQ(back.refine->spacing, 0.05);
  EXPECT_EQ(back.refine->half_width, 0.0);
  EXPECT_EQ(back.refine->n_events, 4);
  EXPECT_EQ(back.refine->rounds, 2);
  EXPECT_EQ(back.refine->max_points, 7);
  EXPECT_EQ(study_hash(s), study_hash(back));
  EXPECT_NE(study_hash(s), study_hash(d));
  EXPECT_NE(study_hash(d), study_hash(plain));
}

TEST(StudyRefineKeys, BadInputNamesKeyValueRangeAndDefault) {
  const std::string b = std::string(kBase) + "[study.refine]\n";
  const std::string sp = refusal(b + "spacing = 0.0\n");
  EXPECT_THAT(sp, HasSubstr("study.refine.spacing = 0"));
  EXPECT_THAT(sp, HasSubstr("must be > 0 and < 1 (unit: -, eta)"));
  EXPECT_THAT(sp, HasSubstr("default 0.02"));
  EXPECT_THAT(refusal(b + "spacing = 1.5\n"), HasSubstr("study.refine.spacing = 1.5 is out of range"));
  EXPECT_THAT(refusal(b + "half_width = -0.1\n"), HasSubstr("study.refine.half_width = -0.1 is out of range: must be >= 0"));
  const std::string ne = refusal(b + "n_events = 0\n");
  EXPECT_THAT(ne, HasSubstr("study.refine.n_events = 0 is out of range: must be >= 1 (unit: events per added point)"));
  EXPECT_THAT(ne, HasSubstr("default 10"));
  EXPECT_THAT(refusal(b + "rounds = 3\n"), HasSubstr("study.refine.rounds = 3 is out of range: must be 1 or 2"));
  EXPECT_THAT(refusal(b + "rounds = 0\n"), HasSubstr("study.refine.rounds = 0 is out of range: must be >= 1"));
  EXPECT_THAT(refusal(b + "max_points = 5000\n"), HasSubstr("study.refine.max_points = 5000 is out of range: must be 1 to 1000"));
  EXPECT_THAT(refusal(b + "n_events = 2.5\n"), HasSubstr("study.refine.n_events must be an integer"));
  EXPECT_THAT(refusal(b + "width = 0.1\n"), HasSubstr("unknown key study.refine.width"));
  EXPECT_THAT(refusal(std::string(kBase) + "refine = 3\n"), HasSubstr("study.refine must be a table"));
  EXPECT_THAT(refusal("[study]\nradii = [3.0]\nv0 = [100.0, 200.0]\n[study.refine]\n"),
              HasSubstr("this study is given in v0"));
}

TEST(StudyRefineKeys, CriticalPresetRefinesTheSizesGridAtThreeRadii) {
  const StudyDef c = study_preset("critical");
  const StudyDef sizes = study_preset("sizes");
  EXPECT_EQ(c.radii, (std::vector<double>{20.0, 30.0, 40.0}));
  EXPECT_EQ(c.calibration_radius(), 20.0);
  EXPECT_EQ(c.eta, sizes.eta);
  EXPECT_EQ(c.n_events_at, sizes.n_events_at);
  ASSERT_TRUE(c.refine.has_value());
  EXPECT_LE(c.refine->spacing, 0.02);
  EXPECT_EQ(c.refine->n_events, 10);
  EXPECT_FALSE(sizes.refine.has_value());
}

// ------------------------------------------------------------------ the plan

/// A coarse grid whose <eps_R> peaks at eta 0.5 and whose <M_2/M_1> peaks at eta 0.8: the
/// small fragments of an event all have mass s(eta), so M_2/M_1 = s.
std::vector<EventRecord> two_peak_events(const std::vector<double>& eta, int n_events) {
  std::vector<EventRecord> out;
  for (std::size_t i = 0; i < eta.size(); ++i) {
    for (int j = 0; j < n_events; ++j) {
      EventRecord e = testing_events::make_event(static_cast<std::uint64_t>(j), 0, 3.0, static_cast<int>(i));
      const double x = eta[i], noise = 0.01 * (j - 0.5 * (n_events - 1));
      e.eta_nominal = x;
      e.E_0 = 1.0e6;
      e.E_R = e.E_0 * (0.4 - (x - 0.5) * (x - 0.5) + noise);
      e.M_tot = 100.0;
      const double s = 1.0 + 5.0 * std::exp(-(x - 0.8) * (x - 0.8) / 0.02) + noise;
      for (int body = 0; body < 2; ++body) {
        Fragment big;
        big.body = body;
        big.mass = 40.0;
        big.polygons = 40;
        e.fragments.push_back(big);
      }
      for (int k = 0; k < 4; ++k) {
        Fragment f;
        f.body = k % 2;
        f.mass = s;
        f.polygons = 1;
        e.fragments.push_back(f);
      }
      out.push_back(e);
    }
  }
  return out;
}

StudyDef plan_study(const std::string& refine) {
  return parse_study("[study]\nradii = [3.0]\neta = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2]\n[study.refine]\n" +
                         refine,
                     "plan");
}

TEST(StudyRefinePlan, WindowCoversBothEstimatesWithTheirErrorsAndAddsNoPointTwice) {
  const StudyDef def = plan_study("spacing = 0.05\nhalf_width = 0.05\nn_events = 3\n");
  const std::vector<EventRecord> ev = two_peak_events(def.eta, 3);
  const RefineRound r = plan_refinement(def, 0, 3.0, 1, ev, NAN, def.eta);
  ASSERT_TRUE(std::isfinite(r.eta_c_epsR));
  ASSERT_TRUE(std::isfinite(r.eta_c_M2M1));
  EXPECT_NEAR(r.eta_c_epsR, 0.5, 0.05);
  EXPECT_NEAR(r.eta_c_M2M1, 0.8, 0.05);
  // The window holds both estimates with their errors, widened by half_width.
  const double e1 = std::isfinite(r.eta_c_epsR_error) ? r.eta_c_epsR_error : 0.0;
  const double e2 = std::isfinite(r.eta_c_M2M1_error) ? r.eta_c_M2M1_error : 0.0;
  EXPECT_LE(r.window_lo, r.eta_c_epsR - e1 - 0.05 + 1e-12);
  EXPECT_GE(r.window_hi, r.eta_c_M2M1 + e2 + 0.05 - 1e-12);
  // Every point of the lattice 0.05 k in the window is in the grid or added, none twice.
  ASSERT_FALSE(r.points.empty());
  std::vector<double> all = r.present;
  for (const RefinePoint& p : r.points) {
    EXPECT_EQ(p.n_events, 3);
    EXPECT_GE(p.eta, r.window_lo - 1e-12);
    EXPECT_LE(p.eta, r.window_hi + 1e-12);
    const int k = p.eta_index - kRefineIndexBase;
    EXPECT_EQ(p.eta, refine_eta(k, 0.05));
    for (double g : def.eta) EXPECT_GT(std::fabs(g - p.eta), 1e-6) << "point " << p.eta << " is a coarse point";
    all.push_back(p.eta);
  }
  std::sort(all.begin(), all.end());
  for (std::size_t k = 1; k < all.size(); ++k) EXPECT_NEAR(all[k] - all[k - 1], 0.05, 1e-9);
  EXPECT_NEAR(all.front(), std::ceil(r.window_lo / 0.05 - 1e-9) * 0.05, 1e-9);
  EXPECT_NEAR(all.back(), std::floor(r.window_hi / 0.05 + 1e-9) * 0.05, 1e-9);
  EXPECT_THAT(r.reason, HasSubstr("max <eps_R> at eta"));
  EXPECT_THAT(r.reason, HasSubstr("max <M_2/M_1> at eta"));

  // The same events give the same plan, to the bit.
  EXPECT_EQ(refine_round_to_json(plan_refinement(def, 0, 3.0, 1, ev, NAN, def.eta)), refine_round_to_json(r));

  // Round 2 with the points of round 1 in the grid adds none of them again.
  std::vector<double> grid = def.eta;
  std::vector<EventRecord> ev2 = ev;
  for (const RefinePoint& p : r.points) {
    grid.push_back(p.eta);
    std::vector<EventRecord> at = two_peak_events({p.eta}, 3);
    for (EventRecord& e : at) e.key.eta_index = p.eta_index;
    ev2.insert(ev2.end(), at.begin(), at.end());
  }
  const RefineRound r2 = plan_refinement(def, 0, 3.0, 2, ev2, NAN, grid);
  EXPECT_EQ(r2.round, 2);
  for (const RefinePoint& q : r2.points)
    for (double g : grid) EXPECT_GT(std::fabs(g - q.eta), 1e-6) << "round 2 added " << q.eta << " again";
}

TEST(StudyRefinePlan, MaxPointsKeepsThoseNearestTheCentre) {
  const StudyDef def = plan_study("spacing = 0.01\nhalf_width = 0.05\nn_events = 2\nmax_points = 3\n");
  const RefineRound r = plan_refinement(def, 0, 3.0, 1, two_peak_events(def.eta, 3), NAN, def.eta);
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_THAT(r.reason, HasSubstr("trimmed"));
  const double centre = 0.5 * (r.points.front().eta + r.points.back().eta);
  EXPECT_GT(centre, std::min(r.eta_c_epsR, r.eta_c_M2M1) - 0.1);
  EXPECT_LT(centre, std::max(r.eta_c_epsR, r.eta_c_M2M1) + 0.1);
  EXPECT_LT(r.points[0].eta, r.points[1].eta);
  EXPECT_LT(r.points[1].eta, r.points[2].eta);
}

TEST(StudyRefinePlan, NoEstimateAddsNothingAndSaysWhy) {
  const StudyDef def = plan_study("");
  const RefineRound r = plan_refinement(def, 0, 3.0, 1, std::vector<EventRecord>{}, NAN, def.eta);
  EXPECT_TRUE(r.points.empty());
  EXPECT_TRUE(std::isnan(r.window_lo));
  EXPECT_THAT(r.reason, HasSubstr("nothing added"));
}

TEST(StudyRefinePlan, JsonRoundTripsBitForBitAndKeepsNaN) {
  RefineRound r;
  r.variant = 2;
  r.R = 30.0;
  r.round = 2;
  r.eta_c_epsR = 0.1 + 0.2;
  r.eta_c_epsR_error = NAN;
  r.eta_c_M2M1 = 1.0 / 3.0;
  r.eta_c_M2M1_error = 1e-17;
  r.window_lo = 0.21;
  r.window_hi = 0.47;
  r.points = {{kRefineIndexBase + 11, refine_eta(11, 0.02), 10}, {kRefineIndexBase + 13, refine_eta(13, 0.02), 10}};
  r.present = {0.24};
  r.reason = "why \"quoted\"";
  const RefineRound b = refine_round_from_json(refine_round_to_json(r));
  EXPECT_EQ(testing_events::bits(b.eta_c_epsR), testing_events::bits(r.eta_c_epsR));
  EXPECT_TRUE(std::isnan(b.eta_c_epsR_error));
  EXPECT_EQ(testing_events::bits(b.eta_c_M2M1), testing_events::bits(r.eta_c_M2M1));
  EXPECT_EQ(b.eta_c_M2M1_error, 1e-17);
  EXPECT_EQ(b.points.size(), 2u);
  EXPECT_EQ(b.points[1].eta_index, kRefineIndexBase + 13);
  EXPECT_EQ(b.points[1].eta, 0.26);
  EXPECT_EQ(b.reason, r.reason);
  EXPECT_EQ(refine_round_to_json(b), refine_round_to_json(r));
  EXPECT_EQ(refine_meta_key(0, 20.0, 1), "refine:R=20:round=1");
  EXPECT_EQ(refine_meta_key(1, 2.5, 2), "refine:variant=1:R=2.5:round=2");
}

// ------------------------------------------------------------------ a refining study

// A small study that refines in two rounds: seconds.
const char* kTinyRefine = R"([study]
name = "tiny-refine"
radii = [3.0]
eta = [0.3, 0.6, 0.9, 1.2]
n_events = 2
calibration_events = 1
threshold_events = 1
picture_eta = []

[study.refine]
spacing = 0.1
half_width = 0.1
n_events = 2
rounds = 2
)";

/// What a store holds, but the times of writing: every event (wall time cleared), every meta
/// entry (key and value), as rows.
struct StoreContents {
  std::vector<EventRecord> events;
  std::map<std::string, std::string> meta;
};

StoreContents contents(const fs::path& db, const StudyDef& s) {
  StoreContents c;
  {
    ResultsStore st = ResultsStore::open(db, study_hash(s), study_to_toml(s), false);
    c.events = st.load_all();
  }
  for (EventRecord& e : c.events) e.wall = 0.0;
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw, "SELECT key, value FROM meta ORDER BY key", -1, &st, nullptr), SQLITE_OK);
  while (sqlite3_step(st) == SQLITE_ROW)
    c.meta[reinterpret_cast<const char*>(sqlite3_column_text(st, 0))] = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
  sqlite3_finalize(st);
  sqlite3_close(raw);
  return c;
}

std::size_t refined_events(const StoreContents& c) {
  std::size_t n = 0;
  for (const EventRecord& e : c.events) n += e.key.eta_index >= kRefineIndexBase ? 1 : 0;
  return n;
}

void expect_same_store(const StoreContents& a, const StoreContents& b) {
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    SCOPED_TRACE("event " + std::to_string(k));
    testing_events::expect_same(a.events[k], b.events[k]);
  }
  EXPECT_EQ(a.meta, b.meta);
}

using StudyRefine = testing_study::StudyFolderTest;

TEST_F(StudyRefine, TwoRunsStoreTheSameEventsAndPlans) {
  const StudyDef s = parse_study(kTinyRefine, "tiny-refine");
  for (int jobs : {1, 2}) {
    ResultsStore st = ResultsStore::open(dir_ / ("j" + std::to_string(jobs) + ".db"), study_hash(s), study_to_toml(s), true);
    StudyOptions o;
    o.jobs = jobs;
    const StudyOutcome out = run_study(s, st, o);
    EXPECT_EQ(out.events_failed, 0u);
    EXPECT_EQ(out.refine_deferred, 0u);
    ASSERT_EQ(out.refinements.size(), 2u);  // one R, two rounds
    EXPECT_EQ(out.refinements[0].round, 1);
    EXPECT_EQ(out.refinements[1].round, 2);
  }
  const StoreContents a = contents(dir_ / "j1.db", s), b = contents(dir_ / "j2.db", s);
  EXPECT_GT(refined_events(a), 0u) << "the refinement added no point: the test checks nothing";
  ASSERT_TRUE(a.meta.count("refine:R=3:round=1"));
  ASSERT_TRUE(a.meta.count("refine:R=3:round=2"));
  expect_same_store(a, b);
  // Every refined event runs at the eta of its stored plan.
  std::map<int, double> planned;
  for (const char* k : {"refine:R=3:round=1", "refine:R=3:round=2"})
    for (const RefinePoint& p : refine_round_from_json(a.meta.at(k)).points) planned[p.eta_index] = p.eta;
  for (const EventRecord& e : a.events) {
    if (e.key.eta_index < kRefineIndexBase) continue;
    ASSERT_TRUE(planned.count(e.key.eta_index)) << e.key.eta_index;
    EXPECT_EQ(e.eta_nominal, planned.at(e.key.eta_index));
  }

  // Running it again plans nothing new and runs nothing.
  ResultsStore st = ResultsStore::open(dir_ / "j1.db", study_hash(s), study_to_toml(s), false);
  const StudyOutcome again = run_study(s, st, {});
  EXPECT_EQ(again.events_run, 0u);
  EXPECT_EQ(again.events_skipped, a.events.size() - 1);  // all but the calibration event
  expect_same_store(contents(dir_ / "j1.db", s), a);
}

TEST_F(StudyRefine, KilledWhileRefiningResumesToTheSameStore) {
  const std::string file = (dir_ / "tiny.toml").string();
  std::ofstream(file) << kTinyRefine;
  const StudyDef s = parse_study(kTinyRefine, "tiny-refine");
  const std::string bin = FRAGSIM_BINARY;
  ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + (dir_ / "full").string()).c_str()), 0);
  const StoreContents full = contents(dir_ / "full" / "results.db", s);
  ASSERT_GT(refined_events(full), 2u) << "the refinement added too few events to be interrupted";

  // The same study, killed with SIGKILL once the store holds a refined event.
  const testing_study::KilledStudy k = testing_study::kill_study_when(file, dir_ / "cut", s, [](ResultsStore& st) {
    for (const EventKey& key : st.keys())
      if (key.eta_index >= kRefineIndexBase) return true;
    return false;
  });
  ASSERT_TRUE(k.killed) << "the study finished before it could be killed";
  EXPECT_TRUE(WIFSIGNALED(k.status));
  const StoreContents cut = contents(dir_ / "cut" / "results.db", s);
  EXPECT_LT(cut.events.size(), full.events.size());
  EXPECT_TRUE(cut.meta.count("refine:R=3:round=1"));  // the plan is stored before its events

  ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + (dir_ / "cut").string()).c_str()), 0);
  expect_same_store(contents(dir_ / "cut" / "results.db", s), full);

  // The report lists the added points with their round and reason.
  const nlohmann::json a = nlohmann::json::parse(std::ifstream(dir_ / "full" / "report" / "data" / "analysis.json"));
  ASSERT_TRUE(a.contains("refinement"));
  ASSERT_EQ(a["refinement"]["planned"].size(), 2u);
  std::size_t listed = 0;
  for (const auto& r : a["refinement"]["planned"]) listed += r["points"].size();
  EXPECT_EQ(listed * 2, refined_events(full));
  testing_study::expect_analysis_round_trips(dir_ / "full" / "report" / "data" / "analysis.json");
  std::ifstream html(dir_ / "full" / "report" / "index.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_THAT(page, HasSubstr("Points added by the refinement"));
  EXPECT_THAT(page, HasSubstr("max &lt;eps_R&gt; at eta"));
  EXPECT_TRUE(fs::exists(dir_ / "full" / "report" / "data" / "refinement.csv"));
}

}  // namespace
}  // namespace fragsim
