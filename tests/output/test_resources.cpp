// Runs that would not fit the machine are refused before anything is allocated, with a
// message that names the key, the estimate and the limit (fragsim/output/resources.hpp).
#include <unistd.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <filesystem>
#include <string>

#include "fragsim/run/run.hpp"
#include "fragsim/config/config.hpp"
#include "fragsim/output/resources.hpp"
#include "run_cli.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace fragsim {
namespace {

TEST(Resources, EstimateMatchesTheBuiltCollision) {
  for (double R : {5.0, 10.0, 15.0}) {
    RunConfig c;
    c.collision.R_A = R;
    c.collision.R_B = 0.6 * R;
    const ResourceEstimate e = estimate_resources(c);
    const Simulation col(c);
    const double polygons = static_cast<double>(col.polygons());
    // A Voronoi cell of the lattice has mean area a^2 exactly, so the disc holds pi R^2 / a^2
    // cells up to the centroid rule's fluctuation along the rim, O(R / a) cells.
    EXPECT_NEAR(e.polygons, polygons, 2.0 * 2.0 * std::numbers::pi * (R + 0.6 * R)) << "R " << R;
    // The time step is estimated on the safe side (more steps, more time): at or below the
    // real one, which the smallest cell sets, and within the factor 2 a guard needs.
    EXPECT_LE(e.dt, col.dt()) << "R " << R;
    EXPECT_GE(e.dt, 0.5 * col.dt()) << "R " << R;
    EXPECT_DOUBLE_EQ(e.t_cap, 40.0 * 2.0 * R / std::sqrt(c.material.Y_b / c.material.rho));
    EXPECT_DOUBLE_EQ(e.steps, e.t_cap / e.dt);
  }
}

TEST(Resources, EachAbsurdInputIsRefusedNamingItsKey) {
  RunConfig huge;
  huge.collision.R_A = 10000.0;
  RunConfig years;
  years.run.t_cap = 3e7;
  RunConfig samples;
  samples.run.sample_every = 1;
  samples.run.t_cap = 100.0;
  RunConfig movie;
  movie.run.snapshots = 100000;
  const std::pair<const RunConfig*, const char*> cases[] = {
      {&huge, "collision.R_A"}, {&years, "run.t_cap"}, {&samples, "run.sample_every"}, {&movie, "run.snapshots"}};
  for (const auto& [cfg, key] : cases) {
    try {
      check_resources(*cfg, ResourceLimits{0.0, 0.0, fs::temp_directory_path()});
      ADD_FAILURE() << key << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr(key));
    }
  }
  // The default run fits, and an explicit limit is obeyed both ways.
  EXPECT_NO_THROW(check_resources(RunConfig{}, ResourceLimits{0.0, 0.0, fs::temp_directory_path()}));
  EXPECT_THROW(check_resources(RunConfig{}, ResourceLimits{100.0, 0.0, {}}), ConfigError);
  RunConfig long_run;  // about 2400 CPU hours to its cap
  long_run.run.t_cap = 1000.0;
  EXPECT_THROW(check_resources(long_run, ResourceLimits{0.0, 0.0, {}}), ConfigError);
  EXPECT_NO_THROW(check_resources(long_run, ResourceLimits{0.0, 1e4, {}})) << "--max-cpu-hours lifts the time limit";
}

TEST(Resources, CliRefusesBeforeMakingTheOutputFolder) {
  const fs::path out = fs::temp_directory_path() / ("fragsim_resources_cli_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cfg = std::string(FRAGSIM_SOURCE_DIR) + "/examples/reference.toml";
  auto r = testing::run_cli("run " + cfg + " --set collision.R_A=10000 --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--max-polygons"));
  EXPECT_FALSE(fs::exists(out));
  r = testing::run_cli("run " + cfg + " --set run.t_cap=3e7 --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("run.t_cap"));
  EXPECT_FALSE(fs::exists(out));
  r = testing::run_cli("study --preset sizes --max-polygons 100 -q --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("R = 30 cm"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace fragsim
