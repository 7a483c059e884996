// One run on several threads (run.threads): the state after every run is the same bit for
// bit for 1, 2 and 3 threads, on breaking, spinning (off-centre) and unequal collisions, a
// wall and an explosion. Forces are summed per polygon in list order whatever the count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <algorithm>
#include <vector>

#include "dynamics/threads.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"
#include "run/world_access.hpp"

namespace fragsim {
namespace {

double wave_speed() { return std::sqrt(MaterialDef{}.Y_b / MaterialDef{}.rho); }

/// Every array of the state and every break, as raw bytes.
std::vector<unsigned char> state_bytes(const World& w) {
  std::vector<unsigned char> out;
  auto put = [&](const std::vector<double>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(double));
  };
  const Polygons& P = w.poly;
  for (const auto* v : {&P.x, &P.y, &P.phi, &P.vx, &P.vy, &P.w, &P.fx, &P.fy, &P.tq}) put(*v);
  put({w.E_R, w.E_diss_contact, w.E_diss_relax, w.U_beams, w.U_contacts, w.time});
  for (const BreakRecord& b : w.breaks) put({static_cast<double>(b.beam), static_cast<double>(b.step), b.U});
  return out;
}

struct Case {
  std::string name;
  RunConfig cfg;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  RunConfig head;
  head.collision.R_A = 5.0;
  head.collision.v0 = 0.03 * wave_speed();
  head.collision.seed = 2;
  // Eight wave-crossing times 2R/c: every case breaks well before; keeps the test short.
  head.run.t_cap = 8.0 * 2.0 * 5.0 / wave_speed();
  c.push_back({"breaking head-on", head});
  RunConfig grazing = head;
  grazing.collision.b = 6.0;  // spins the discs and their fragments
  grazing.material.gamma_n = 2e4;
  grazing.material.mu = 0.3;  // the dissipative contact path too
  c.push_back({"grazing, spinning, damped and with friction", grazing});
  RunConfig unequal = head;
  unequal.collision.R_B = 3.0;
  unequal.collision.b = 2.0;
  unequal.collision.v0 = 0.05 * wave_speed();
  c.push_back({"unequal, off-centre, violent", unequal});
  RunConfig wall = head;
  wall.setup.kind = "wall";
  c.push_back({"wall", wall});
  RunConfig boom = head;
  boom.setup.kind = "explosion";
  boom.collision.v0 = 0.1 * wave_speed();
  c.push_back({"explosion", boom});
  return c;
}

TEST(Threads, EveryThreadCountGivesTheSameStateBitForBit) {
  for (const Case& k : cases()) {
    std::vector<unsigned char> want;
    std::size_t broken = 0;
    for (const int threads : {1, 2, 3}) {
      RunConfig cfg = k.cfg;
      cfg.run.threads = threads;
      Simulation col(cfg);
      EXPECT_EQ(world_of(col).threads, threads) << k.name;
      const RunResult r = col.run();
      const std::vector<unsigned char> got = state_bytes(world_of(col));
      if (threads == 1) {
        want = got;
        broken = world_of(col).breaks.size();
        continue;
      }
      EXPECT_EQ(world_of(col).breaks.size(), broken) << k.name << ", " << threads << " threads";
      ASSERT_EQ(got.size(), want.size()) << k.name << ", " << threads << " threads";
      EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size()), 0) << k.name << ", " << threads << " threads";
      EXPECT_GT(r.steps, 100u) << k.name;
    }
    EXPECT_GT(broken, 0u) << k.name << ": the case must break beams to test the break path";
  }
}

TEST(Threads, ZeroLeavesTheCountToTheRuleAndAPositiveCountIsKept) {
  RunConfig cfg;
  cfg.collision.R_A = 3.0;
  cfg.collision.v0 = 0.01 * wave_speed();
  cfg.run.threads = 0;
  Simulation col(cfg);
  EXPECT_EQ(world_of(col).threads, automatic_threads(world_of(col).poly.size()));
  EXPECT_EQ(world_of(col).threads, 1) << world_of(col).poly.size() << " polygons need no second thread";
  cfg.run.threads = 3;
  Simulation three(cfg);
  EXPECT_EQ(world_of(three).threads, 3);
}

}  // namespace
}  // namespace fragsim
