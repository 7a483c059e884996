// The ledger as written by the command line (MODEL.md section 9, README "Outputs"): a small
// breaking collision run through the fragsim binary with --set overrides; energy.csv holds
// one row per sample whose terms add up, its last row is the final ledger of summary.json,
// and its largest relative error is the summary's max_rel_error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fragsim {
namespace {

namespace fs = std::filesystem;

int run_command(const std::string& cmd) {
  const int status = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

TEST(Outputs, EnergyCsvAgreesWithTheSummary) {
  // Named by the process id: another checkout's suite may run this test at the same time.
  const fs::path dir = fs::temp_directory_path() / ("fragsim_outputs_energy_csv_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "c.toml";
  std::ofstream(cfg) << "[collision]\nR_A = 3.0\nseed = 2\n";
  // v0 = 2500 cm/s (about 0.03 c) breaks beams; a sample every 7 steps.
  const std::string cmd = std::string(FRAGSIM_BINARY) + " run " + cfg.string() +
                          " --set collision.v0=2500 --set collision.R_B=2.5 --set collision.b=1"
                          " --set run.sample_every=7 -q --out " + (dir / "o").string();
  ASSERT_EQ(run_command(cmd), 0) << cmd;
  nlohmann::json s;
  std::ifstream(dir / "o" / "summary.json") >> s;
  const auto rows = read_csv(dir / "o" / "energy.csv");
  ASSERT_GE(rows.size(), 3u);
  const std::vector<std::string> header = {"time_s", "K_erg", "U_beams_erg", "U_contacts_erg", "E_R_erg",
                                           "E_diss_erg", "E_diss_relax_erg", "total_erg", "error_erg",
                                           "rel_error", "broken"};
  ASSERT_EQ(rows[0], header);
  auto num = [](const std::string& x) { return std::strtod(x.c_str(), nullptr); };
  const nlohmann::json& L = s["ledger"];
  const double E_0 = L["E_0_erg"].get<double>();
  ASSERT_GT(E_0, 0.0);
  ASSERT_GT(s["outcome"]["broken"].get<unsigned>(), 0u);
  // One row at t = 0, one every 7 steps, and the final state if the run did not end on one.
  const auto steps = s["run"]["steps"].get<std::uint64_t>();
  EXPECT_EQ(rows.size() - 1, 1 + steps / 7 + (steps % 7 != 0 ? 1 : 0));
  // The first row: all of E_0 is kinetic.
  EXPECT_EQ(num(rows[1][0]), 0.0);
  EXPECT_EQ(num(rows[1][1]), E_0);
  for (int c = 2; c <= 6; ++c) EXPECT_EQ(num(rows[1][c]), 0.0) << header[c];
  // Each row: total is the sum of the terms, error = E_0 - total, rel_error = |error| / E_0;
  // time and broken never decrease.
  double worst = 0.0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), header.size()) << "row " << r;
    const double total = num(rows[r][1]) + num(rows[r][2]) + num(rows[r][3]) + num(rows[r][4]) + num(rows[r][5]);
    EXPECT_NEAR(num(rows[r][7]), total, 1e-14 * E_0) << "row " << r;
    EXPECT_NEAR(num(rows[r][8]), E_0 - total, 1e-14 * E_0) << "row " << r;
    EXPECT_NEAR(num(rows[r][9]), std::fabs(num(rows[r][8])) / E_0, 1e-15) << "row " << r;
    EXPECT_LE(num(rows[r][6]), num(rows[r][5])) << "row " << r;  // relaxation is a part of E_diss
    if (r > 1) {
      EXPECT_GT(num(rows[r][0]), num(rows[r - 1][0])) << "row " << r;
      EXPECT_GE(num(rows[r][10]), num(rows[r - 1][10])) << "row " << r;
    }
    worst = std::max(worst, num(rows[r][9]));
  }
  // The last row is the final ledger of the summary, term by term (both written to 17 digits).
  const auto& last = rows.back();
  EXPECT_EQ(num(last[0]), s["run"]["t_sim_s"].get<double>());
  EXPECT_EQ(num(last[1]), L["K_erg"].get<double>());
  EXPECT_EQ(num(last[2]), L["U_beams_erg"].get<double>());
  EXPECT_EQ(num(last[3]), L["U_contacts_erg"].get<double>());
  EXPECT_EQ(num(last[4]), L["E_R_erg"].get<double>());
  EXPECT_EQ(num(last[4]), s["outcome"]["E_R_erg"].get<double>());
  EXPECT_EQ(num(last[5]), L["E_diss_erg"].get<double>());
  EXPECT_EQ(num(last[6]), L["E_diss_relax_erg"].get<double>());
  EXPECT_EQ(num(last[8]), L["error_erg"].get<double>());
  EXPECT_EQ(num(last[9]), L["rel_error"].get<double>());
  EXPECT_EQ(static_cast<unsigned>(num(last[10])), s["outcome"]["broken"].get<unsigned>());
  EXPECT_GT(num(last[6]), 0.0);  // the default end damps: the relaxation entry is filled
  // The summary's largest error is the largest over the rows.
  EXPECT_EQ(worst, L["max_rel_error"].get<double>());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragsim
