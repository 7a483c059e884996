// Compiled by the Layers.* tests with the include roots of the analysis layer: the public
// header of a layer above (the run's) is not among them, so this must fail to compile.
#include "fragsim/run/run.hpp"
