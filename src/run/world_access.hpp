#pragma once
// The engine state behind a Collision, for the tests and benchmarks that check the
// physics on it. The public API (fragsim/run/run.hpp) never hands out a World.
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"

namespace fragsim {
/// The friend of Simulation that reaches its engine (defined in run/simulation.cpp).
struct SimulationAccess {
  static World& world(Simulation& c);
};
/// The world a collision runs.
inline World& world_of(Simulation& c) { return SimulationAccess::world(c); }
}  // namespace fragsim
