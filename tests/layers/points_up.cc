// Compiled by the Layers.* tests with the include root of the analysis layer: the
// analysis layer may not see the engine (dynamics), so this must fail to compile.
#include "dynamics/world.hpp"
