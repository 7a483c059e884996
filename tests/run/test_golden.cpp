// Golden regression data (tests/golden/): a change of the physics shows up as a failing test
// and, once accepted, as a diff of a data file, never as silence.
//
// - beam_law.csv is the beam law of MODEL.md section 2 computed independently, by
//   scripts/golden_beam.py (plain Python from the model's formulas, not from this code).
// - study_tiny.json holds every stored event and study result of a small study (two
//   radii, calibration, threshold, grid), all but the wall-clock times and the code
//   version. It was made by the code before the restructuring of the layers and records
//   (FRAGSIM_GOLDEN_BINARY names the binary that runs the study; default, this build's),
//   so it showed that the restructuring changed no result. It was regenerated once since,
//   for the narrow phase with hints (issue 20): only round-off moved (energies and ledger
//   errors in the 13th to 9th digit); every broken beam, fragment and count stayed the same.
// - collision_small.json is the summary of one small collision (unequal discs, off centre,
//   with breaking). It has no independent derivation; it pins today's behaviour. After a
//   deliberate change of the physics, regenerate it with
//     FRAGSIM_UPDATE_GOLDEN=1 build/release/fragsim_tests --gtest_filter='Golden.*'
//   and commit the diff with the change that caused it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "dynamics/beam.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/output/outputs.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path golden_dir() { return fs::path(__FILE__).parent_path().parent_path() / "golden"; }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

TEST(Golden, BeamLawMatchesTheIndependentDerivation) {
  std::ifstream in(golden_dir() / "beam_law.csv");
  ASSERT_TRUE(in) << "missing " << (golden_dir() / "beam_law.csv");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  ASSERT_EQ(head.size(), 24u);
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> v;
    for (const std::string& c : split(line)) v.push_back(std::stod(c));
    ASSERT_EQ(v.size(), head.size()) << line;
    const double L0 = v[0], w = v[1], h = v[2], Y = v[3], nu = v[4];
    const bool eb = v[5] != 0.0;
    BeamConst c = beam_constants(L0, w, h, Y, Y / (2.0 * (1.0 + nu)), eb);
    c.alpha0 = v[6];
    c.phi_i0 = v[7];
    c.phi_j0 = v[8];
    const BeamEval e = eval_beam(v[9], v[10], v[11], v[12], c);
    const double got[11] = {c.k_a, c.k_s, c.k_q, e.eps, e.theta_i, e.theta_j, e.U, e.fx_i, e.fy_i, e.T_i, e.T_j};
    // Scales of the groups of quantities, so that a component that is zero by symmetry
    // is compared against the size of its partners.
    const double f_scale = std::max(std::fabs(v[20]), std::fabs(v[21]));
    const double t_scale = std::max(std::fabs(v[22]), std::fabs(v[23]));
    const double a_scale = std::max({std::fabs(v[16]), std::fabs(v[17]), std::fabs(v[18]), 1e-3});
    const double scale[11] = {v[13], v[14], v[15], a_scale, a_scale, a_scale, v[19], f_scale, f_scale, t_scale, t_scale};
    for (int k = 0; k < 11; ++k) {
      EXPECT_NEAR(got[k], v[13 + k], 1e-10 * std::fabs(scale[k]) + 1e-300)
          << head[13 + k] << " in row " << rows + 1;
    }
    ++rows;
  }
  EXPECT_GE(rows, 40);
}

/// The golden collision: unequal discs (R_A = 3, R_B = 2 cm), off centre (b = 1 cm), fast
/// enough to break beams on a non-default lattice and material.
RunConfig golden_collision() {
  RunConfig c;
  c.lattice.a = 0.6;
  c.material.h = 0.7;
  c.material.rho = 2.5;
  c.collision.R_A = 3.0;
  c.collision.R_B = 2.0;
  c.collision.b = 1.0;
  c.collision.seed = 5;
  c.collision.v0 = 0.04 * std::sqrt(c.material.Y_b / c.material.rho);
  // The collision phase of the rule the golden file was written with (t_1 = 20 x 2R/c until
  // the default became 10 crossings, docs/MATERIAL.md): this run ends its phase at t_1.
  c.run.t_1_crossings = 20.0;
  return c;
}

/// Compares two summaries: the same keys, strings and integers equal, doubles to 1e-9.
void expect_same_json(const json& got, const json& want, const std::string& where) {
  ASSERT_EQ(got.type_name(), std::string(want.type_name())) << where;
  if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      ASSERT_TRUE(got.contains(it.key())) << where << "." << it.key() << " is missing";
      expect_same_json(got.at(it.key()), it.value(), where + "." + it.key());
    }
    for (auto it = got.begin(); it != got.end(); ++it) {
      EXPECT_TRUE(want.contains(it.key())) << where << "." << it.key() << " is new: regenerate the golden file";
    }
  } else if (want.is_array()) {
    ASSERT_EQ(got.size(), want.size()) << where;
    for (std::size_t k = 0; k < want.size(); ++k) expect_same_json(got[k], want[k], where + "[" + std::to_string(k) + "]");
  } else if (want.is_number_float()) {
    const double a = got.get<double>(), b = want.get<double>();
    EXPECT_NEAR(a, b, 1e-9 * std::fabs(b) + 1e-300) << where;
  } else {
    EXPECT_EQ(got, want) << where;
  }
}

TEST(Golden, SmallCollisionSummaryIsUnchanged) {
  const RunConfig cfg = golden_collision();
  Simulation col(cfg);
  json s = run_summary(cfg, col.run(), false);
  s.erase("code_version");
  // The golden run must exercise what it pins: breaking, and more than two fragments.
  ASSERT_GT(s.at("fragments").size(), 2u);
  const fs::path file = golden_dir() / "collision_small.json";
  if (std::getenv("FRAGSIM_UPDATE_GOLDEN")) {
    std::ofstream(file) << s.dump(1) << "\n";
    GTEST_SKIP() << "wrote " << file;
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << "missing " << file << ": run with FRAGSIM_UPDATE_GOLDEN=1 to create it";
  json want = json::parse(in);
  // What changed in the summary's form, not in the run, since the golden file was written
  // (issue 22), checked here and then left out of the comparison of everything else:
  // - "eta", added: a plain run has no study's E_s, so its eta is null with the formula;
  // - a fragment's "body" is 0 (disc A) or 1 (disc B), as in the store, VTK and Python; the
  //   golden file has "A" and "B";
  // - "inputs.run.t_1_crossings", added with the default of 10: this run sets the 20 the
  //   golden file's run had.
  if (!want.at("inputs").at("run").contains("t_1_crossings")) {
    EXPECT_EQ(s.at("inputs").at("run").at("t_1_crossings").get<double>(), 20.0);
    s["inputs"]["run"].erase("t_1_crossings");
  }
  if (!want.contains("eta")) {
    const json& eta = s.at("eta");
    EXPECT_TRUE(eta.at("value").is_null());
    EXPECT_TRUE(eta.at("E_s_erg").is_null());
    EXPECT_NE(eta.at("formula").get<std::string>().find("sqrt(E_0_erg / (N_c_breakable E_s))"), std::string::npos);
    EXPECT_EQ(eta.at("N_c_breakable"), s.at("derived").at("N_c_breakable"));
    EXPECT_DOUBLE_EQ(eta.at("E_0_erg").get<double>(), s.at("derived").at("E_0_erg").get<double>());
    s.erase("eta");
  }
  for (json& f : want.at("fragments")) {
    if (f.at("body").is_string()) f["body"] = f.at("body") == "A" ? 0 : 1;
  }
  expect_same_json(s, want, "summary");
}

TEST(Golden, SmallStudyStoreIsUnchanged) {
  const char* text = "[study]\nname = \"tiny\"\nradii = [3.0, 4.0]\neta = [0.2, 0.5, 1.0]\nn_events = 2\n"
                     "calibration_events = 2\nthreshold_events = 1\npicture_eta = []\n"
                     // the collision phase of the rule the golden file was written with; the
                     // key at that value leaves the study's hash as it was
                     "[run]\nt_1_crossings = 20\n";
  const fs::path dir = fs::temp_directory_path() / ("fragsim_golden_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << text;
  const char* other = std::getenv("FRAGSIM_GOLDEN_BINARY");
  const std::string bin = other ? other : FRAGSIM_BINARY;
  const std::string cmd = bin + " study " + (dir / "tiny.toml").string() + " -q -j 2 --out " + (dir / "s").string() +
                          " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const StudyDef def = parse_study(text, "tiny");
  ResultsStore store = ResultsStore::open(dir / "s" / "results.db", study_hash(def), study_to_toml(def), false);
  std::vector<EventRecord> events = store.load_all();
  std::sort(events.begin(), events.end(), [](const EventRecord& a, const EventRecord& b) {
    return std::tie(a.key.variant, a.key.R, a.key.eta_index, a.key.seed) <
           std::tie(b.key.variant, b.key.R, b.key.eta_index, b.key.seed);
  });
  json got = {{"events", json::array()}, {"meta", json::object()}};
  for (const EventRecord& e : events) {
    json j = json::parse(event_to_json(e));
    j.erase("wall");
    j.erase("code_version");
    got["events"].push_back(j);
  }
  for (const std::string& k : {calibration_meta_key(), threshold_meta_key(3.0, 1), threshold_meta_key(4.0, 1)}) {
    const auto v = store.get_meta(k);
    ASSERT_TRUE(v.has_value()) << k;
    got["meta"][k] = json::parse(*v);  // a number, or an object of numbers
  }
  fs::remove_all(dir);
  ASSERT_EQ(got["events"].size(), 14u);  // 2 calibration + 12 grid events
  const fs::path file = golden_dir() / "study_tiny.json";
  if (std::getenv("FRAGSIM_UPDATE_GOLDEN")) {
    std::ofstream(file) << got.dump(1) << "\n";
    GTEST_SKIP() << "wrote " << file << " with " << bin;
  }
  std::ifstream in(file);
  ASSERT_TRUE(in) << "missing " << file << ": run with FRAGSIM_UPDATE_GOLDEN=1 to create it";
  expect_same_json(got, json::parse(in), "study");
}

}  // namespace
}  // namespace fragsim
