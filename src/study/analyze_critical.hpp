#pragma once
// The critical point across sizes in `fragsim analyze` (STUDY.md section 4, revision 3): the
// analysis.json member "critical" and its data files, from the per-R analyses of the base
// configuration (analysis/critical.hpp) and the study's percolation twin
// (analysis/percolation_twin.hpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fragsim/analysis/study_analysis.hpp"

#include "analysis/stats.hpp"
#include "study/study.hpp"

namespace fragsim {

/// Why the eta_c that the fits of a series use is not measured (the study's rule, the same for a
/// fragmentation series and its percolation twin); nullopt when it is. Defined in analyze.cpp.
std::optional<std::string> eta_c_reason(const analysis::SeriesAnalysis& a);

/// Writes data/fig19_collapse.csv, data/tau_pooled.csv and data/twin.csv and returns analysis.json's
/// "critical"; every estimate as measurement_json writes it (a value, or null with the reason).
/// `eta_c_why[r]`: why eta_c of res[r] is not measured (the study's rule), empty when it is;
/// what rests on it (tau pooled around it, beta and gamma, the collapse's window) says so.
Critical critical_summary(const StudyDef& def, const std::vector<analysis::Series>& series,
                             const std::vector<analysis::SeriesAnalysis>& res,
                             const std::vector<std::optional<std::string>>& eta_c_why,
                             const analysis::AnalysisParams& p, const std::filesystem::path& data);

}  // namespace fragsim
