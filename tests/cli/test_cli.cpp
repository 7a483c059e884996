// The command line: bad input is refused before any simulation starts, with a message
// that names the key or path; a good run writes every file; runs are deterministic.
#include <unistd.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "run_cli.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

using fragsim::testing::CliResult;
using fragsim::testing::run_cli;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fragsim_cli_" + std::to_string(::getpid()) + "_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string small() {
    return write("small.toml", "[collision]\nR_A = 4.0\nv0 = 2500.0\nseed = 3\n");
  }
  fs::path dir_;
};

void expect_refused(const CliResult& r, const std::string& must_name) {
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(must_name));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("polygon-steps")));  // refused before stepping
}

TEST_F(Cli, VersionIsPrinted) {
  const CliResult r = run_cli("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr("fragsim 0."));
}

TEST_F(Cli, EveryUsageErrorExitsTwo) {
  // A missing configuration file, no configuration, an unknown option, an unknown command,
  // a value of the wrong type: each is bad input and exits 2, and the message says what.
  expect_refused(run_cli("run " + (dir_ / "nonexist.toml").string()), "nonexist.toml");
  expect_refused(run_cli("run"), "CONFIG");
  expect_refused(run_cli("run " + small() + " --no-such-option"), "--no-such-option");
  expect_refused(run_cli("no-such-command"), "subcommand");
  expect_refused(run_cli("study --preset quick -j minus"), "minus");
  expect_refused(run_cli(""), "subcommand");
}

TEST_F(Cli, EveryCommandsHelpEndsWithExamples) {
  // The commands are the ones `fragsim --help` lists, so a new command without examples fails.
  const CliResult top = run_cli("--help");
  ASSERT_EQ(top.code, 0) << top.output;
  EXPECT_THAT(top.output, HasSubstr("Start with:\n  fragsim run examples/reference.toml"));
  const std::size_t at = top.output.find("Subcommands:\n");
  ASSERT_NE(at, std::string::npos) << top.output;
  std::istringstream lines(top.output.substr(at + 13));
  std::vector<std::string> commands;
  for (std::string line; std::getline(lines, line);) {
    if (line.size() > 2 && line[2] != ' ') commands.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  EXPECT_GE(commands.size(), 8u) << top.output;
  for (const std::string& c : commands) {
    const CliResult h = run_cli(c + " --help");
    EXPECT_EQ(h.code, 0) << c;
    const std::size_t ex = h.output.find("\nExamples:\n");
    ASSERT_NE(ex, std::string::npos) << c << " --help has no examples:\n" << h.output;
    const std::string first = h.output.substr(ex + std::string("\nExamples:\n").size(), 40);
    EXPECT_TRUE(first.rfind("  fragsim " + c, 0) == 0 || first.rfind("  fragsim run", 0) == 0 ||
                first.rfind("  mpirun", 0) == 0)
        << c << ": the first example should show the command itself, not: " << first;
  }
}

TEST_F(Cli, MalformedTomlNamesTheFile) {
  const std::string f = write("bad.toml", "[collision\nR_A = 5\n");
  const CliResult r = run_cli("run " + f + " --out " + (dir_ / "o").string());
  expect_refused(r, "bad.toml");
  EXPECT_FALSE(fs::exists(dir_ / "o" / "summary.json"));
}

TEST_F(Cli, UnknownKeyIsNamed) {
  expect_refused(run_cli("run " + write("k.toml", "[collision]\nradius = 5\n") + " --out " + (dir_ / "o").string()),
                 "collision.radius");
}

TEST_F(Cli, WrongTypeIsNamed) {
  expect_refused(run_cli("run " + write("t.toml", "[collision]\nR_A = \"big\"\n") + " --out " + (dir_ / "o").string()),
                 "collision.R_A");
}

TEST_F(Cli, NonPositiveRadiusIsRefused) {
  expect_refused(run_cli("run " + write("r.toml", "[collision]\nR_A = 0.0\n") + " --out " + (dir_ / "o").string()),
                 "collision.R_A");
  expect_refused(run_cli("run " + small() + " --set collision.R_A=-3 --out " + (dir_ / "o2").string()),
                 "collision.R_A");
}

TEST_F(Cli, NonPositiveFailureElongationIsRefused) {
  expect_refused(run_cli("run " + small() + " --set material.t_eps=0 --out " + (dir_ / "o").string()), "material.t_eps");
}

TEST_F(Cli, DisorderOutsideUnitIntervalIsRefused) {
  expect_refused(run_cli("run " + small() + " --set lattice.xi=0 --out " + (dir_ / "o").string()), "lattice.xi");
  expect_refused(run_cli("run " + small() + " --set lattice.xi=1.5 --out " + (dir_ / "o2").string()), "lattice.xi");
}

TEST_F(Cli, TimeStepAboveStabilityEstimateIsRefused) {
  const CliResult r = run_cli("run " + small() + " --set run.dt=1e-3 --out " + (dir_ / "o").string());
  expect_refused(r, "run.dt");
  EXPECT_THAT(r.output, HasSubstr("stability estimate"));
}

TEST_F(Cli, ExistingOutputFolderNeedsForce) {
  fs::create_directories(dir_ / "o");
  std::ofstream(dir_ / "o" / "mine.txt") << "precious";
  const CliResult r = run_cli("run " + small() + " --out " + (dir_ / "o").string());
  expect_refused(r, (dir_ / "o").string());
  EXPECT_THAT(r.output, HasSubstr("--force"));
  std::ifstream in(dir_ / "o" / "mine.txt");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "precious");
}

TEST_F(Cli, UnwritableOutputFolderIsRefused) {
  const std::string file = write("plain_file", "x");
  const CliResult r = run_cli("run " + small() + " --out " + file + "/sub");
  expect_refused(r, file + "/sub");
}

TEST_F(Cli, BlowUpIsReportedWithAHint) {
  // A ledger tolerance no run can meet makes the first energy sample after t = 0 a blow-up.
  const CliResult r = run_cli("run " + small() + " --set run.ledger_tol=1e-15 -q --out " + (dir_ / "o").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("blew up"));
  EXPECT_THAT(r.output, HasSubstr("run.c_dt"));
}

TEST_F(Cli, RunWritesEveryFileAndIsDeterministic) {
  const std::string cfg = small();
  const CliResult a = run_cli("run " + cfg + " --set run.snapshots=1 --out " + (dir_ / "a").string());
  ASSERT_EQ(a.code, 0) << a.output;
  for (const char* f : {"summary.json", "energy.csv", "breaks.csv", "final.svg", "final.png", "states.pvd",
                        "vtk/final.vtp", "vtk/state_00000.vtp"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  }
  const CliResult b = run_cli("run " + cfg + " --set run.snapshots=1 -q --out " + (dir_ / "b").string());
  ASSERT_EQ(b.code, 0) << b.output;
  auto load = [](const fs::path& p) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
    j["run"].erase("wall_s");
    j["run"].erase("polygon_steps_per_s");
    j.erase("profile_s");
    return j;
  };
  const nlohmann::json ja = load(dir_ / "a" / "summary.json"), jb = load(dir_ / "b" / "summary.json");
  EXPECT_EQ(ja.dump(), jb.dump());
  EXPECT_GT(ja["outcome"]["broken"].get<int>(), 0);
  EXPECT_EQ(ja["inputs"]["collision"]["R_A"].get<double>(), 4.0);
  EXPECT_TRUE(ja["fragments"].is_array());
  // --force lets a second run reuse the folder.
  EXPECT_EQ(run_cli("run " + cfg + " -q --force --out " + (dir_ / "b").string()).code, 0);
}

}  // namespace
