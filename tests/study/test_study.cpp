// Studies: bad input is refused before anything runs; results do not depend on the
// number of workers; a killed study resumes to exactly the events of an uninterrupted one.
#include <algorithm>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <sys/mount.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "fragsim/run/run.hpp"
#include "fragsim/config/config.hpp"
#include "study/event_fixtures.hpp"
#include "study/study_fixtures.hpp"
#include "study/parallel.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

namespace fragsim {
namespace {

const char* kTiny = testing_study::kTinyStudy;

using testing_study::refusal;

TEST(StudyDef, BadInputIsRefusedWithTheKey) {
  EXPECT_THAT(refusal("[study]\nradii = []\neta = [0.1]\n"), HasSubstr("study.radii"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = []\n"), HasSubstr("study.eta"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.3, 0.2]\n"), HasSubstr("strictly increasing"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2, 0.2]\n"), HasSubstr("strictly increasing"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2]\nn_events = 0\n"), HasSubstr("study.n_events"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2]\nv0 = [100.0]\n"), HasSubstr("exactly one of"));
  EXPECT_THAT(refusal("[study]\nradii = [-5.0]\neta = [0.2]\n"), HasSubstr("study.radii"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2]\nevents = 3\n"), HasSubstr("unknown key study.events"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2]\n[collision]\nv0 = 3.0\n"), HasSubstr("collision.v0"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2]\n[material]\nt_eps = -1.0\n"), HasSubstr("material.t_eps"));
  EXPECT_THAT(refusal("[study]\nradii = [5.0]\neta = [0.2]\ncalibration_R = -1.0\n"), HasSubstr("study.calibration_R"));
  try {
    study_preset("fast");
    ADD_FAILURE() << "unknown preset accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("quick"));
  }
}

TEST(StudyDef, PresetsParseAndRoundTrip) {
  for (const std::string& name : study_preset_names()) {
    const StudyDef s = study_preset(name);
    const StudyDef back = parse_study(study_to_toml(s), "round trip");
    EXPECT_EQ(study_hash(s), study_hash(back)) << name;
    if (name != "sensitivity" && name != "offcentre" && name != "unequal") {
      EXPECT_GE(s.n_values(), 15u) << name;
    }
  }
  const StudyDef paper = study_preset("paper");
  EXPECT_EQ(paper.radii, (std::vector<double>{10, 15, 20, 25, 30}));
  EXPECT_EQ(paper.n_events, 10);
  // The sizes study: at least 8 events at every value between 0.5 and 0.8.
  const StudyDef sizes = study_preset("sizes");
  EXPECT_EQ(sizes.radii, (std::vector<double>{10, 15, 20, 30}));
  EXPECT_EQ(sizes.calibration_radius(), 20.0);  // the calibration of the earlier R = 10-20 study
  ASSERT_EQ(sizes.n_events_at.size(), sizes.eta.size());
  for (std::size_t i = 0; i < sizes.eta.size(); ++i) {
    if (sizes.eta[i] >= 0.5 && sizes.eta[i] <= 0.8) {
      EXPECT_GE(sizes.events_at(i), 8) << "eta " << sizes.eta[i];
    }
  }
}

TEST(StudyDef, HashIgnoresCommentsNotValues) {
  const std::string a = values_hash("name = \"x#y\"  # the name\nn = 1    # one\n");
  EXPECT_EQ(a, values_hash("name = \"x#y\" # reworded\n\nn = 1\n"));
  EXPECT_NE(a, values_hash("name = \"x#z\"  # the name\nn = 1    # one\n"));  // '#' inside a string is a value
  EXPECT_NE(a, values_hash("name = \"x#y\"  # the name\nn = 2    # one\n"));
}

TEST(StudyDef, SensitivityPresetVariesOneChoiceAtATime) {
  const StudyDef s = study_preset("sensitivity");
  EXPECT_EQ(s.radii, (std::vector<double>{15.0}));
  ASSERT_EQ(s.variants.size(), 12u);  // the base and 11 single changes
  const RunConfig base = s.variant_config(0);
  for (std::size_t k = 1; k < s.variants.size(); ++k) {
    ASSERT_EQ(s.variants[k].overrides.size(), 1u) << s.variants[k].name;
    EXPECT_NE(config_to_toml(s.variant_config(static_cast<int>(k))), config_to_toml(base)) << s.variants[k].name;
  }
  for (std::size_t i = 0; i < s.eta.size(); ++i) {
    if (s.eta[i] >= 0.5 && s.eta[i] <= 0.9) {
      EXPECT_GE(s.events_at(i), 6) << "eta " << s.eta[i];
    }
  }
}

TEST(StudyDef, VaryMakesOneVariantPerValueAndRoundTrips) {
  const std::string text = R"([study]
radii = [3.0]
eta = [0.5, 1.0]
n_events = [1, 2]
[study.vary]
"material.t_theta_deg" = [2.0, 8.0]
lattice.xi = [0.5]
material.contact = ["kh"]
)";
  const StudyDef s = parse_study(text, "vary.toml");
  ASSERT_EQ(s.variants.size(), 5u);
  EXPECT_EQ(s.variants[0].name, "base");
  EXPECT_TRUE(s.variants[0].overrides.empty());
  std::vector<std::string> names;
  for (const Variant& v : s.variants) names.push_back(v.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "material.t_theta_deg = 8.0"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "lattice.xi = 0.5"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "material.contact = \"kh\""), names.end());
  // Each variant changes its key and only it.
  for (std::size_t k = 1; k < s.variants.size(); ++k) {
    const RunConfig c = s.variant_config(static_cast<int>(k));
    const std::string& n = s.variants[k].name;
    if (n == "material.t_theta_deg = 8.0") {
      EXPECT_EQ(c.material.t_theta_deg, 8.0);
      EXPECT_EQ(c.lattice.xi, s.base.lattice.xi);
    }
    if (n == "lattice.xi = 0.5") {
      EXPECT_EQ(c.lattice.xi, 0.5);
      EXPECT_EQ(c.material.t_theta_deg, s.base.material.t_theta_deg);
    }
  }
  EXPECT_EQ(s.events_at(0), 1);
  EXPECT_EQ(s.events_at(1), 2);
  EXPECT_EQ(s.n_grid_events(), 5u * 3u);
  const StudyDef back = parse_study(study_to_toml(s), "round trip");
  EXPECT_EQ(study_hash(back), study_hash(s));
  ASSERT_EQ(back.variants.size(), s.variants.size());
  for (std::size_t k = 0; k < s.variants.size(); ++k) EXPECT_EQ(back.variants[k].overrides, s.variants[k].overrides);
  // A different variant list is a different study.
  const StudyDef fewer = parse_study(R"([study]
radii = [3.0]
eta = [0.5, 1.0]
n_events = [1, 2]
[study.vary]
"material.t_theta_deg" = [2.0]
)", "fewer.toml");
  EXPECT_NE(study_hash(fewer), study_hash(s));
}

TEST(StudyDef, ANameIsOneFolderNameAndRoundTripsWithItsQuotes) {
  // The name is the default folder studies/<name>: a path, a hidden or empty name and control
  // characters are refused with the key; a quote or '#' in it round-trips with the same hash.
  for (const char* bad : {R"(name = "../up")", R"(name = "a/b")", R"(name = 'a\b')", R"(name = "")",
                          R"(name = ".hidden")", R"(name = "tab\there")"}) {
    const std::string m = refusal(std::string("[study]\n") + bad + "\nradii = [3.0]\neta = [0.5]\n");
    EXPECT_THAT(m, HasSubstr("study.name")) << bad;
    EXPECT_THAT(m, HasSubstr("one folder name")) << bad;
  }
  const StudyDef s = parse_study("[study]\nname = \"a \\\"quoted\\\" #name\"\nradii = [3.0]\neta = [0.5]\n", "q.toml");
  EXPECT_EQ(s.name, "a \"quoted\" #name");
  const StudyDef back = parse_study(study_to_toml(s), "round trip");
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(study_hash(back), study_hash(s));
}

TEST(StudyDef, BadVaryAndEventListsNameTheKey) {
  auto msg = [](const std::string& extra) {
    try {
      parse_study("[study]\nradii = [3.0]\neta = [0.5, 1.0]\n" + extra, "bad.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("n_events = [1, 2, 3]\n").find("n_events lists 3 counts but the grid has 2"), std::string::npos);
  EXPECT_NE(msg("n_events = [1, 0]\n").find("integers >= 1"), std::string::npos);
  EXPECT_NE(msg("[study.vary]\n\"material.t_eps\" = [-1.0]\n").find("study.vary.material.t_eps"), std::string::npos);
  EXPECT_NE(msg("[study.vary]\n\"material.nope\" = [1.0]\n").find("unknown key material.nope"), std::string::npos);
  EXPECT_NE(msg("[study.vary]\n\"collision.R_A\" = [1.0]\n").find("set by the study grid"), std::string::npos);
  EXPECT_NE(msg("[study.vary]\n\"material.t_eps\" = []\n").find("non-empty list"), std::string::npos);
}

/// Events with wall-clock fields cleared, for comparisons.
std::vector<EventRecord> stored_events(const fs::path& db, const StudyDef& s) {
  ResultsStore st = ResultsStore::open(db, study_hash(s), study_to_toml(s), false);
  std::vector<EventRecord> v = st.load_all();
  for (EventRecord& e : v) e.wall = 0.0;
  return v;
}

void expect_same(const std::vector<EventRecord>& a, const std::vector<EventRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    SCOPED_TRACE("event " + std::to_string(k));
    testing_events::expect_same(a[k], b[k]);
  }
}

using Study = testing_study::StudyFolderTest;

TEST_F(Study, OneAndTwoWorkersStoreIdenticalResults) {
  const StudyDef s = parse_study(kTiny, "tiny");
  for (int jobs : {1, 2}) {
    const fs::path db = dir_ / (jobs == 1 ? "j1.db" : "j2.db");
    ResultsStore st = ResultsStore::open(db, study_hash(s), study_to_toml(s), true);
    StudyOptions o;
    o.jobs = jobs;
    const StudyOutcome out = run_study(s, st, o);
    EXPECT_EQ(out.events_run, 12u);
    EXPECT_EQ(out.events_failed, 0u);
    EXPECT_GT(out.E_s_calibration, 0.0);
    ASSERT_TRUE(st.get_meta("threshold:R=3:seed=1").has_value());
  }
  expect_same(stored_events(dir_ / "j1.db", s), stored_events(dir_ / "j2.db", s));
  // The end of each run is stored as the engine reported it (MODEL.md section 7).
  for (const EventRecord& e : stored_events(dir_ / "j1.db", s)) {
    SCOPED_TRACE("R " + std::to_string(e.key.R) + " eta_index " + std::to_string(e.key.eta_index));
    EXPECT_THAT(e.end.rule, ::testing::AnyOf("relaxed", "quiet", "time cap"));
    EXPECT_EQ(e.capped(), !e.relaxed);
    EXPECT_THAT(e.phase1.rule, ::testing::AnyOf("quiet", "t_1", "time cap"));
    EXPECT_GT(e.phase1.time, 0.0);
    EXPECT_LE(e.phase1.time, e.t_sim);
    EXPECT_EQ(e.phase1.broken + e.breaks_phase2, e.broken);
    EXPECT_LE(e.phase1.E_R, e.E_R);
    EXPECT_GE(e.phase1.fragments, 2u);  // two discs at least
    EXPECT_GE(e.final_energy.E_diss_relax, 0.0);
    EXPECT_LE(e.final_energy.E_diss_relax, e.final_energy.E_diss);
    EXPECT_GT(e.wave_time, 0.0);
    EXPECT_GT(e.t_sim / e.wave_time, 1.0);
  }
  // Running again runs nothing and changes nothing.
  ResultsStore st = ResultsStore::open(dir_ / "j1.db", study_hash(s), study_to_toml(s), false);
  const StudyOutcome again = run_study(s, st, {});
  EXPECT_EQ(again.events_run, 0u);
  EXPECT_EQ(again.events_skipped, 12u);
}

TEST_F(Study, CalibrationRunsAtCalibrationRAndGivesSumERoverSumBroken) {
  // E_s = sum E_R / sum N_broken over the calibration events (STUDY.md section 1), run at
  // study.calibration_R, which need not be the largest radius.
  const std::string text = "[study]\nradii = [3.0, 4.0]\neta = [0.5]\nn_events = 1\ncalibration_events = 2\n"
                           "calibration_R = 3.0\nthreshold_events = 0\npicture_eta = []\n";
  const StudyDef s = parse_study(text, "cal");
  EXPECT_EQ(s.calibration_radius(), 3.0);
  EXPECT_EQ(parse_study(study_to_toml(s), "round trip").calibration_R, 3.0);
  EXPECT_EQ(parse_study(kTiny, "tiny").calibration_radius(), 4.0);  // default: the largest radius
  EXPECT_EQ(study_to_toml(parse_study(kTiny, "tiny")).find("calibration_R"), std::string::npos);
  ResultsStore st = ResultsStore::open(dir_ / "cal.db", study_hash(s), study_to_toml(s), true);
  const StudyOutcome out = run_study(s, st, {});
  double ER = 0.0, NB = 0.0;
  int n_cal = 0;
  for (const EventRecord& e : st.load_all()) {
    if (e.key.eta_index != -1) continue;
    ++n_cal;
    EXPECT_EQ(e.key.R, 3.0);
    ER += e.E_R;
    NB += e.broken;
  }
  EXPECT_EQ(n_cal, 2);
  ASSERT_GT(NB, 0.0);
  EXPECT_DOUBLE_EQ(out.E_s_calibration, ER / NB);
  EXPECT_DOUBLE_EQ(std::stod(st.get_meta("E_s_calibration").value()), ER / NB);
}

TEST_F(Study, GridSpeedsComeFromEachEventsOwnBeamsAndMasses) {
  // v0 = eta sqrt(2 N_c E_s / (M_A + M_B)) with the event's own N_c and masses and the
  // calibrated E_s (STUDY.md section 1); the calibration events use the prior E_s at
  // calibration_eta. The random lattices of two radii and two seeds differ in N_c and M,
  // so a speed taken from another event's lattice (another seed or radius) fails here.
  const std::string text = "[study]\nradii = [3.0, 4.0]\neta = [0.4, 0.8]\nn_events = 2\ncalibration_events = 1\n"
                           "threshold_events = 0\npicture_eta = []\n";
  const StudyDef s = parse_study(text, "speeds");
  ResultsStore st = ResultsStore::open(dir_ / "v0.db", study_hash(s), study_to_toml(s), true);
  run_study(s, st, {});
  const double E_s = std::stod(st.get_meta("E_s_calibration").value());
  const double prior = prior_E_s(s.variant_config(0));
  ASSERT_GT(E_s, 0.0);
  ASSERT_NE(E_s, prior);  // otherwise a speed from the prior would pass
  std::set<std::uint32_t> N_c_per_R[2];
  std::size_t grid = 0;
  for (const EventRecord& e : st.load_all()) {
    SCOPED_TRACE("R " + std::to_string(e.key.R) + " eta_index " + std::to_string(e.key.eta_index) + " seed " +
                 std::to_string(e.key.seed));
    ASSERT_GT(e.N_c_breakable, 0u);
    ASSERT_GT(e.M_A, 0.0);
    ASSERT_GT(e.M_B, 0.0);
    const double M = e.M_A + e.M_B;
    const bool calibration = e.key.eta_index == -1;
    const double eta = calibration ? s.calibration_eta : s.eta.at(static_cast<std::size_t>(e.key.eta_index));
    const double expected =
        eta * std::sqrt(2.0 * static_cast<double>(e.N_c_breakable) * (calibration ? prior : E_s) / M);
    EXPECT_NEAR(e.v0, expected, 1e-12 * expected);
    // Each disc moves at v0, so E_0 = M v0^2 / 2 and eta = sqrt(E_0 / (N_c E_s)): the
    // inversion the analysis makes.
    EXPECT_NEAR(e.E_0, 0.5 * M * e.v0 * e.v0, 1e-12 * e.E_0);
    if (!calibration) {
      ++grid;
      EXPECT_EQ(e.eta_nominal, eta);
      EXPECT_NEAR(std::sqrt(e.E_0 / (static_cast<double>(e.N_c_breakable) * E_s)), eta, 1e-12);
      N_c_per_R[e.key.R == 3.0 ? 0 : 1].insert(e.N_c_breakable);
    }
  }
  EXPECT_EQ(grid, 8u);
  // Both seeds of each radius have their own lattice (else the check above could not
  // tell one event's N_c from another's), and the radii differ.
  EXPECT_EQ(N_c_per_R[0].size(), 2u);
  EXPECT_EQ(N_c_per_R[1].size(), 2u);
  EXPECT_LT(*N_c_per_R[0].rbegin(), *N_c_per_R[1].begin());
}

/// The configuration the runner builds for (R, seed): the base variant's, R_A = R,
/// R_B = 0 (equal discs), the seed.
RunConfig event_config(const StudyDef& s, double R, std::uint64_t seed) {
  RunConfig c = s.variant_config(0);
  c.collision.R_A = R;
  c.collision.R_B = 0.0;
  c.collision.seed = seed;
  return c;
}

/// Whether a beam breaks in the collision of the threshold search for (R, seed) at speed
/// v0, run until the first break as the runner does. E_0 of the collision on return.
bool threshold_run_breaks(const StudyDef& s, double R, std::uint64_t seed, double v0, double* E_0 = nullptr) {
  Simulation col(event_config(s, R, seed));
  col.set_speed(v0);
  if (E_0) *E_0 = col.E_0();
  RunHooks h;
  h.stop_at_first_break = true;
  const RunResult r = col.run(h);
  return r.broken_A + r.broken_B > 0;
}

TEST_F(Study, DamageThresholdIsBracketedToItsTolerance) {
  // The bisection on v0 (STUDY.md section 1) stops when (hi - lo) <= tol hi with a break
  // at hi and none at lo, and stores hi and the E_0 of that run. So, rerun with the
  // runner's configuration: a beam breaks at the stored v0 (E_0 = E_d) and above it, at
  // v0 sqrt(1 + tol) (E_0 = E_d (1 + tol)), and none breaks at v0 (1 - tol) <= lo
  // (E_0 = E_d (1 - tol)^2). The tolerance is on v0: E_d (1 - tol) itself, at
  // v0 sqrt(1 - tol) > v0 (1 - tol), may lie inside the final bracket.
  const std::string text = "[study]\nradii = [3.0]\neta = [0.5]\nn_events = 1\ncalibration_events = 1\n"
                           "threshold_events = 2\nthreshold_tol = 0.02\npicture_eta = []\n";
  const StudyDef s = parse_study(text, "threshold");
  ResultsStore st = ResultsStore::open(dir_ / "th.db", study_hash(s), study_to_toml(s), true);
  run_study(s, st, {});
  const double tol = s.threshold_tol;
  for (std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{2}}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto meta = st.get_meta(threshold_meta_key(3.0, seed));
    ASSERT_TRUE(meta.has_value());
    const nlohmann::json j = nlohmann::json::parse(*meta);
    const double v0 = j.at("v0"), E_d = j.at("E_0");
    EXPECT_EQ(j.at("tol").get<double>(), tol);
    const Simulation probe(event_config(s, 3.0, seed));
    EXPECT_EQ(j.at("N_c").get<std::uint32_t>(), probe.N_c());
    EXPECT_EQ(j.at("M").get<double>(), probe.total_mass());
    double E = 0.0;
    EXPECT_TRUE(threshold_run_breaks(s, 3.0, seed, v0, &E)) << "no break at the stored threshold";
    EXPECT_DOUBLE_EQ(E, E_d);
    EXPECT_NEAR(E_d, 0.5 * probe.total_mass() * v0 * v0, 1e-12 * E_d);
    EXPECT_TRUE(threshold_run_breaks(s, 3.0, seed, v0 * std::sqrt(1.0 + tol), &E)) << "no break at E_d (1 + tol)";
    EXPECT_NEAR(E, E_d * (1.0 + tol), 1e-12 * E_d);
    EXPECT_FALSE(threshold_run_breaks(s, 3.0, seed, v0 * (1.0 - tol), &E)) << "a break below the bracket";
    EXPECT_NEAR(E, E_d * (1.0 - tol) * (1.0 - tol), 1e-12 * E_d);
  }
}

TEST_F(Study, KilledStudyResumesToTheSameEvents) {
  const std::string file = (dir_ / "tiny.toml").string();
  std::ofstream(file) << kTiny;
  const StudyDef s = parse_study(kTiny, "tiny");
  // Uninterrupted reference.
  const std::string bin = FRAGSIM_BINARY;
  ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + (dir_ / "full").string()).c_str()), 0);
  // The same study, killed with SIGKILL as soon as the store holds a few grid events.
  const testing_study::KilledStudy k =
      testing_study::kill_study_when(file, dir_ / "cut", s, [](ResultsStore& st) { return st.size() >= 5; });
  ASSERT_TRUE(k.killed) << "the study finished before it could be killed";
  EXPECT_TRUE(WIFSIGNALED(k.status));
  const std::size_t before = stored_events(dir_ / "cut" / "results.db", s).size();
  EXPECT_LT(before, 14u);  // 2 calibration + 12 grid events when complete
  ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + (dir_ / "cut").string()).c_str()), 0);
  expect_same(stored_events(dir_ / "cut" / "results.db", s), stored_events(dir_ / "full" / "results.db", s));
}

TEST_F(Study, FullDiskStopsTheStudyWithAClearErrorAndTheStoreResumes) {
  // A small tmpfs fills while the events are stored (160 KiB) or after them, while the
  // analysis is written or the report drawn (400 KiB: which write meets the full disk moves
  // with the size of the store and its WAL). Each time: a non-zero exit saying the disk is
  // full (the store: "disk is full"; an output file: "disk full?"; gnuplot: "KiB free"), a
  // store that passes SQLite's integrity check, and, once there is room again, a resumed
  // study that ends with the same events as one that never ran out of space.
  const std::string file = (dir_ / "tiny.toml").string();
  std::ofstream(file) << kTiny;
  const StudyDef s = parse_study(kTiny, "tiny");
  const std::string bin = FRAGSIM_BINARY;
  ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + (dir_ / "whole").string()).c_str()), 0);
  const auto whole = stored_events(dir_ / "whole" / "results.db", s);
  ASSERT_EQ(whole.size(), 14u);
  for (const char* size : {"size=160k", "size=400k"}) {
    SCOPED_TRACE(size);
    const fs::path disk = dir_ / "disk";
    fs::create_directories(disk);
    if (mount("tmpfs", disk.c_str(), "tmpfs", 0, size) != 0) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    struct Unmount {
      fs::path p;
      ~Unmount() { umount(p.c_str()); }
    } unmount{disk};
    const fs::path out = disk / "s", err = dir_ / "err.txt";
    const int rc = std::system((bin + " study " + file + " -q -j 2 --out " + out.string() + " 2> " + err.string()).c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) != 0) << "status " << rc;
    std::ifstream in(err);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THAT(text, ::testing::AnyOf(HasSubstr("disk is full"), HasSubstr("disk full"), HasSubstr("KiB free")))
        << text;
    {
      sqlite3* db = nullptr;
      ASSERT_EQ(sqlite3_open_v2((out / "results.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
      sqlite3_stmt* st = nullptr;
      ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr), SQLITE_OK);
      ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
      EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "ok");
      sqlite3_finalize(st);
      sqlite3_close(db);
    }
    const std::size_t kept = stored_events(out / "results.db", s).size();
    EXPECT_LE(kept, whole.size());
    ASSERT_EQ(mount("tmpfs", disk.c_str(), "tmpfs", MS_REMOUNT, "size=32m"), 0);
    ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + out.string()).c_str()), 0)
        << "the study did not resume after " << kept << " stored events";
    expect_same(stored_events(out / "results.db", s), whole);
    EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  }
}

TEST_F(Study, MpiRanksStoreTheSameResultsAsThreads) {
  if (!mpi_built()) GTEST_SKIP() << "built without MPI (install libopenmpi-dev and openmpi-bin)";
  const std::string file = (dir_ / "tiny.toml").string();
  std::ofstream(file) << kTiny;
  const StudyDef s = parse_study(kTiny, "tiny");
  const std::string bin = FRAGSIM_BINARY;
  ASSERT_EQ(std::system((bin + " study " + file + " -q -j 2 --out " + (dir_ / "threads").string()).c_str()), 0);
  // OpenMPI's plugins are dlclose()d before exit, so LeakSanitizer sees their one-time
  // allocations as "<unknown module>" and no suppression can name them: the MPI ranks run
  // without leak detection (the threads run above keeps it). docs/RELIABILITY.md.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string env = asan ? "ASAN_OPTIONS='" + std::string(asan) + ":detect_leaks=0' " : "";
  const std::string mpi = env + "mpirun --allow-run-as-root --oversubscribe -np 2 " + bin + " study " + file +
                          " -q --out " + (dir_ / "mpi").string();
  ASSERT_EQ(std::system(mpi.c_str()), 0) << mpi;
  const auto a = stored_events(dir_ / "threads" / "results.db", s);
  EXPECT_EQ(a.size(), 14u);
  expect_same(stored_events(dir_ / "mpi" / "results.db", s), a);
  ResultsStore ta = ResultsStore::open(dir_ / "threads" / "results.db", study_hash(s), study_to_toml(s), false);
  ResultsStore tb = ResultsStore::open(dir_ / "mpi" / "results.db", study_hash(s), study_to_toml(s), false);
  for (const char* k : {"E_s_calibration", "threshold:R=3:seed=1", "threshold:R=4:seed=1"}) {
    ASSERT_TRUE(ta.get_meta(k).has_value()) << k;
    EXPECT_EQ(ta.get_meta(k), tb.get_meta(k)) << k;
  }
}

TEST_F(Study, MpiRanksWithTwoThreadsPerEventStoreWhatOneThreadStores) {
  if (!mpi_built()) GTEST_SKIP() << "built without MPI (install libopenmpi-dev and openmpi-bin)";
  // run.threads = 2: every event of every rank on two OpenMP threads (docs/CLUSTER.md).
  const char* kSmall = "[study]\nname = \"threads\"\nradii = [4.0]\neta = [0.5, 1.2]\nn_events = 2\n"
                       "calibration_events = 1\nthreshold_events = 0\npicture_eta = []\n";
  const std::string one = std::string(kSmall) + "[run]\nthreads = 1\n", two = std::string(kSmall) + "[run]\nthreads = 2\n";
  std::ofstream(dir_ / "one.toml") << one;
  std::ofstream(dir_ / "two.toml") << two;
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string env = asan ? "ASAN_OPTIONS='" + std::string(asan) + ":detect_leaks=0' " : "";
  const std::string bin = FRAGSIM_BINARY;
  for (const char* name : {"one", "two"}) {
    const std::string mpi = env + "mpirun --allow-run-as-root --oversubscribe -np 2 " + bin + " study " +
                            (dir_ / (std::string(name) + ".toml")).string() + " -q --out " + (dir_ / name).string();
    ASSERT_EQ(std::system(mpi.c_str()), 0) << mpi;
  }
  auto events = [&](const char* name, const std::string& text) {
    std::vector<EventRecord> v = stored_events(dir_ / name / "results.db", parse_study(text, name));
    for (EventRecord& e : v) e.key.config_hash.clear();  // run.threads is part of the study's hash
    return v;
  };
  const auto a = events("one", one), b = events("two", two);
  EXPECT_EQ(a.size(), 5u);
  expect_same(a, b);
  std::uint64_t broken = 0;
  for (const EventRecord& e : a) broken += e.broken;
  EXPECT_GT(broken, 0u) << "events without breaks would test less";
}

TEST_F(Study, CliRefusesAnotherStudyAndNewStudyKeepsTheOldResults) {
  const std::string a = (dir_ / "a.toml").string(), b = (dir_ / "b.toml").string();
  std::ofstream(a) << "[study]\nradii = [3.0]\neta = [0.5]\nn_events = 1\ncalibration_events = 1\n"
                      "threshold_events = 0\npicture_eta = []\n";
  std::ofstream(b) << "[study]\nradii = [3.0]\neta = [0.5]\nn_events = 2\ncalibration_events = 1\n"
                      "threshold_events = 0\npicture_eta = []\n";
  const std::string bin = FRAGSIM_BINARY, out = " -q --out " + (dir_ / "s").string();
  ASSERT_EQ(std::system((bin + " study " + a + out).c_str()), 0);
  const int refused = std::system((bin + " study " + b + out + " 2> " + (dir_ / "err.txt").string()).c_str());
  EXPECT_EQ(WEXITSTATUS(refused), 2);
  std::ifstream err(dir_ / "err.txt");
  const std::string msg((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_THAT(msg, HasSubstr("n_events"));
  ASSERT_EQ(std::system((bin + " study " + b + out + " --new-study").c_str()), 0);
  int kept = 0;
  for (const auto& f : fs::directory_iterator(dir_ / "s")) {
    kept += f.path().filename().string().rfind("results-", 0) == 0 && f.path().extension() == ".db";
  }
  EXPECT_EQ(kept, 1);  // the first study's store, renamed, not deleted
}

TEST_F(Study, ADifferentStudyIsRefusedOnAnExistingStore) {
  const StudyDef s = parse_study(kTiny, "tiny");
  {
    ResultsStore st = ResultsStore::open(dir_ / "r.db", study_hash(s), study_to_toml(s), true);
    st.put_meta("E_s_calibration", "1e6");
  }
  StudyDef other = s;
  other.n_events = 5;
  try {
    ResultsStore::open(dir_ / "r.db", study_hash(other), study_to_toml(other), false);
    ADD_FAILURE() << "a second configuration was accepted";
  } catch (const StoreError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("n_events"));
  }
}

TEST_F(Study, AStoreOfTheEarlierCollisionPhaseIsRefusedAtTheNewDefaultAndResumedAtItsOwnValue) {
  // run.t_1_crossings came with a default (10) other than the value every study had before
  // (20): the canonical TOML leaves the key out at 20, so a store written before the key
  // existed keeps its hash at 20 and is refused at 10, with the differing line named.
  const StudyDef now = parse_study(kTiny, "tiny");
  ASSERT_EQ(now.base.run.t_1_crossings, 10.0);
  StudyDef before = now;
  before.base.run.t_1_crossings = 20.0;
  const std::string before_text = study_to_toml(before);
  EXPECT_EQ(before_text.find("\nt_1_crossings ="), std::string::npos) << before_text;
  EXPECT_NE(study_to_toml(now).find("\nt_1_crossings = 10.0"), std::string::npos);
  EXPECT_NE(study_hash(now), study_hash(before));
  { ResultsStore st = ResultsStore::open(dir_ / "t1.db", study_hash(before), before_text, true); }
  try {
    ResultsStore::open(dir_ / "t1.db", study_hash(now), study_to_toml(now), false);
    ADD_FAILURE() << "a store of t_1 = 20 crossings was resumed at 10";
  } catch (const StoreError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("t_1_crossings = 10.0"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("to resume it, add t_1_crossings = 20.0 under [run] in the study file"));
  }
  // No such hint where the key is on both sides (another value of it, not an older store).
  StudyDef at15 = now;
  at15.base.run.t_1_crossings = 15.0;
  { ResultsStore st = ResultsStore::open(dir_ / "t15.db", study_hash(at15), study_to_toml(at15), true); }
  try {
    ResultsStore::open(dir_ / "t15.db", study_hash(now), study_to_toml(now), false);
    ADD_FAILURE() << "a store of t_1 = 15 crossings was resumed at 10";
  } catch (const StoreError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("-t_1_crossings = 15.0"));
    EXPECT_THAT(std::string(e.what()), Not(HasSubstr("to resume it, add")));
  }
  const StudyDef again = parse_study(std::string(kTiny) + "\n[run]\nt_1_crossings = 20\n", "tiny at 20");
  EXPECT_EQ(study_hash(again), study_hash(before));
  ResultsStore::open(dir_ / "t1.db", study_hash(again), study_to_toml(again), false);
}

}  // namespace
}  // namespace fragsim

namespace fragsim {
namespace {

// A run of a study records its eta with the study's E_s (issue 22): the final-state pictures of
// a study get their run's summary beside them, whose eta is the picture's eta (the study's speed
// v0 = eta sqrt(2 N_c E_s / M_eff) makes E_0 = eta^2 N_c E_s exactly, up to round-off) and whose
// inputs give the speed that eta gave.
using StudyPictures = testing_study::StudyFolderTest;

TEST_F(StudyPictures, APicturesRunRecordsItsEtaWithTheStudysEs) {
  const StudyDef def = parse_study(kTiny, "tiny.toml");
  const fs::path png = dir_ / "final_R3_eta0.8.png";
  const nlohmann::json task = {{"kind", "picture"}, {"R", 3.0}, {"eta", 0.8}, {"E_s", 1.3e6}, {"png", png.string()}};
  EXPECT_EQ(execute_study_task(def, task.dump()), "{}");
  ASSERT_TRUE(fs::exists(png));
  ASSERT_TRUE(fs::exists(dir_ / "final_R3_eta0.8.json"));
  nlohmann::json s;
  std::ifstream(dir_ / "final_R3_eta0.8.json") >> s;
  const nlohmann::json& eta = s.at("eta");
  EXPECT_NEAR(eta.at("value").get<double>(), 0.8, 1e-12);
  EXPECT_EQ(eta.at("E_s_erg").get<double>(), 1.3e6);
  EXPECT_EQ(eta.at("study"), "tiny");
  const double N_c = s.at("derived").at("N_c_breakable").get<double>();
  const double M = s.at("derived").at("M_eff_g").get<double>();
  EXPECT_NEAR(s.at("inputs").at("collision").at("v0").get<double>(), 0.8 * std::sqrt(2.0 * N_c * 1.3e6 / M),
              1e-9 * s.at("inputs").at("collision").at("v0").get<double>());
}

}  // namespace
}  // namespace fragsim
