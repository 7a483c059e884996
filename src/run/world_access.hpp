#pragma once
// The engine state behind a Collision, for the tests and benchmarks that check the
// physics on it. The public API (fragsim/run/run.hpp) never hands out a World.
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"

namespace fragsim {
/// The friend of Collision that reaches its engine (defined in run/collision.cpp).
struct CollisionAccess {
  static World& world(Collision& c);
};
/// The world a collision runs.
inline World& world_of(Collision& c) { return CollisionAccess::world(c); }
}  // namespace fragsim
