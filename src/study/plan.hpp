#pragma once
// The plan of a study (fragsim study --plan N; StudyPlan in fragsim/study/study.hpp).
#include "fragsim/study/study.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fragsim {

/// The plan of `def` from what `store` holds, on `ranks` ranks (1: `jobs` threads, 0 = every core).
StudyPlan plan_of(const StudyDef& def, ResultsStore& store, int ranks, int jobs);

}  // namespace fragsim
