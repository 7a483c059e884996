#pragma once
// The engine state behind a Collision, for the tests and benchmarks that check the
// physics on it. The public API (fragsim/run.hpp) never hands out a World.
#include "dynamics/world.hpp"
#include "fragsim/run.hpp"

namespace fragsim {
/// The world a collision runs (defined in run/collision.cpp).
World& world_of(Collision& c);
}  // namespace fragsim
