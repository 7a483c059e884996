// What is not a measurement is shown as "not measured" with the reason wherever it appears:
// analysis.json, the report page and the summary that `fragsim analyze` prints (the rule of
// fragsim/base/measurement.hpp; issue 22). A small store made by hand: <eps_R> rises to the last eta
// of the grid, so its maximum, the eta_c the fits use, is not bracketed, and beta, gamma, tau,
// every tau window and every scaling relation rest on it; <M_2/M_1> peaks inside the grid, so
// its eta_c is a measurement, and must be shown as one. Seen to fail with the edge clause taken
// out of not_measured_reason, and with the report showing val_err() of the raw members.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "fragsim/report/report.hpp"
#include "run_cli.hpp"
#include "study/analyze.hpp"
#include "study/event_fixtures.hpp"
#include "study/store.hpp"
#include "study/study.hpp"
#include "study/study_fixtures.hpp"

namespace fs = std::filesystem;

namespace fragsim {
namespace {

using nlohmann::json;
using NotMeasured = testing_study::StudyFolderTest;

const double kEta[] = {0.3, 0.6, 1.0, 1.4, 2.0};

StudyDef edge_study() {
  return parse_study(
      "[study]\nname = \"edge\"\nradii = [3.0, 4.0]\neta = [0.3, 0.6, 1.0, 1.4, 2.0]\nn_events = 3\n"
      "calibration_events = 1\nthreshold_events = 0\npicture_eta = []\n",
      "edge.toml");
}

/// An event of grid point i: eps_R = 0.05 (i + 1) (1 + 0.01 seed), largest at the last eta; per
/// body one large fragment (left out of the moments) and four of mass m_i, m_i largest at i = 2,
/// so that <M_2/M_1> = m_i peaks inside the grid.
EventRecord edge_event(const std::string& hash, double R, int i, std::uint64_t seed) {
  EventRecord e = testing_events::make_event(seed, 0, R, i, hash);
  const double s = static_cast<double>(seed);
  e.N_c_breakable = 1000;
  e.M_A = e.M_B = 2.0;
  e.M_tot = e.M_eff = 4.0;
  e.eta_nominal = i < 0 ? 1.0 : kEta[i];
  // eta = v0 / sqrt(2 N_c E_s / M_eff) with E_s = 100 erg: v0 = eta sqrt(2e5 / 4).
  e.v0 = e.eta_nominal * std::sqrt(2.0 * 1000.0 * 100.0 / 4.0);
  e.E_0 = 0.5 * e.M_eff * e.v0 * e.v0;
  e.E_R = e.E_0 * 0.05 * (std::max(i, 0) + 1.0) * (1.0 + 0.01 * s);
  e.broken = static_cast<std::uint32_t>(e.E_R / 100.0);
  e.relaxed = true;
  e.end.rule = "relaxed";
  e.fragments.clear();
  const double small = (i == 2 ? 0.3 : i == 1 || i == 3 ? 0.15 : 0.05) * (1.0 + 0.02 * s);
  for (int body = 0; body < 2; ++body) {
    e.fragments.push_back({body, 2.0 - 4.0 * small, 40, 1.0, 0.0});
    for (int k = 0; k < 4; ++k) e.fragments.push_back({body, small, 5, 2.0, 1.0});
  }
  return e;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The text of the section of the page whose heading is `h`, up to the next heading of its level.
std::string section_after(const std::string& html, const std::string& h) {
  const std::size_t a = html.find(h);
  if (a == std::string::npos) return "";
  const std::string level = h.substr(0, 3);  // "<h2" or "<h3"
  const std::size_t b = html.find(level, a + h.size());
  return html.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

bool not_measured(const json& j) { return j.at("value").is_null() && j.at("reason").is_string(); }
std::string reason(const json& j) { return j.at("reason").get<std::string>(); }
bool starts(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

/// The store of the edge study in `db`: a calibration event, E_s = 100 erg, and 3 events per grid point.
void write_edge_store(const fs::path& db) {
  const StudyDef s = edge_study();
  const std::string hash = study_hash(s);
  ResultsStore st = ResultsStore::open(db, hash, study_to_toml(s), true);
  st.put(edge_event(hash, 4.0, -1, 1));
  st.put_meta("E_s_calibration", "100");
  for (double R : s.radii)
    for (int i = 0; i < 5; ++i)
      for (std::uint64_t seed : {1u, 2u, 3u}) st.put(edge_event(hash, R, i, seed));
}

TEST_F(NotMeasured, AnEtaCAtTheEdgeOfTheGridAndAllThatRestsOnItSayWhyEverywhere) {
  const fs::path db = dir_ / "results.db";
  write_edge_store(db);
  ResultsStore st = ResultsStore::open_existing(db);
  const json a = analysis_json(analyze_study(st, dir_ / "report"));

  // analysis.json: the maximum of <eps_R> is at the last eta, so eta_c from it is not measured.
  ASSERT_TRUE(not_measured(a.at("eta_c_epsR"))) << a.at("eta_c_epsR");
  EXPECT_NE(reason(a.at("eta_c_epsR")).find("edge of the grid"), std::string::npos);
  EXPECT_TRUE(a.at("eta_c_epsR").at("error").is_null());
  // The <M_2/M_1> peak is at eta = 1.0, inside: a measurement, with its bootstrap error.
  ASSERT_FALSE(a.at("eta_c_M2M1").contains("reason")) << a.at("eta_c_M2M1");
  EXPECT_NEAR(a.at("eta_c_M2M1").at("value").get<double>(), 1.0, 0.2);
  EXPECT_GT(a.at("eta_c_M2M1").at("error").get<double>(), 0.0);
  EXPECT_EQ(a.at("eta_c_used"), "eta_c_epsR");
  // What rests on it: beta and gamma are taken relative to it, tau at the grid point nearest it.
  for (const char* k : {"beta", "gamma"}) {
    SCOPED_TRACE(k);
    ASSERT_TRUE(not_measured(a.at(k))) << a.at(k);
    EXPECT_TRUE(starts(reason(a.at(k)), "taken relative to eta_c (the maximum of <eps_R>), which is not measured: "))
        << reason(a.at(k));
    EXPECT_FALSE(a.at(k).contains("intercept"));  // no line for a figure to draw
  }
  ASSERT_TRUE(not_measured(a.at("tau")));
  EXPECT_TRUE(starts(reason(a.at("tau")), "taken at the grid point nearest eta_c")) << reason(a.at("tau"));
  ASSERT_EQ(a.at("tau_windows").size(), 9u);
  for (const json& w : a.at("tau_windows")) EXPECT_TRUE(not_measured(w)) << w;
  ASSERT_EQ(a.at("scaling").size(), 3u);
  for (const json& r : a.at("scaling")) {
    for (const char* k : {"sigma", "tau", "beta", "gamma", "alpha"}) EXPECT_TRUE(not_measured(r.at(k))) << r;
    EXPECT_TRUE(r.at("deviation").is_null());
  }
  for (const json& m : a.at("moments")) {  // the slopes do not rest on eta_c; their prediction rests on tau
    ASSERT_TRUE(not_measured(m.at("prediction"))) << m;
    EXPECT_TRUE(starts(reason(m.at("prediction")), "predicted from tau, which is not measured"));
  }
  for (const json& r : a.at("eta_c_by_R")) {
    EXPECT_TRUE(not_measured(r.at("eta_c_epsR"))) << r;
    EXPECT_FALSE(r.at("eta_c_M2M1").contains("reason")) << r;
    EXPECT_TRUE(not_measured(r.at("tau"))) << r;
  }
  // The extrapolations: eps_R rests on R = 3 cm's eta_c; M2/M1 has two radii, fewer than a fit needs.
  const json& ex = a.at("eta_c_extrapolation");
  EXPECT_TRUE(starts(reason(ex.at("epsR").at("1/R")), "rests on eta_c at R = 3 cm, which is not measured"));
  EXPECT_EQ(reason(ex.at("M2M1").at("R^-3/4")), "its fit has 2 points, fewer than the 3 it needs");
  // Nothing anywhere is a number that the rule refuses: every member called "value" is either null
  // with a reason, or finite without one.
  std::function<void(const json&)> walk = [&](const json& j) {
    if (j.is_object()) {
      if (j.contains("reason") && j.contains("value")) {
        EXPECT_TRUE(j.at("value").is_null()) << j;
      }
      for (const auto& [k, v] : j.items()) walk(v);
    } else if (j.is_array()) {
      for (const auto& v : j) walk(v);
    }
  };
  walk(a);

  // The page: each of them says "not measured" and gives its reason; the measured eta_c its value.
  write_report(dir_ / "report", dir_ / "pictures");
  const std::string html = slurp(dir_ / "report" / "index.html");
  const std::string glance = section_after(html, "<h2>Results at a glance</h2>");
  ASSERT_FALSE(glance.empty());
  for (const char* k : {"beta", "gamma", "tau"}) {
    EXPECT_NE(glance.find(std::string("<tr><th>") + k + "</th><td class=\"num\"><span class=\"nm\""), std::string::npos)
        << k;
  }
  EXPECT_NE(glance.find("<li>Not measured: taken relative to eta_c (the maximum of &lt;eps_R&gt;), which is not "
                        "measured: the largest value lies at the edge of the grid"),
            std::string::npos)
      << glance;
  const std::string at4 = "η<sub>c</sub> at R = 4 cm, from the maximum of ";
  const std::size_t m2 = glance.find(at4 + "⟨M<sub>2</sub>/M<sub>1</sub>⟩");
  ASSERT_NE(m2, std::string::npos);
  EXPECT_NE(glance.substr(m2, glance.find("</tr>", m2) - m2).find(" ± "), std::string::npos);
  const std::size_t eps = glance.find(at4 + "⟨ε<sub>R</sub>⟩");
  ASSERT_NE(eps, std::string::npos);
  EXPECT_NE(glance.substr(eps, glance.find("</tr>", eps) - eps).find("not measured"), std::string::npos);
  // The tau windows: each of the 9 says not measured, none gives a tau.
  const std::string windows = section_after(html, "<h3>τ against its window");
  EXPECT_EQ(count(windows, ">not measured</span>"), 9u) << windows;
  EXPECT_NE(windows.find("<li>Not measured: taken at the grid point nearest eta_c"), std::string::npos);
  // Table 13 and "By radius" too.
  const std::string measured = section_after(html, "<h3>Measured</h3>");
  EXPECT_EQ(count(measured, "<span class=\"nm\""), 3u + 1u + 2u) << measured;  // tau, beta, gamma, eta_c, 2 predictions
  const std::string by_radius = section_after(html, "<h3>By radius</h3>");
  EXPECT_EQ(count(by_radius, "<span class=\"nm\""), 2u * 2u + 2u) << by_radius;  // per R: eta_c and tau; 2 power laws
  // The figures: no fit line, and the note says why.
  EXPECT_NE(html.find("β is <span class=\"nm\">not measured</span>: taken relative to eta_c"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "report" / "fig10_beta.gp").find("β not measured: no fit line"), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "report" / "fig10_beta.gp").find("fexp(x) with lines"), std::string::npos);

  // The summary the command prints: the same reasons.
  const auto cli = testing::run_cli("analyze " + db.string() + " --out " + (dir_ / "cli").string());
  ASSERT_EQ(cli.code, 0) << cli.output;
  EXPECT_NE(cli.output.find("eta_c from <eps_R>: not measured (the largest value lies at the edge of the grid"),
            std::string::npos)
      << cli.output;
  EXPECT_NE(cli.output.find("beta = not measured (taken relative to eta_c (the maximum of <eps_R>), which is not "
                            "measured: "),
            std::string::npos)
      << cli.output;
  EXPECT_NE(cli.output.find("tau = not measured (taken at the grid point nearest eta_c"), std::string::npos);
  const std::size_t line = cli.output.find("eta_c from <M2/M1>: ");
  ASSERT_NE(line, std::string::npos);
  EXPECT_NE(cli.output.substr(line, cli.output.find('\n', line) - line).find(" +- "), std::string::npos) << cli.output;
}

// The tables give their units (issue 22: the material table showed "6 x 10^9" and "1" without
// them), from the configuration's key table, and E_b is named for what it is.
TEST_F(NotMeasured, TheTablesGiveTheirUnitsAndEbIsTheBindingEnergyOfThePair) {
  const fs::path db = dir_ / "results.db";
  write_edge_store(db);
  ResultsStore st = ResultsStore::open_existing(db);
  analyze_study(st, dir_ / "report");
  write_report(dir_ / "report", dir_ / "pictures");
  const std::string html = slurp(dir_ / "report" / "index.html");
  const std::string material = section_after(html, "<h3>Material</h3>");
  EXPECT_NE(material.find("<tr><th><code>Y_b</code></th><td class=\"num\">6 × 10<sup>9</sup></td><td>dyn/cm^2</td>"),
            std::string::npos)
      << material;
  EXPECT_NE(material.find("<tr><th><code>rho</code></th><td class=\"num\">1</td><td>g/cm^3</td>"), std::string::npos);
  EXPECT_NE(material.find("<tr><th><code>nu_b</code></th><td class=\"num\">0.2</td><td>dimensionless</td>"),
            std::string::npos);
  EXPECT_EQ(material.find("<td>?</td>"), std::string::npos);  // every key found in the key table
  const std::string lattice = section_after(html, "<h3>Lattice</h3>");
  EXPECT_NE(lattice.find("<tr><th><code>a</code></th><td class=\"num\">1</td><td>cm</td>"), std::string::npos);
  EXPECT_EQ(lattice.find("<td>?</td>"), std::string::npos);
  EXPECT_NE(html.find("<th>largest ledger error (fraction of E<sub>0</sub>)</th>"), std::string::npos);
  EXPECT_NE(html.find("bins_per_decade (bins of F(m) per decade of mass)"), std::string::npos);
  const std::string energies = section_after(html, "<h3>Energy per broken beam E<sub>s</sub></h3>");
  EXPECT_NE(energies.find("E<sub>b</sub> = ⟨N<sub>c</sub>⟩ E<sub>s</sub>, the binding energy of the pair"),
            std::string::npos)
      << energies;
  EXPECT_EQ(html.find("of one beam"), std::string::npos);
}

}  // namespace
}  // namespace fragsim
