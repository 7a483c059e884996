#pragma once
// What the run layer reads off the live world for the layers above it: the fragments of
// its state and a copy of the state for output. Nothing above the run layer sees a World.
#include "analysis/fragments.hpp"
#include "fragsim/base/snapshot.hpp"

namespace fragsim {
class World;
/// The fragments of the world's current state (analysis/fragments.hpp on its arrays).
FragmentSet find_fragments(const World& w);
/// A copy of the world's state for output, with its fragments.
Snapshot take_snapshot(const World& w);
}  // namespace fragsim
