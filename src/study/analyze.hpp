#pragma once
// `fragsim analyze`: every quantity, average, distribution, fit and table of STUDY.md
// sections 2 to 5, computed from a results store (never from a running simulation),
// written as the CSV files and analysis.json that `fragsim report` draws.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "analysis/stats.hpp"
#include "fragsim/analysis/study_analysis.hpp"
#include "study/store.hpp"

namespace fragsim {

/// Analyses the store into `report_dir/data/` (figNN_*.csv, analysis.json: analysis_json of
/// the result) and returns the analysis.
StudyAnalysis analyze_study(ResultsStore& store, const std::filesystem::path& report_dir,
                             const analysis::AnalysisParams& params = {});

}  // namespace fragsim
