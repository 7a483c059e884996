// One vocabulary across a run's outputs (issue 22): a fragment's and a break's body is 0 (disc A)
// or 1 (disc B) in summary.json and breaks.csv, as in Python, the VTK files and the store; the
// summary records the run's eta (null with the formula without a study, the value with a study's
// E_s); and the command's first and last lines count the same beams. Each was seen to fail on the
// code before the change ("A"/"B" strings, no "eta", 2271 against "of 2314").
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "fragsim/output/outputs.hpp"
#include "fragsim/run/run.hpp"
#include "run_cli.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Unequal discs off centre that break (the golden collision's kind), small enough for a second.
RunConfig small_collision() {
  RunConfig c;
  c.collision.R_A = 3.0;
  c.collision.R_B = 2.5;
  c.collision.b = 1.0;
  c.collision.v0 = 2500.0;
  c.collision.seed = 2;
  return c;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(RunOutput, BodyIsZeroForDiscAAndOneForDiscBInTheSummaryAndTheBreaks) {
  const RunConfig cfg = small_collision();
  const RunResult r = Simulation(cfg).run();
  ASSERT_GT(r.breaks.size(), 0u);
  ASSERT_GT(r.fragments.size(), 2u);
  const json s = run_summary(cfg, r, false);
  ASSERT_EQ(s.at("fragments").size(), r.fragments.size());
  bool seen[2] = {false, false};
  for (std::size_t k = 0; k < r.fragments.size(); ++k) {
    const json& b = s.at("fragments")[k].at("body");
    ASSERT_TRUE(b.is_number_integer()) << b;
    EXPECT_EQ(b.get<int>(), static_cast<int>(r.fragments[k].body));
    seen[b.get<int>()] = true;
  }
  EXPECT_TRUE(seen[0] && seen[1]);  // both discs have fragments: both values are written
  const fs::path dir = fresh("fragsim_run_output_body");
  write_breaks_csv(dir / "breaks.csv", r);
  std::ifstream in(dir / "breaks.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.substr(0, line.find(",eps")), "time_s,step,beam,i,j,body");
  std::size_t k = 0;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int c = 0; c <= 5; ++c) std::getline(row, cell, ',');
    ASSERT_LT(k, r.breaks.size());
    EXPECT_EQ(cell, std::to_string(static_cast<int>(r.breaks[k].body))) << line;
    ++k;
  }
  EXPECT_EQ(k, r.breaks.size());
  fs::remove_all(dir);
}

TEST(RunOutput, TheSummaryRecordsEtaWithTheStudysEsOrItsFormula) {
  const RunConfig cfg = small_collision();
  const RunResult r = Simulation(cfg).run();
  // A plain run: no E_s, so no value; the formula and the quantities it needs.
  const json plain = run_summary(cfg, r, false).at("eta");
  EXPECT_TRUE(plain.at("value").is_null());
  EXPECT_TRUE(plain.at("E_s_erg").is_null());
  EXPECT_NE(plain.at("reason").get<std::string>().find("not a run of a study"), std::string::npos);
  EXPECT_NE(plain.at("formula").get<std::string>().find("eta = sqrt(E_0_erg / (N_c_breakable E_s))"),
            std::string::npos);
  EXPECT_EQ(plain.at("N_c_breakable").get<unsigned>(), r.N_c_breakable);
  EXPECT_EQ(plain.at("E_0_erg").get<double>(), r.E_0);
  // With a study's E_s: eta = sqrt(E_0 / (N_c E_s)) by hand.
  const StudyOfRun study{"quick", 1.25e6};
  const json with = run_summary(cfg, r, false, &study).at("eta");
  EXPECT_DOUBLE_EQ(with.at("value").get<double>(), std::sqrt(r.E_0 / (r.N_c_breakable * 1.25e6)));
  EXPECT_EQ(with.at("E_s_erg").get<double>(), 1.25e6);
  EXPECT_EQ(with.at("study"), "quick");
  EXPECT_FALSE(with.contains("reason"));
}

TEST(RunOutput, TheFirstAndLastLinesOfAProjectileRunCountTheSameBeams) {
  // A rigid projectile's beams cannot break: the first line counts the beams that can, and the
  // last line says how many of those broke, and how many beams there are in all.
  const fs::path dir = fresh("fragsim_run_output_projectile");
  const auto res = testing::run_cli("run " + std::string(FRAGSIM_SOURCE_DIR) +
                                    "/examples/reference.toml --set setup.kind=projectile --set collision.R_A=3"
                                    " --set collision.v0=3000 --out " + (dir / "o").string());
  ASSERT_EQ(res.code, 0) << res.output;
  std::smatch first, last;
  ASSERT_TRUE(std::regex_search(res.output, first, std::regex(R"(, (\d+) beams that can break, dt)"))) << res.output;
  ASSERT_TRUE(std::regex_search(res.output, last,
                                std::regex(R"(broken beams (\d+) of the (\d+) that can break \((\d+) beams in all: the )"
                                           R"(rigid projectile's (\d+) do not break\))")))
      << res.output;
  EXPECT_EQ(first[1], last[2]);
  json s;
  std::ifstream(dir / "o" / "summary.json") >> s;
  EXPECT_EQ(std::stoul(last[2]), s.at("derived").at("N_c_breakable").get<unsigned long>());
  EXPECT_EQ(std::stoul(last[3]), s.at("derived").at("N_c").get<unsigned long>());
  EXPECT_EQ(std::stoul(last[3]) - std::stoul(last[2]), std::stoul(last[4]));
  EXPECT_GT(std::stoul(last[4]), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragsim
