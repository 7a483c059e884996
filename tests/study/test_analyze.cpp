// `fragsim analyze` works on the store alone: E_s is re-measured from the grid events,
// calibration events stay out of the averages, every figure gets its data file.
#include <unistd.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fragsim/report/report.hpp"
#include "study/analyze.hpp"
#include "study/event_fixtures.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"
#include "study/study_fixtures.hpp"

namespace fs = std::filesystem;

namespace fragsim {
namespace {

std::size_t rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) ++n;
  return n == 0 ? 0 : n - 1;  // without the header
}

/// An empty folder of this name in the temporary directory.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The columns of a CSV by name: header -> the values of its rows, in order.
std::map<std::string, std::vector<double>> read_csv(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t k = 0;
    for (std::string c; std::getline(r, c, ','); ++k) cols[names.at(k)].push_back(std::stod(c));
    EXPECT_EQ(k, names.size()) << line;
  }
  return cols;
}

/// A small study: radii 3 and 4 cm, four eta, two events per grid point.
StudyDef small_study(const std::string& name, int calibration_events, int threshold_events) {
  return parse_study("[study]\nname = \"" + name +
                         "\"\nradii = [3.0, 4.0]\neta = [0.3, 0.6, 1.0, 1.4]\nn_events = 2\n"
                         "calibration_events = " + std::to_string(calibration_events) +
                         "\nthreshold_events = " + std::to_string(threshold_events) + "\npicture_eta = []\n",
                     name);
}

TEST(Analyze, FromTheStoreAlone) {
  const fs::path dir = fresh_dir("fragsim_analyze_test");
  const StudyDef s = small_study("tiny", 2, 1);
  {
    ResultsStore st = ResultsStore::open(dir / "results.db", study_hash(s), study_to_toml(s), true);
    run_study(s, st, {});
  }
  ResultsStore st = ResultsStore::open_existing(dir / "results.db");
  const nlohmann::json a = analysis_json(analyze_study(st, dir / "report"));
  double ER = 0, NB = 0;
  for (const EventRecord& e : st.load_all()) {
    if (e.key.eta_index < 0) continue;
    ER += e.E_R;
    NB += e.broken;
  }
  ASSERT_GT(NB, 0.0);
  // The calibrated E_s fixes the axis; the pooled mean energy per break is a diagnostic.
  EXPECT_DOUBLE_EQ(a.at("E_s").get<double>(), std::stod(*st.get_meta("E_s_calibration")));
  EXPECT_DOUBLE_EQ(a.at("E_s_pooled").get<double>(), ER / NB);
  // eta_0 = sqrt(<E_d> / E_b), E_b = <N_c> E_s (not the mean of per-event values).
  for (const auto& t : a.at("threshold")) {
    const double want = std::sqrt(t.at("E_d").get<double>() / (t.at("N_c").get<double>() * a.at("E_s").get<double>()));
    EXPECT_DOUBLE_EQ(t.at("eta_0").get<double>(), want);
  }
  // Every event's eta is v0 / sqrt(2 N_c E_s / M) with the calibrated E_s: the nominal eta.
  for (const EventRecord& e : st.load_all()) {
    if (e.key.eta_index < 0) continue;
    EXPECT_NEAR(e.v0 / std::sqrt(2.0 * e.N_c_breakable * a.at("E_s").get<double>() / (e.M_A + e.M_B)), e.eta_nominal,
                1e-12 * e.eta_nominal);
  }
  EXPECT_EQ(a.at("events").get<int>(), 18);       // 2 calibration + 16 grid events
  EXPECT_EQ(a.at("grid_events").get<int>(), 16);
  EXPECT_EQ(a.at("threshold").size(), 2u);
  EXPECT_GT(a.at("threshold")[0].at("E_d").get<double>(), 0.0);
  const fs::path d = dir / "report" / "data";
  EXPECT_EQ(rows(d / "fig03_epsR.csv"), 4u);        // one row per eta of the largest R
  EXPECT_EQ(rows(d / "fig05_epsR_by_R.csv"), 8u);   // every R
  EXPECT_EQ(rows(d / "fig02_energy.csv"), 4u);
  EXPECT_GT(rows(d / "fig06_F_eta.csv"), 4u);
  EXPECT_TRUE(fs::exists(d / "analysis.json"));
  testing_study::expect_analysis_round_trips(d / "analysis.json");
  // eps_R of each grid point is the mean over its events.
  std::ifstream in(d / "fig03_epsR.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  double mean_first = 0.0;
  int n = 0;
  for (const EventRecord& e : st.load_all()) {
    if (e.key.R == 4.0 && e.key.eta_index == 0) {
      mean_first += e.E_R / e.E_0;
      ++n;
    }
  }
  ASSERT_EQ(n, 2);
  EXPECT_NEAR(std::stod(first.substr(first.find(',') + 1)), mean_first / n, 1e-9 * (1 + mean_first));
  // Beside it, 1 - K_rigid/E_0 over the same events (figure 3's second curve).
  double not_rigid = 0.0;
  for (const EventRecord& e : st.load_all()) {
    if (e.key.R == 4.0 && e.key.eta_index == 0) not_rigid += 1.0 - (e.K_trans + e.K_rot) / e.E_0;
  }
  const auto f3 = read_csv(d / "fig03_epsR.csv");
  ASSERT_EQ(f3.at("one_minus_K_rigid").size(), 4u);
  EXPECT_NEAR(f3.at("one_minus_K_rigid")[0], not_rigid / n, 1e-9);
  EXPECT_GT(f3.at("one_minus_K_rigid_se")[0], 0.0);
  // Figure 18's four parts at every point of every R add up to 1 with the ledger error (the ledger's
  // identity, E_0 = E_R + K_trans + K_rot + K_internal + U + E_diss + error): a part lost or counted
  // twice breaks it.
  const auto f18 = read_csv(d / "fig18_energy_stack.csv");
  ASSERT_EQ(f18.at("R").size(), 8u);
  for (std::size_t r = 0; r < 8; ++r) {
    const double sum = f18.at("E_R")[r] + f18.at("K_rigid")[r] + f18.at("E_diss")[r] + f18.at("left")[r];
    EXPECT_NEAR(sum + f18.at("ledger_error")[r], 1.0, 1e-9) << "row " << r;
    EXPECT_GT(f18.at("K_rigid")[r], 0.0);
    EXPECT_GE(f18.at("E_R")[r], 0.0);
  }
  // The rigid part is the one 1 - K_rigid/E_0 leaves out, at the largest R.
  for (std::size_t r = 0, i = 0; r < 8; ++r) {
    if (f18.at("R")[r] != 4.0) continue;
    EXPECT_NEAR(f18.at("K_rigid")[r], 1.0 - f3.at("one_minus_K_rigid")[i++], 1e-9);
  }
  fs::remove_all(dir);
}

std::size_t occurrences(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + 1)) ++n;
  return n;
}

/// A plausible stored event of a synthetic study: equal discs of 1 g, the larger eta
/// the more pieces; t_sim = (10 + 5 seed + eta_index) wave crossings.
EventRecord synthetic_event(const std::string& hash, double R, int eta_index, std::uint64_t seed) {
  EventRecord e = testing_events::make_event(seed, 0, R, eta_index, hash);
  const double i = std::max(eta_index, 0);
  e.N_c_breakable = 1000;
  e.M_A = e.M_B = 1.0;
  e.M_tot = e.M_eff = 2.0;
  e.v0 = 100.0 * (i + 1.0);
  e.E_0 = e.v0 * e.v0;
  e.E_R = 0.1 * e.E_0 * (i + 1.0) / 4.0;
  e.broken = static_cast<std::uint32_t>(10 * (i + 1) + static_cast<double>(seed));
  e.max_rel_error = 1e-6 * (1.0 + static_cast<double>(seed) + 10.0 * i) * R;
  e.wave_time = 2.0 * R / 1e5;
  e.t_sim = e.wave_time * (10.0 + 5.0 * static_cast<double>(seed) + i);
  e.relaxed = true;
  e.end.rule = "relaxed";
  for (int body = 0; body < 2; ++body) {
    e.fragments.push_back({body, 0.9 - 0.2 * i, 40, 1.0, 0.0});
    for (int k = 0; k <= eta_index; ++k) e.fragments.push_back({body, (0.1 + 0.2 * i) / (i + 1.0), 5, 2.0, 1.0});
  }
  std::stable_sort(e.fragments.begin(), e.fragments.end(),
                   [](const Fragment& a, const Fragment& b) { return a.mass > b.mass; });
  return e;
}

/// An event whose three fragments move along the direction theta_deg (from +x) as seen from
/// their own disc, in the frame of the system's centre of mass, which itself moves at `drift`:
/// the largest (A, 1.2 g) at 5 cm/s along d = (cos theta, sin theta), the second (B, 0.6 g) at
/// -4 d and a small one of B (0.2 g) at -18 d, so that the momentum is (M_tot drift).
EventRecord moving_event(const std::string& hash, double R, int eta_index, std::uint64_t seed, double theta_deg,
                         double spin1, double spin2, std::array<double, 2> drift) {
  EventRecord e = synthetic_event(hash, R, eta_index, seed);
  const double t = theta_deg * std::numbers::pi / 180.0, dx = std::cos(t), dy = std::sin(t);
  e.fragments.clear();
  auto add = [&](int body, double m, double speed, double spin) {
    Fragment& f = e.fragments.emplace_back();
    f.body = body;
    f.mass = m;
    f.polygons = 10;
    f.vx = speed * dx + drift[0];
    f.vy = speed * dy + drift[1];
    f.cx = f.cy = f.kinetic = f.K_rot = 1.0;
    f.spin = spin;
  };
  add(0, 1.2, 5.0, spin1);
  add(1, 0.6, -4.0, spin2);
  add(1, 0.2, -18.0, 0.5);
  return e;
}

TEST(Analyze, LargestFragmentsTheirSpinAndDirection) {
  const fs::path dir = fresh_dir("fragsim_analyze_largest");
  const StudyDef s = small_study("largest", 1, 0);
  const std::string hash = study_hash(s);
  ResultsStore st = ResultsStore::open(dir / "results.db", hash, study_to_toml(s), true);
  st.put(synthetic_event(hash, 4.0, -1, 1));
  st.put_meta("E_s_calibration", "100");
  // The direction of each seed (1, 2) at each eta_index: sideways, back (on both sides of
  // 180 degrees), and two pairs of forward angles. Seed 2's frame drifts: nothing may change.
  const double theta[4][2] = {{90.0, 90.0}, {179.0, -179.0}, {30.0, 40.0}, {0.0, -20.0}};
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (double R : s.radii) {
    for (int i = 0; i < 4; ++i) {
      for (std::uint64_t seed : {1u, 2u}) {
        const std::array<double, 2> drift = seed == 1 ? std::array<double, 2>{0.0, 0.0} : std::array<double, 2>{7.0, -2.0};
        st.put(moving_event(hash, R, i, seed, theta[i][seed - 1], seed == 1 ? 2.5 : -2.5, seed == 1 ? 1.0 : 3.0,
                            drift));
      }
    }
  }
  // An event stored before schema 4 (no spin) at R = 3, eta_index 0.
  EventRecord old = moving_event(hash, 3.0, 0, 3, 90.0, nan, nan, {0.0, 0.0});
  for (Fragment& f : old.fragments) f.cx = f.cy = f.kinetic = f.spin = f.K_rot = nan;
  st.put(old);

  const nlohmann::json a = analysis_json(analyze_study(st, dir / "report"));
  auto c = read_csv(dir / "report" / "data" / "largest_fragments.csv");
  ASSERT_EQ(c["R"].size(), 16u);  // 2 R x 4 eta x the largest and the second largest
  for (const char* col : {"variant", "R", "eta_index", "eta", "rank", "events", "mass_fraction", "mass_fraction_se",
                          "speed", "speed_se", "spin", "spin_se", "spin_events", "spin_missing", "angle_deg",
                          "angle_deg_se"})
    EXPECT_EQ(c[col].size(), 16u) << col;
  ASSERT_EQ(a.at("largest_fragments").size(), 16u);
  EXPECT_EQ(a.at("largest_fragments_events_without_spin"), 1);
  for (std::size_t k = 0; k < 16; ++k) {
    const double R = c["R"][k];
    const int i = static_cast<int>(c["eta_index"][k]), rank = static_cast<int>(c["rank"][k]);
    SCOPED_TRACE("R " + std::to_string(R) + " eta_index " + std::to_string(i) + " rank " + std::to_string(rank));
    const bool with_old = R == 3.0 && i == 0;
    EXPECT_EQ(c["variant"][k], 0.0);
    EXPECT_EQ(c["events"][k], with_old ? 3.0 : 2.0);
    // m / M_tot with M_tot = 2 g; speeds in the centre-of-mass frame, the drift taken out.
    EXPECT_NEAR(c["mass_fraction"][k], rank == 0 ? 0.6 : 0.3, 1e-12);
    EXPECT_NEAR(c["mass_fraction_se"][k], 0.0, 1e-12);
    EXPECT_NEAR(c["speed"][k], rank == 0 ? 5.0 : 4.0, 1e-9);
    // |spin|: the old event is left out, and counted.
    EXPECT_EQ(c["spin_events"][k], 2.0);
    EXPECT_EQ(c["spin_missing"][k], with_old ? 1.0 : 0.0);
    EXPECT_NEAR(c["spin"][k], rank == 0 ? 2.5 : 2.0, 1e-12);
    EXPECT_NEAR(c["spin_se"][k], rank == 0 ? 0.0 : 1.0, 1e-12);
    // The second largest is of disc B and moves at -4 d: folded by B's 180-degree turn it
    // has the direction of the largest (of A, at 5 d).
    const double want[4] = {90.0, 180.0, 35.0, -10.0}, want_se[4] = {0.0, 1.0, 5.0, 10.0};
    if (i == 1) {
      EXPECT_NEAR(std::fabs(c["angle_deg"][k]), 180.0, 1e-9);  // not 0, the mean of 179 and -179
    } else {
      EXPECT_NEAR(c["angle_deg"][k], want[i], 1e-9);
    }
    EXPECT_NEAR(c["angle_deg_se"][k], want_se[i], 1e-9);
    const nlohmann::json& j = a.at("largest_fragments")[k];
    EXPECT_EQ(j.at("rank"), rank);
    EXPECT_EQ(j.at("eta_index"), i);
    EXPECT_DOUBLE_EQ(j.at("speed").at("value").get<double>(), c["speed"][k]);
    EXPECT_EQ(j.at("spin_missing"), with_old ? 1 : 0);
  }
  // fragments.csv has every field of a fragment, nan where the store has none.
  {
    std::ifstream in(dir / "report" / "data" / "fragments.csv");
    std::string header, text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    header = text.substr(0, text.find('\n'));
    EXPECT_EQ(header, "event,rank,body,mass,polygons,vx,vy,cx,cy,kinetic,spin,K_rot");
    EXPECT_NE(text.find(",nan,nan,nan,nan,nan\n"), std::string::npos);
  }
  // The report's table of the largest fragments.
  write_report(dir / "report", dir / "pictures");
  std::ifstream in(dir / "report" / "index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto t = html.find("id=\"largest-fragments\"");
  ASSERT_NE(t, std::string::npos);
  const std::string table = html.substr(t, html.find("</section>", t) - t);
  EXPECT_NE(table.find("R = 4 cm"), std::string::npos) << table;
  EXPECT_EQ(occurrences(table, "<tr>"), 5u) << table;  // the header and the four eta
  fs::remove_all(dir);
}

TEST(Analyze, CappedEventsAreCountedPerGridPointAndWarnedInTheReport) {
  const fs::path dir = fresh_dir("fragsim_analyze_capped_test");
  const StudyDef s = small_study("capped", 1, 0);
  const std::string hash = study_hash(s);
  ResultsStore st = ResultsStore::open(dir / "results.db", hash, study_to_toml(s), true);
  EventRecord cal = synthetic_event(hash, 4.0, -1, 1);
  st.put(cal);
  st.put_meta("E_s_calibration", "100");
  double worst_capped_point = 0.0;
  for (double R : s.radii) {
    for (int i = 0; i < 4; ++i) {
      for (std::uint64_t seed : {1u, 2u}) {
        EventRecord e = synthetic_event(hash, R, i, seed);
        if (R == 4.0 && i == 2) {
          worst_capped_point = std::max(worst_capped_point, e.max_rel_error);
          if (seed == 1) {  // the capped event is not the one with the largest error
            e.end.rule = EventRecord::kTimeCapRule;
            e.relaxed = false;
          }
        }
        st.put(e);
      }
    }
  }
  const nlohmann::json a = analysis_json(analyze_study(st, dir / "report"));

  // Every grid point is listed; only (R = 4, eta_index 2) has a capped event.
  ASSERT_EQ(a.at("grid_points").size(), 8u);
  EXPECT_EQ(a.at("capped_events"), 1);
  EXPECT_EQ(a.at("capped_calibration_events"), 0);
  double eta_capped = 0.0;
  for (const auto& g : a.at("grid_points")) {
    const double R = g.at("R");
    const int i = g.at("eta_index");
    SCOPED_TRACE("R " + std::to_string(R) + " eta_index " + std::to_string(i));
    EXPECT_EQ(g.at("events"), 2);
    EXPECT_EQ(g.at("capped"), R == 4.0 && i == 2 ? 1 : 0);
    // The larger of the two events' max_rel_error (seed 2), whether capped or not.
    EXPECT_DOUBLE_EQ(g.at("max_rel_error").get<double>(), 1e-6 * (3.0 + 10.0 * i) * R);
    if (R == 4.0 && i == 2) eta_capped = g.at("eta");
  }
  EXPECT_DOUBLE_EQ(worst_capped_point, 1e-6 * 23.0 * 4.0);
  // The capped event stays in the averages: fig03 at eta_index 2 is the mean of both.
  EXPECT_EQ(a.at("grid_events"), 16);
  ASSERT_EQ(a.at("run_length").size(), 2u);
  for (const auto& r : a.at("run_length")) {
    EXPECT_EQ(r.at("events"), 8);
    EXPECT_EQ(r.at("capped"), r.at("R") == 4.0 ? 1 : 0);
    // Crossings 10 + 5 seed + eta_index: 15..18 and 20..23, median (18 + 20) / 2.
    EXPECT_DOUBLE_EQ(r.at("median_wave_crossings").get<double>(), 19.0);
    EXPECT_DOUBLE_EQ(r.at("median_steps").get<double>(), 100001.5);
  }
  {
    std::ifstream in(dir / "report" / "data" / "grid_points.csv");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str().rfind("R,eta_index,eta,events,capped,max_rel_error\n", 0), 0u) << text.str();
    EXPECT_NE(text.str().find("\n4,2,"), std::string::npos) << text.str();
    EXPECT_EQ(rows(dir / "report" / "data" / "grid_points.csv"), 8u);
  }

  // The report: the warning names the grid point, the table marks its row.
  write_report(dir / "report", dir / "pictures");
  std::ifstream in(dir / "report" / "index.html");
  std::stringstream page;
  page << in.rdbuf();
  const std::string html = page.str();
  const auto w = html.find("<div class=\"warning\" id=\"capped-warning\">");
  ASSERT_NE(w, std::string::npos);
  EXPECT_LT(w, html.find("id=\"provenance\""));  // at the top of the page
  const std::string warning = html.substr(w, html.find("</div>", w) - w);
  EXPECT_NE(warning.find("1 event reached the time cap"), std::string::npos) << warning;
  std::ostringstream eta;
  eta.precision(3);
  eta << eta_capped;
  EXPECT_NE(warning.find("R = 4 cm, η = " + eta.str() + " (1 of 2)"), std::string::npos) << warning << " / " << eta.str();
  EXPECT_EQ(warning.find("R = 3 cm"), std::string::npos) << warning;
  EXPECT_NE(html.find("<h3>Events per grid point</h3>"), std::string::npos);
  EXPECT_NE(html.find("<th>largest ledger error (fraction of E<sub>0</sub>)</th>"), std::string::npos);
  EXPECT_EQ(occurrences(html, "<tr class=\"capped\">"), 1u);
  EXPECT_NE(html.find("<td class=\"num\">19</td>"), std::string::npos);  // median wave crossings
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragsim

namespace fragsim {
namespace {

TEST(Analyze, EventRecordsSplitTheKineticEnergyAndFindTheJets) {
  // A violent event (eta 1.4 at R = 4): K = K_trans + K_rot + K_internal, K_trans and the
  // jets recomputed from the stored fragments, the breaking modes counted from the breaks.
  const StudyDef s = small_study("split", 1, 0);
  const EventKey key{"h", 0, 4.0, 0, 7};
  const EventRecord e = run_event(s, key, 1.4, 0.0, prior_E_s(s.base));
  ASSERT_GT(e.broken, 10u);
  EXPECT_NEAR(e.K_trans + e.K_rot + e.K_internal, e.final_energy.K, 1e-9 * e.final_energy.K);
  EXPECT_GE(e.K_internal, -1e-9 * e.final_energy.K);
  EXPECT_GE(e.K_rot, 0.0);
  double Kt = 0.0, px = 0.0, py = 0.0, M = 0.0;
  for (const Fragment& f : e.fragments) {
    Kt += 0.5 * f.mass * (f.vx * f.vx + f.vy * f.vy);
    px += f.mass * f.vx;
    py += f.mass * f.vy;
    M += f.mass;
  }
  EXPECT_NEAR(e.K_trans, Kt, 1e-12 * Kt);
  double jet_mass = 0.0;
  std::uint32_t jets = 0;
  for (const Fragment& f : e.fragments) {
    if (std::hypot(f.vx - px / M, f.vy - py / M) > 2.0 * e.v0) {
      jet_mass += f.mass;
      ++jets;
    }
  }
  EXPECT_EQ(e.jet_fragments, jets);
  EXPECT_NEAR(e.jet_mass, jet_mass, 1e-12 * M);
  EXPECT_LE(e.jet_K, e.final_energy.K * (1.0 + 1e-12));
  EXPECT_EQ(e.jet_K > 0.0, jets > 0);
  // The ledger closes with the split: E_0 = E_R + K + U + E_diss + error.
  const EnergySample& l = e.final_energy;
  EXPECT_NEAR(e.E_R + e.K_trans + e.K_rot + e.K_internal + l.U_beams + l.U_contacts + l.E_diss + e.ledger_error, e.E_0,
              1e-9 * e.E_0);
  EXPECT_LE(e.breaks_bending, e.broken);
  EXPECT_LE(e.breaks_compression, e.broken);
  EXPECT_GT(e.breaks_bending + e.breaks_compression, 0u);
}

TEST(Analyze, VariantsGetTheirOwnCalibrationAndRow) {
  const fs::path dir = fresh_dir("fragsim_analyze_variants");
  const StudyDef s = parse_study(R"([study]
name = "variants"
radii = [3.0]
eta = [0.6, 1.0, 1.4]
n_events = [1, 2, 1]
calibration_events = 1
threshold_events = 0
picture_eta = []
[study.vary]
"material.t_theta_deg" = [16.0]
)",
                                 "variants.toml");
  ASSERT_EQ(s.variants.size(), 2u);
  {
    ResultsStore st = ResultsStore::open(dir / "results.db", study_hash(s), study_to_toml(s), true);
    const StudyOutcome o = run_study(s, st, {});
    ASSERT_EQ(o.E_s_variants.size(), 2u);
    // A beam four times as tolerant of bending stores more energy when it breaks.
    EXPECT_GT(o.E_s_variants[1], o.E_s_variants[0]);
    EXPECT_EQ(o.events_run, 8u);
  }
  ResultsStore st = ResultsStore::open_existing(dir / "results.db");
  EXPECT_TRUE(st.get_meta(calibration_meta_key(0)));
  EXPECT_TRUE(st.get_meta(calibration_meta_key(1)));
  std::size_t per[2] = {0, 0};
  for (const EventRecord& e : st.load_all()) {
    if (e.key.eta_index >= 0) ++per[e.key.variant];
  }
  EXPECT_EQ(per[0], 4u);
  EXPECT_EQ(per[1], 4u);
  const nlohmann::json a = analysis_json(analyze_study(st, dir / "report"));
  ASSERT_EQ(a.at("variants").size(), 2u);
  EXPECT_EQ(a.at("variants")[1].at("name"), "material.t_theta_deg = 16.0");
  EXPECT_DOUBLE_EQ(a.at("variants")[1].at("E_s").get<double>(), std::stod(*st.get_meta(calibration_meta_key(1))));
  EXPECT_EQ(a.at("variants")[1].at("events").get<int>(), 4);
  EXPECT_TRUE(fs::exists(dir / "report" / "data" / "variants_epsR.csv"));
  testing_study::expect_analysis_round_trips(dir / "report" / "data" / "analysis.json");
  // The report draws them side by side: the table and figure 17.
  write_report(dir / "report", dir / "pictures");
  std::ifstream page(dir / "report" / "index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("id=\"variants\""), std::string::npos);
  EXPECT_NE(html.find("material.t_theta_deg = 16.0"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "report" / "variants_epsR.png"), 1000u);
  // Resuming runs nothing.
  EXPECT_EQ(run_study(s, st, {}).events_run, 0u);
}

TEST(Analyze, MassDistributionsKeepTheirEmptyBins) {
  // F(m) is written for every bin from the smallest to the largest mass, empty ones
  // with F = 0, so curves break at gaps; the counts add up to the pooled fragments.
  const fs::path dir = fresh_dir("fragsim_analyze_bins");
  const StudyDef s = small_study("bins", 1, 0);
  {
    ResultsStore st = ResultsStore::open(dir / "results.db", study_hash(s), study_to_toml(s), true);
    run_study(s, st, {});
  }
  ResultsStore st = ResultsStore::open_existing(dir / "results.db");
  analysis::AnalysisParams p;
  p.bins_per_decade = 10.0;
  analyze_study(st, dir / "report", p);
  std::ifstream in(dir / "report" / "data" / "fig06_F_eta.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "eta,m,F,count");
  std::map<double, std::vector<std::array<double, 3>>> by_eta;
  while (std::getline(in, line)) {
    double eta = 0, m = 0, F = 0, c = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &eta, &m, &F, &c), 4) << line;
    by_eta[eta].push_back({m, F, c});
  }
  ASSERT_FALSE(by_eta.empty());
  std::size_t empty_bins = 0;
  for (const auto& [eta, bins] : by_eta) {
    for (std::size_t k = 1; k < bins.size(); ++k) {
      // Successive bin centres a tenth of a decade apart: no bin left out.
      EXPECT_NEAR(std::log10(bins[k][0] / bins[k - 1][0]), 0.1, 1e-9) << "eta " << eta;
      if (bins[k][2] == 0.0) {
        EXPECT_EQ(bins[k][1], 0.0);
        ++empty_bins;
      }
    }
  }
  EXPECT_GT(empty_bins, 0u);  // small discs leave gaps between the small and the large fragments
}

}  // namespace
}  // namespace fragsim
