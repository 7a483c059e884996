#pragma once
// The tables of the page, each an HTML section from analysis.json: the results at a
// glance, tables 12 and 13, finite size and the fit windows, the critical point (table_critical.cpp), the refinement, the variants, the largest fragments (tables.cpp),
// and the run checks with the warning on capped events (run_checks.cpp).
#include <initializer_list>
#include <string>

#include "report/data.hpp"

namespace fragsim::report_detail {

/// A table row; the first cell is a header cell (all of them when `header`).
std::string row(std::initializer_list<std::string> cells, bool header = false);

/// The members of an object as a two-column table, or a note that it is not given.
std::string kv_table(const json* obj);

/// The keys of one section of the configuration (analysis.json "material" or "lattice") with their
/// values, units and meanings from the configuration's key table (fragsim/config/config.hpp).
std::string config_table(const json* obj, const char* section);

/// The results at a glance: what a reader looks for first (docs/STUDY.md section 6).
std::string at_a_glance(const Ctx& ctx);

/// Table 12: material, lattice and measured energies.
std::string table12(const Ctx& ctx);

/// Table 13: exponents and scaling relations.
std::string table13(const Ctx& ctx);

/// Finite size: eta_c, the <M_2/M_1> peak and tau by R; tau against its window; the
/// moment-scatter slopes against their threshold (docs/STUDY.md sections 4 and 5).
std::string finite_size_tables(const Ctx& ctx);

/// The critical point across sizes (analysis.json "critical"): the collapse, eta_c(R -> inf), tau
/// pooled and beta, gamma with eta_c moved per R, and the percolation twin with each bias
/// (table_critical.cpp); empty when the analysis has no such member.
std::string critical_tables(const Ctx& ctx);

/// The variants of [study.vary] side by side (docs/STUDY.md section 9); empty without variants.
std::string variants_table(const Ctx& ctx);

/// The points added by [study.refine]: R, point, round, events and the reason (the estimates and
/// the window); empty for a study without refinement.
std::string refinement_table(const Ctx& ctx);

/// The largest and second largest fragment of each eta at the largest R (base configuration):
/// mass fraction, speed, |spin|, direction; empty when analysis.json has none.
std::string largest_fragments_table(const Ctx& ctx);

/// The warning at the top of the page when any event reached the time cap; empty otherwise.
std::string capped_warning(const StudyAnalysis& a);

/// Per grid point: the events, the capped ones and the largest ledger error; the run length per R.
std::string run_checks(const Ctx& ctx);

}  // namespace fragsim::report_detail
