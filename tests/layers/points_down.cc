// The control of Layers.AnalysisCannotIncludeTheEngine: the same compile, with a header
// of the analysis layer itself and one public header, must succeed.
#include "analysis/stats.hpp"
#include "fragsim/base/records.hpp"
