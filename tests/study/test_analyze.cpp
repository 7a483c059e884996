// `fragsim analyze` works on the store alone: E_s is re-measured from the grid events,
// calibration events stay out of the averages, every figure gets its data file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "study/analyze.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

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

TEST(Analyze, FromTheStoreAlone) {
  const fs::path dir = fs::temp_directory_path() / "fragsim_analyze_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const StudyDef s = parse_study(R"([study]
name = "tiny"
radii = [3.0, 4.0]
eta = [0.3, 0.6, 1.0, 1.4]
n_events = 2
calibration_events = 2
threshold_events = 1
picture_eta = []
)",
                                 "tiny");
  {
    ResultsStore st = ResultsStore::open(dir / "results.db", study_hash(s), study_to_toml(s), true);
    run_study(s, st, {});
  }
  ResultsStore st = ResultsStore::open_existing(dir / "results.db");
  const nlohmann::json a = analyze_study(st, dir / "report");
  double ER = 0, NB = 0;
  for (const EventRecord& e : st.load_all()) {
    if (e.key.eta_index < 0) continue;
    ER += e.E_R;
    NB += e.broken;
  }
  ASSERT_GT(NB, 0.0);
  EXPECT_DOUBLE_EQ(a.at("E_s").get<double>(), ER / NB);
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
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragsim
