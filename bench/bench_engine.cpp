// Engine benchmarks: the stages of one step and whole runs, in polygon-steps per second.
// Scenes come from the same definitions as the tests (the collision of MODEL.md section 6).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "run/world_access.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"

namespace fragsim {
namespace {

/// Two intact discs of radius R pressed together: unbreakable beams, run from the
/// collision set-up until they have been in contact for 300 steps.
std::unique_ptr<Simulation> discs_in_contact(double R) {
  RunConfig c;
  c.collision.R_A = R;
  c.collision.v0 = 1000.0;
  c.material.t_eps = 1e9;
  c.material.t_theta_deg = 1e9;
  c.run.c_dt = 0.1;  // the same simulated time (300 steps) as before the default became 0.3
  auto col = std::make_unique<Simulation>(c);
  World& w = world_of(*col);
  w.compute_forces();
  int in_contact = 0;
  while (in_contact < 300) {
    w.step();
    if (w.bodies_touch) ++in_contact;
  }
  return col;
}

/// An intact disc of radius R pressed on the wall (setup.kind = "wall"), run until it has
/// touched the wall for 300 steps.
std::unique_ptr<Simulation> disc_on_wall(double R) {
  RunConfig c;
  c.setup.kind = "wall";
  c.collision.R_A = R;
  c.collision.v0 = 1000.0;
  c.material.t_eps = 1e9;
  c.material.t_theta_deg = 1e9;
  c.run.c_dt = 0.1;
  auto col = std::make_unique<Simulation>(c);
  World& w = world_of(*col);
  w.compute_forces();
  int in_contact = 0;
  while (in_contact < 300) {
    w.step();
    if (w.wall_touch) ++in_contact;
  }
  return col;
}

void report(benchmark::State& state, const World& w) {
  state.counters["polygons"] = static_cast<double>(w.poly.size());
  state.counters["polygon_steps_per_s"] =
      benchmark::Counter(static_cast<double>(w.poly.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BeamPass(benchmark::State& state) {
  auto col = discs_in_contact(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  for (auto _ : state) {
    w.beams_and_breaking();
    benchmark::ClobberMemory();
  }
  state.counters["beams"] = static_cast<double>(w.beams.size());
  report(state, w);
}
BENCHMARK(BM_BeamPass)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_ContactPass(benchmark::State& state) {
  auto col = discs_in_contact(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  w.broad_phase();
  for (auto _ : state) {
    w.contact_pass();
    benchmark::ClobberMemory();
  }
  state.counters["contacts"] = static_cast<double>(w.contacts.size());
  report(state, w);
}
BENCHMARK(BM_ContactPass)->Arg(20)->Unit(benchmark::kMicrosecond);

/// The wall stage alone: a scan of every polygon against the wall, the clip of those that reach it.
void BM_WallPass(benchmark::State& state) {
  auto col = disc_on_wall(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  for (auto _ : state) {
    w.wall_pass();
    benchmark::ClobberMemory();
  }
  report(state, w);
}
BENCHMARK(BM_WallPass)->Arg(20)->Unit(benchmark::kMicrosecond);

/// One whole step of a disc pressed on the wall (one R = 20 cm disc: half the polygons of BM_WholeStep/20).
void BM_WholeStepOnWall(benchmark::State& state) {
  auto col = disc_on_wall(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  for (auto _ : state) w.step();
  report(state, w);
}
BENCHMARK(BM_WholeStepOnWall)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_BroadPhase(benchmark::State& state) {
  auto col = discs_in_contact(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  for (auto _ : state) {
    w.broad_phase();
    benchmark::ClobberMemory();
  }
  report(state, w);
}
BENCHMARK(BM_BroadPhase)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_WholeStep(benchmark::State& state) {
  auto col = discs_in_contact(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  for (auto _ : state) w.step();
  report(state, w);
}
BENCHMARK(BM_WholeStep)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_DampInternal(benchmark::State& state) {
  // The relaxation phase's extra stage: one exact damping step of the whole world as one
  // fragment (the cost does not depend on how many fragments there are).
  auto col = discs_in_contact(static_cast<double>(state.range(0)));
  World& w = world_of(*col);
  const std::vector<std::int32_t> label(w.poly.size(), 0);
  for (auto _ : state) {
    w.damp_internal(label, 1, 0.999);
    benchmark::ClobberMemory();
  }
  report(state, w);
}
BENCHMARK(BM_DampInternal)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_CollisionToRelaxation(benchmark::State& state) {
  std::uint64_t steps = 0;
  std::size_t polygons = 0;
  for (auto _ : state) {
    RunConfig c;
    c.collision.R_A = static_cast<double>(state.range(0));
    c.collision.v0 = static_cast<double>(state.range(1));
    c.run.c_dt = static_cast<double>(state.range(2)) / 100.0;
    Simulation col(c);
    const RunResult r = col.run();
    steps += r.steps;
    polygons = r.polygons_A + r.polygons_B;
    state.counters["broken"] = r.broken_A + r.broken_B;
    state.counters["relaxed"] = r.relaxed;
    state.counters["wave_crossings"] = r.t_sim / r.wave_time;
  }
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
  state.counters["polygon_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps * polygons), benchmark::Counter::kIsRate);
}
// One whole event with the default end of a run (relax = "damped"): R = 10 cm and R = 20 cm
// at v0 = 1423 cm/s (eta about 0.5), at c_dt = 0.1 and 0.3 (the third argument, in 1/100).
BENCHMARK(BM_CollisionToRelaxation)
    ->Args({10, 1423, 10})
    ->Args({20, 1423, 10})
    ->Args({20, 1423, 30})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace fragsim
