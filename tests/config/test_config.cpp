// The configuration file: defaults, every key, every error case, overrides,
// JSON and TOML output.
#include <unistd.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fragsim/config/config.hpp"

namespace fragsim {
namespace {

/// The message of the ConfigError thrown by `f`, or a failure when none is thrown.
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected ConfigError, nothing was thrown";
  return {};
}

std::string parse_error(const std::string& text) {
  return config_error([&] { (void)parse_config(text, "run.toml"); });
}

#define EXPECT_CONTAINS(haystack, needle)                                                     \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos)                            \
      << "message: " << (haystack) << "\nlacks: " << (needle)

// Every key with a non-default value, all exactly representable or not.
const char* kAllKeys = R"(
[lattice]
a = 0.5
xi = 0.75
w_min_rel = 2e-3

[material]
rho = 2.5
h = 0.1
Y_b = 5.0e10
nu_b = 0.25
euler_bernoulli = true
Y_p = 1e11
t_eps = 0.05
t_theta_deg = 3.5
break_in_compression = true
gamma_n = 12.5
mu = 0.3
v_slip = 0.2
contact = "kh"

[collision]
R_A = 15.0
R_B = 10
v0 = 2000.0
b = -4.5
gap_rel = 0.1
seed = 123456789012

[run]
c_dt = 0.2
dt = 1e-7
relax = "none"
t_quiet = 0.001
t_1 = 0.004
gamma = 2500.0
E_stored_rel = 2e-3
t_cap = 0.01
ledger_tol = 0.02
sample_every = 50
snapshots = 7
)";

TEST(Config, EmptyFileGivesDefaults) {
  const RunConfig c = parse_config("", "<string>");
  const RunConfig d{};
  EXPECT_EQ(c.lattice.a, d.lattice.a);
  EXPECT_EQ(c.lattice.xi, 1.0);
  EXPECT_EQ(c.lattice.w_min_rel, 1e-3);
  EXPECT_EQ(c.material.rho, 1.0);
  EXPECT_EQ(c.material.Y_b, 6.0e9);  // the calibrated default of docs/MATERIAL.md
  EXPECT_EQ(c.material.t_eps, 0.03);
  EXPECT_EQ(c.material.t_theta_deg, 4.0);
  EXPECT_FALSE(c.material.euler_bernoulli);
  EXPECT_FALSE(c.material.break_in_compression);
  EXPECT_EQ(c.collision.R_A, 20.0);
  EXPECT_EQ(c.collision.v0, 1000.0);
  EXPECT_EQ(c.collision.seed, 1u);
  EXPECT_EQ(c.run.c_dt, 0.3);  // measured, docs/MATERIAL.md "The time step"
  EXPECT_EQ(c.run.sample_every, 0);
  EXPECT_EQ(c.run.snapshots, 0);
  EXPECT_EQ(config_to_json(c), config_to_json(d));
}

TEST(Config, EmptySectionsAndCommentsGiveDefaults) {
  const RunConfig c = parse_config("# nothing\n[lattice]\n[material]\n[collision]\n[run]\n", "<string>");
  EXPECT_EQ(config_to_json(c), config_to_json(RunConfig{}));
}

TEST(Config, EveryKeyIsRead) {
  const RunConfig c = parse_config(kAllKeys, "<string>");
  EXPECT_EQ(c.lattice.a, 0.5);
  EXPECT_EQ(c.lattice.xi, 0.75);
  EXPECT_EQ(c.lattice.w_min_rel, 2e-3);
  EXPECT_EQ(c.material.rho, 2.5);
  EXPECT_EQ(c.material.h, 0.1);
  EXPECT_EQ(c.material.Y_b, 5.0e10);
  EXPECT_EQ(c.material.nu_b, 0.25);
  EXPECT_TRUE(c.material.euler_bernoulli);
  EXPECT_EQ(c.material.Y_p, 1e11);
  EXPECT_EQ(c.material.t_eps, 0.05);
  EXPECT_EQ(c.material.t_theta_deg, 3.5);
  EXPECT_TRUE(c.material.break_in_compression);
  EXPECT_EQ(c.material.gamma_n, 12.5);
  EXPECT_EQ(c.material.mu, 0.3);
  EXPECT_EQ(c.material.v_slip, 0.2);
  EXPECT_EQ(c.collision.R_A, 15.0);
  EXPECT_EQ(c.collision.R_B, 10.0);  // an integer where a float is expected
  EXPECT_EQ(c.collision.v0, 2000.0);
  EXPECT_EQ(c.collision.b, -4.5);
  EXPECT_EQ(c.collision.gap_rel, 0.1);
  EXPECT_EQ(c.collision.seed, 123456789012u);
  EXPECT_EQ(c.run.c_dt, 0.2);
  EXPECT_EQ(c.run.dt, 1e-7);
  EXPECT_EQ(c.run.t_quiet, 0.001);
  EXPECT_EQ(c.run.t_cap, 0.01);
  EXPECT_EQ(c.material.contact, "kh");
  EXPECT_EQ(c.run.relax, "none");
  EXPECT_EQ(c.run.t_1, 0.004);
  EXPECT_EQ(c.run.gamma, 2500.0);
  EXPECT_EQ(c.run.E_stored_rel, 2e-3);
  EXPECT_EQ(c.run.ledger_tol, 0.02);
  EXPECT_EQ(c.run.sample_every, 50);
  EXPECT_EQ(c.run.snapshots, 7);
}

TEST(Config, BoundaryValuesAreAccepted) {
  const RunConfig c = parse_config(
      "[lattice]\nxi = 1\nw_min_rel = 0\n[material]\nY_p = 0\nnu_b = -0.99\n[collision]\nR_B = 0\nseed = 0\n"
      "[run]\nc_dt = 1.0\ndt = 0\n",
      "<string>");
  EXPECT_EQ(c.lattice.xi, 1.0);
  EXPECT_EQ(c.collision.seed, 0u);
  EXPECT_EQ(c.run.c_dt, 1.0);
}

TEST(Config, LoadConfigReadsAFileAndNamesAMissingOne) {
  const auto dir = std::filesystem::temp_directory_path() / ("fragsim_test_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "run.toml";
  {
    std::ofstream(path) << "[material]\nt_eps = 0.07\n";
  }
  EXPECT_EQ(load_config(path).material.t_eps, 0.07);

  const auto missing = dir / "no_such_file.toml";
  const std::string m = config_error([&] { (void)load_config(missing); });
  EXPECT_CONTAINS(m, missing.string());
  EXPECT_CONTAINS(m, "does not exist");

  const std::string m2 = config_error([&] { (void)load_config(dir); });
  EXPECT_CONTAINS(m2, dir.string());

  {
    std::ofstream(path) << "[material]\nt_eps = -1\n";
  }
  const std::string m3 = config_error([&] { (void)load_config(path); });
  EXPECT_CONTAINS(m3, path.string() + ": material.t_eps = -1");
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- errors

TEST(ConfigErrors, OutOfRangeMessageIsComplete) {
  const std::string m = parse_error("[material]\nt_eps = -1\n");
  EXPECT_EQ(m,
            "run.toml: material.t_eps = -1 is out of range: must be > 0 (failure elongation, unit: -). "
            "Fix the value or remove the key to use the default 0.03.");
}

TEST(ConfigErrors, OutOfRangeForEveryBoundedKind) {
  struct Case {
    const char* toml;
    const char* key;
    const char* value;
    const char* range;
  };
  const std::vector<Case> cases{
      {"[lattice]\na = 0\n", "lattice.a", "= 0", "> 0"},
      {"[lattice]\nxi = 1.5\n", "lattice.xi", "= 1.5", "0 < xi <= 1"},
      {"[lattice]\nxi = 0.0\n", "lattice.xi", "= 0.0", "0 < xi <= 1"},
      {"[lattice]\nw_min_rel = -0.001\n", "lattice.w_min_rel", "= -0.001", ">= 0"},
      {"[material]\nrho = -2.5\n", "material.rho", "= -2.5", "> 0"},
      {"[material]\nh = 0\n", "material.h", "= 0", "> 0"},
      {"[material]\nY_b = -3e9\n", "material.Y_b", "= -3", "> 0"},
      {"[material]\nnu_b = 0.5\n", "material.nu_b", "= 0.5", "-1 < nu_b < 0.5"},
      {"[material]\nnu_b = -1\n", "material.nu_b", "= -1", "-1 < nu_b < 0.5"},
      {"[material]\nY_p = -1.0\n", "material.Y_p", "= -1.0", ">= 0"},
      {"[material]\nt_theta_deg = 0\n", "material.t_theta_deg", "= 0", "> 0"},
      {"[material]\ngamma_n = -0.5\n", "material.gamma_n", "= -0.5", ">= 0"},
      {"[material]\nmu = -0.25\n", "material.mu", "= -0.25", ">= 0"},
      {"[material]\nv_slip = 0\n", "material.v_slip", "= 0", "> 0"},
      {"[collision]\nR_A = -20\n", "collision.R_A", "= -20", "> 0"},
      {"[collision]\nR_B = -1\n", "collision.R_B", "= -1", ">= 0"},
      {"[collision]\nv0 = 0\n", "collision.v0", "= 0", "> 0"},
      {"[collision]\ngap_rel = -0.05\n", "collision.gap_rel", "= -0.05", "> 0"},
      {"[collision]\nseed = -3\n", "collision.seed", "= -3", "must be an integer >= 0"},
      {"[run]\nc_dt = 1.01\n", "run.c_dt", "= 1.01", "0 < c_dt <= 1"},
      {"[run]\ndt = -1e-6\n", "run.dt", "= -1", ">= 0"},
      {"[run]\nt_quiet = -1\n", "run.t_quiet", "= -1", ">= 0"},
      {"[run]\nt_cap = -1\n", "run.t_cap", "= -1", ">= 0"},
      {"[run]\nt_1 = -1\n", "run.t_1", "= -1", ">= 0"},
      {"[run]\ngamma = -5\n", "run.gamma", "= -5", ">= 0"},
      {"[run]\nE_stored_rel = 0\n", "run.E_stored_rel", "= 0", "> 0"},
      {"[run]\nrelax = \"dampd\"\n", "run.relax", "= \"dampd\"", "must be one of \"damped\" or \"none\""},
      {"[material]\ncontact = \"hertz\"\n", "material.contact", "= \"hertz\"", "\"potential\" or \"kh\""},
      {"[run]\nledger_tol = 0\n", "run.ledger_tol", "= 0", "> 0"},
      {"[run]\nsample_every = -1\n", "run.sample_every", "= -1", "must be an integer >= 0"},
      {"[run]\nsnapshots = -2\n", "run.snapshots", "= -2", "must be an integer >= 0"},
      {"[run]\nsnapshots = 3000000000\n", "run.snapshots", "= 3000000000", "<= 2147483647"},
      {"[material]\nt_eps = nan\n", "material.t_eps", "= nan", "finite"},
      {"[material]\nt_eps = inf\n", "material.t_eps", "= inf", "finite"},
      {"[collision]\nb = inf\n", "collision.b", "= inf", "finite"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.toml);
    const std::string m = parse_error(c.toml);
    EXPECT_CONTAINS(m, "run.toml: ");
    EXPECT_CONTAINS(m, std::string(c.key) + " " + c.value);
    EXPECT_CONTAINS(m, "out of range");
    EXPECT_CONTAINS(m, c.range);
    EXPECT_CONTAINS(m, "unit: ");
    EXPECT_CONTAINS(m, "to use the default");
  }
}

TEST(ConfigErrors, ImpactParameterMustBeBelowTheSumOfRadii) {
  // R_B = 0 means R_A: the limit is 2 R_A = 40.
  const std::string m = parse_error("[collision]\nb = 40.0\n");
  EXPECT_CONTAINS(m, "run.toml: collision.b = 40.0");
  EXPECT_CONTAINS(m, "|b| < R_A + R_B = 40.0");
  EXPECT_CONTAINS(m, "collision.R_A = 20.0");
  EXPECT_NO_THROW((void)parse_config("[collision]\nb = 39.9\n", "run.toml"));
  EXPECT_NO_THROW((void)parse_config("[collision]\nb = -39.9\n", "run.toml"));
  const std::string m2 = parse_error("[collision]\nR_A = 10\nR_B = 5\nb = -15\n");
  EXPECT_CONTAINS(m2, "collision.b = -15.0");
  EXPECT_CONTAINS(m2, "= 15.0");
  EXPECT_NO_THROW((void)parse_config("[collision]\nR_A = 10\nR_B = 5\nb = -14.5\n", "run.toml"));
}

TEST(ConfigErrors, MalformedTomlNamesLineAndColumn) {
  const std::string m = parse_error("[material]\nt_eps = 0.03\nrho = = 2\n");
  EXPECT_CONTAINS(m, "run.toml:3:");
  EXPECT_CONTAINS(m, "TOML syntax error");
  EXPECT_CONTAINS(m, "line 3");
  const std::string m2 = parse_error("[material\n");
  EXPECT_CONTAINS(m2, "run.toml:1:");
  const std::string m3 = parse_error("[material]\nt_eps = 0.03\nt_eps = 0.04\n");  // duplicate key
  EXPECT_CONTAINS(m3, "run.toml:3:");
}

TEST(ConfigErrors, UnknownKeySuggestsTheClosest) {
  const std::string m = parse_error("[material]\nt_epss = 0.05\n");
  EXPECT_CONTAINS(m, "run.toml: unknown key material.t_epss (= 0.05)");
  EXPECT_CONTAINS(m, "Did you mean material.t_eps?");
  EXPECT_CONTAINS(m, "Known keys in [material]: rho, h, Y_b");

  // A key in the wrong section points to the right one.
  const std::string m2 = parse_error("[run]\nseed = 7\n");
  EXPECT_CONTAINS(m2, "unknown key run.seed (= 7)");
  EXPECT_CONTAINS(m2, "Did you mean collision.seed (in section [collision])?");

  // Case slips are caught.
  const std::string m3 = parse_error("[material]\ny_b = 1e9\n");
  EXPECT_CONTAINS(m3, "material.y_b");
  EXPECT_CONTAINS(m3, "Did you mean material.Y_b?");

  // Nothing close: no suggestion, but the list of keys.
  const std::string m4 = parse_error("[lattice]\ncompletely_different = 1\n");
  EXPECT_CONTAINS(m4, "lattice.completely_different (= 1)");
  EXPECT_EQ(m4.find("Did you mean"), std::string::npos);
  EXPECT_CONTAINS(m4, "a, xi, w_min_rel");

  // A sub-table inside a section is an unknown key too.
  const std::string m5 = parse_error("[material.extra]\nx = 1\n");
  EXPECT_CONTAINS(m5, "unknown key material.extra");
}

TEST(ConfigErrors, UnknownSectionSuggestsTheClosest) {
  const std::string m = parse_error("[materail]\nt_eps = 0.05\n");
  EXPECT_CONTAINS(m, "run.toml: unknown section [materail]");
  EXPECT_CONTAINS(m, "Did you mean [material]?");
  const std::string m2 = parse_error("t_eps = 0.05\n");
  EXPECT_CONTAINS(m2, "run.toml: key t_eps = 0.05 is outside any section");
  EXPECT_CONTAINS(m2, "material.t_eps");
  const std::string m3 = parse_error("material = 5\n");
  EXPECT_CONTAINS(m3, "material = 5");
  EXPECT_CONTAINS(m3, "[material]");
}

TEST(ConfigErrors, WrongTypes) {
  struct Case {
    const char* toml;
    const char* key_value;
    const char* expected;
  };
  const std::vector<Case> cases{
      {"[material]\nt_eps = \"0.05\"\n", "material.t_eps = \"0.05\"", "expected a number"},
      {"[material]\nt_eps = true\n", "material.t_eps = true", "expected a number"},
      {"[material]\nt_eps = [0.05]\n", "material.t_eps = [", "expected a number"},
      {"[run]\nsnapshots = 5.0\n", "run.snapshots = 5.0", "expected an integer"},
      {"[run]\nsample_every = 2.5\n", "run.sample_every = 2.5", "expected an integer"},
      {"[run]\nsnapshots = \"5\"\n", "run.snapshots = \"5\"", "expected an integer"},
      {"[collision]\nseed = 1.0\n", "collision.seed = 1.0", "non-negative integer"},
      {"[material]\neuler_bernoulli = 1\n", "material.euler_bernoulli = 1", "true or false"},
      {"[material]\neuler_bernoulli = \"true\"\n", "material.euler_bernoulli = \"true\"", "true or false"},
      {"[material]\nbreak_in_compression = 0.0\n", "material.break_in_compression = 0.0", "true or false"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.toml);
    const std::string m = parse_error(c.toml);
    EXPECT_CONTAINS(m, std::string("run.toml: ") + c.key_value);
    EXPECT_CONTAINS(m, "has the wrong type");
    EXPECT_CONTAINS(m, c.expected);
    EXPECT_CONTAINS(m, "to use the default");
  }
}

TEST(ConfigErrors, ValidateChecksAConfigBuiltInCode) {
  RunConfig c;
  EXPECT_NO_THROW(validate(c));
  c.material.t_eps = -0.5;
  std::string m = config_error([&] { validate(c); });
  EXPECT_CONTAINS(m, "material.t_eps = -0.5");
  EXPECT_CONTAINS(m, "> 0");
  c = RunConfig{};
  c.run.snapshots = -1;
  m = config_error([&] { validate(c); });
  EXPECT_CONTAINS(m, "run.snapshots = -1");
  c = RunConfig{};
  c.collision.seed = std::numeric_limits<std::uint64_t>::max();  // cannot be written as TOML
  m = config_error([&] { validate(c); });
  EXPECT_CONTAINS(m, "collision.seed = 18446744073709551615");
  c = RunConfig{};
  c.lattice.a = std::nan("");
  m = config_error([&] { validate(c); });
  EXPECT_CONTAINS(m, "lattice.a = nan");
  c = RunConfig{};
  c.collision.R_B = 5.0;
  c.collision.b = 25.0;
  m = config_error([&] { validate(c); });
  EXPECT_CONTAINS(m, "collision.b = 25.0");
}

// ---------------------------------------------------------------- overrides

TEST(Overrides, ChangeValuesInOrder) {
  RunConfig c;
  apply_overrides(c, {"material.t_eps=0.05", "lattice.xi = 0.5", "material.euler_bernoulli=true",
                      "run.snapshots=12", "collision.seed=99", "collision.R_A=3", "material.t_eps=0.06"});
  EXPECT_EQ(c.material.t_eps, 0.06);
  EXPECT_EQ(c.lattice.xi, 0.5);
  EXPECT_TRUE(c.material.euler_bernoulli);
  EXPECT_EQ(c.run.snapshots, 12);
  EXPECT_EQ(c.collision.seed, 99u);
  EXPECT_EQ(c.collision.R_A, 3.0);  // integer accepted for a float
}

TEST(Overrides, CrossChecksRunAfterAllOverrides) {
  RunConfig c;
  // b = 30 needs R_A + R_B > 30; with the defaults (40) it is fine, then R_A = 10
  // makes it wrong; raising b first and the radius later is fine.
  apply_overrides(c, {"collision.b=50", "collision.R_A=30"});
  EXPECT_EQ(c.collision.b, 50.0);
  RunConfig c2;
  const std::string m = config_error([&] { apply_overrides(c2, {"collision.b=30", "collision.R_A=10"}); });
  EXPECT_CONTAINS(m, "collision.b = 30.0");
  EXPECT_CONTAINS(m, "collision.R_A=10");
}

// Each key of a set-up's own section ([wall], [explosion], [projectile]) is read by that
// set-up alone: changed under another set-up it is refused, naming the section; under its
// own it is taken. The keys of [collision] are read by every set-up.
TEST(Overrides, ASetupsOwnSectionActsOnlyInThatSetup) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> own{
      {"wall", {"wall.alpha_deg=30"}},
      {"explosion", {"explosion.r0_rel=0.5"}},
      {"projectile",
       {"projectile.width=30", "projectile.height=10", "projectile.x_hit=1", "projectile.alpha_deg=10",
        "projectile.rigid=false"}},
  };
  for (const auto& [kind, sets] : own) {
    for (const std::string& set : sets) {
      for (const char* other : {"collision", "wall", "explosion", "projectile"}) {
        RunConfig c;
        const std::vector<std::string> ov{std::string("setup.kind=") + other, set};
        if (kind == other) {
          EXPECT_NO_THROW(apply_overrides(c, ov)) << set << " under " << other;
        } else {
          const std::string m = config_error([&] { apply_overrides(c, ov); });
          EXPECT_CONTAINS(m, "which does not read [" + kind + "]");
        }
      }
    }
  }
  for (const char* kind : {"wall", "explosion", "projectile"}) {
    RunConfig c;
    EXPECT_NO_THROW(apply_overrides(c, {std::string("setup.kind=") + kind, "collision.R_A=12", "collision.v0=300"}))
        << kind;
  }
}

TEST(Overrides, AreRangeAndTypeChecked) {
  RunConfig c;
  std::string m = config_error([&] { apply_overrides(c, {"material.t_eps=-1"}); });
  EXPECT_CONTAINS(m, "override 'material.t_eps=-1': material.t_eps = -1 is out of range: must be > 0");
  EXPECT_CONTAINS(m, "current value 0.03");
  m = config_error([&] { apply_overrides(c, {"run.snapshots=2.5"}); });
  EXPECT_CONTAINS(m, "run.snapshots = 2.5");
  EXPECT_CONTAINS(m, "wrong type");
  m = config_error([&] { apply_overrides(c, {"material.euler_bernoulli=yes"}); });
  EXPECT_CONTAINS(m, "material.euler_bernoulli = yes");
  EXPECT_CONTAINS(m, "not a TOML value");
  m = config_error([&] { apply_overrides(c, {"collision.seed=-5"}); });
  EXPECT_CONTAINS(m, "collision.seed = -5");
  m = config_error([&] { apply_overrides(c, {"lattice.a="}); });
  EXPECT_CONTAINS(m, "override 'lattice.a='");
  m = config_error([&] { apply_overrides(c, {"lattice.a=1\nlattice.xi = 2"}); });
  EXPECT_CONTAINS(m, "lattice.a");
  // The config is unchanged by the failed overrides.
  EXPECT_EQ(config_to_json(c), config_to_json(RunConfig{}));
}

TEST(Overrides, MalformedOrUnknownNameTheOverride) {
  RunConfig c;
  std::string m = config_error([&] { apply_overrides(c, {"material.t_eps"}); });
  EXPECT_CONTAINS(m, "override 'material.t_eps': missing '='");
  m = config_error([&] { apply_overrides(c, {"material.t_epss=0.1"}); });
  EXPECT_CONTAINS(m, "override 'material.t_epss=0.1'");
  EXPECT_CONTAINS(m, "unknown key material.t_epss (= 0.1)");
  EXPECT_CONTAINS(m, "Did you mean material.t_eps?");
  m = config_error([&] { apply_overrides(c, {"mat.t_eps=0.1"}); });
  EXPECT_CONTAINS(m, "override 'mat.t_eps=0.1'");
  EXPECT_CONTAINS(m, "unknown section [mat]");
  m = config_error([&] { apply_overrides(c, {"t_eps=0.1"}); });
  EXPECT_CONTAINS(m, "override 't_eps=0.1'");
  EXPECT_CONTAINS(m, "material.t_eps");
}

// ---------------------------------------------------------------- output

TEST(Output, JsonHasEveryKey) {
  const RunConfig c = parse_config(kAllKeys, "<string>");
  const nlohmann::json j = config_to_json(c);
  const std::vector<std::pair<std::string, std::vector<std::string>>> keys{
      {"lattice", {"a", "xi", "w_min_rel"}},
      {"material",
       {"rho", "h", "Y_b", "nu_b", "euler_bernoulli", "Y_p", "t_eps", "t_theta_deg", "break_in_compression",
        "gamma_n", "mu", "v_slip", "contact"}},
      {"setup", {"kind"}},
      {"collision", {"R_A", "R_B", "R_B_rel", "v0", "b", "b_rel", "gap_rel", "seed"}},
      {"wall", {"alpha_deg"}},
      {"explosion", {"r0_rel"}},
      {"projectile", {"width", "height", "x_hit", "alpha_deg", "rigid"}},
      {"run", {"c_dt", "dt", "relax", "t_quiet", "t_1", "t_1_crossings", "gamma", "E_stored_rel", "t_cap", "ledger_tol", "sample_every",
               "snapshots", "threads", "checkpoint_every"}},
  };
  ASSERT_EQ(j.size(), 8u);
  std::size_t n = 0;
  for (const auto& [sec, ks] : keys) {
    ASSERT_TRUE(j.contains(sec)) << sec;
    EXPECT_EQ(j[sec].size(), ks.size()) << sec;
    for (const auto& k : ks) EXPECT_TRUE(j[sec].contains(k)) << sec << "." << k;
    n += ks.size();
  }
  EXPECT_EQ(n, 46u);
  EXPECT_EQ(j["material"]["t_eps"].get<double>(), 0.05);
  EXPECT_TRUE(j["material"]["euler_bernoulli"].is_boolean());
  EXPECT_TRUE(j["run"]["snapshots"].is_number_integer());
  EXPECT_EQ(j["collision"]["seed"].get<std::uint64_t>(), 123456789012u);
  EXPECT_EQ(j["collision"]["b"].get<double>(), -4.5);
}

TEST(Output, TomlRoundTrips) {
  RunConfig c = parse_config(kAllKeys, "<string>");
  // Values that need all 17 digits.
  c.material.t_eps = 0.1 + 0.2;
  c.lattice.a = 1.0 / 3.0;
  c.material.Y_b = 3.0e9 * (1.0 + 1e-15);
  c.run.dt = 4.9406564584124654e-324;  // smallest subnormal
  c.collision.b = -1e-300;
  c.collision.seed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  const std::string text = config_to_toml(c);
  const RunConfig back = parse_config(text, "<round trip>");
  EXPECT_EQ(config_to_json(back), config_to_json(c)) << text;
  EXPECT_EQ(back.material.t_eps, 0.1 + 0.2);
  EXPECT_EQ(back.lattice.a, 1.0 / 3.0);
  EXPECT_EQ(back.run.dt, 4.9406564584124654e-324);
  EXPECT_EQ(back.collision.seed, c.collision.seed);
  // And the defaults.
  EXPECT_EQ(config_to_json(parse_config(config_to_toml(RunConfig{}), "<d>")), config_to_json(RunConfig{}));
  // Floats are written as floats, so the file documents the type.
  EXPECT_NE(config_to_toml(RunConfig{}).find("a = 1.0"), std::string::npos);
}

TEST(Output, MarkdownReferenceListsEveryKey) {
  const std::string md = config_reference_markdown();
  EXPECT_CONTAINS(md, "| key | type | unit | default | allowed range | meaning |");
  EXPECT_CONTAINS(md, "| `material.t_eps` | float | - | 0.03 | > 0 | failure elongation |");
  EXPECT_CONTAINS(md, "`collision.seed` | integer");
  EXPECT_CONTAINS(md, "`run.snapshots` | integer");
  EXPECT_CONTAINS(md, "`material.euler_bernoulli` | boolean | - | false | true or false");
  EXPECT_CONTAINS(md, "\\|b\\| < R_A + R_B");  // pipes escaped inside the table
  std::size_t rows = 0;
  for (std::size_t p = md.find("\n| `"); p != std::string::npos; p = md.find("\n| `", p + 1)) ++rows;
  EXPECT_EQ(rows, 46u);
}

TEST(Output, ManPageReferenceHasAnEntryForEveryKeyOfTheTable) {
  // fragsim-config(5) is made from the same key table as the markdown: one entry (.TP, the key
  // in bold, its meaning, then type, unit, default and range) per key, under its section.
  const std::string man = config_reference_man("9.9.9-test");
  EXPECT_EQ(man.rfind(".TH FRAGSIM-CONFIG 5 \"\" \"fragsim 9.9.9-test\" \"File Formats\"\n", 0), 0u);
  const std::vector<ConfigKeyInfo> keys = config_keys();
  ASSERT_EQ(keys.size(), 46u);
  std::size_t entries = 0;
  for (std::size_t p = man.find("\n.TP\n"); p != std::string::npos; p = man.find("\n.TP\n", p + 1)) ++entries;
  EXPECT_EQ(entries, keys.size());
  std::size_t last = 0;
  for (const ConfigKeyInfo& k : keys) {
    SCOPED_TRACE(k.section + "." + k.key);
    const std::size_t sec = man.find("\n.SS [" + k.section + "]\n");
    ASSERT_NE(sec, std::string::npos);
    const std::size_t at = man.find("\n.TP\n.B " + k.key + "\n", sec);
    ASSERT_NE(at, std::string::npos);
    EXPECT_GT(at, last);  // in the order of the table
    last = at;
    const std::string entry = man.substr(at, man.find("\n.TP", at + 1) - at);
    EXPECT_CONTAINS(entry, "; unit " + k.unit + "; default ");
  }
  EXPECT_CONTAINS(man, ".TP\n.B t_eps\nfailure elongation.\n.br\nfloat; unit -; default 0.03; allowed > 0.\n");
  // A minus before a digit is a minus sign, not a hyphen that could break the line.
  EXPECT_CONTAINS(man, "allowed \\-1 < nu_b < 0.5.");
  // No text line is read as a request: every line starting with "." is a macro of the page.
  std::istringstream lines(man);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '.') continue;
    const std::string macro = line.substr(0, line.find(' '));
    EXPECT_TRUE(macro == ".TH" || macro == ".SH" || macro == ".SS" || macro == ".TP" || macro == ".B" ||
                macro == ".BR" || macro == ".br" || macro == ".PP" || macro == ".nf" || macro == ".fi")
        << line;
  }
}

TEST(Config, StringKeysTakeQuotedOrBareWordsAndNameTheChoices) {
  RunConfig c;
  apply_overrides(c, {"run.relax=none", "material.contact=\"kh\""});
  EXPECT_EQ(c.run.relax, "none");
  EXPECT_EQ(c.material.contact, "kh");
  try {
    apply_overrides(c, {"run.relax=dampd"});
    FAIL() << "accepted run.relax=dampd";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run.relax"), std::string::npos) << m;
    EXPECT_NE(m.find("\"damped\" or \"none\""), std::string::npos) << m;
    EXPECT_NE(m.find("keep the current value \"none\""), std::string::npos) << m;
  }
  try {
    (void)parse_config("[run]\nrelax = 1\n", "<string>");
    FAIL() << "accepted relax = 1";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("wrong type"), std::string::npos) << m;
    EXPECT_NE(m.find("Allowed: \"damped\" or \"none\""), std::string::npos) << m;
  }
  // The TOML written back reads to the same values.
  EXPECT_EQ(parse_config(config_to_toml(c), "<string>").run.relax, "none");
}

}  // namespace
}  // namespace fragsim
