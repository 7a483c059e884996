#pragma once
#include "io/snapshot.hpp"

namespace fragsim {
class World;
/// A copy of the world's state for output, with its fragments.
Snapshot take_snapshot(const World& w);
}  // namespace fragsim
