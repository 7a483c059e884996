#pragma once
// The finite-size summary of a study across its sizes (STUDY.md section 4, revision 3): what
// `fragsim analyze` adds to the per-R analysis when a study has two or more radii.
//
// - Per R: tau from the events pooled within one spacing of eta_c (and the scan over the
//   pooled width and the window's edges), and beta and gamma with eta_c moved by its error.
// - Across R: the data collapse of < M_2 / M_1 >(eta, R) (finite_size.hpp) over the points
//   with |eta - eta_c(R)| <= collapse_t_max eta_c(R), and eta_c(R) extrapolated with the
//   collapse's 1/nu. (The peak's height and width against R are in the study's analysis.)
#include <string>
#include <vector>

#include "analysis/finite_size.hpp"
#include "analysis/stats.hpp"

namespace fragsim::analysis {

struct CriticalParams {
  /// Pooled widths for tau, in units of the refinement spacing (dimensionless); the first
  /// is the one reported as tau at eta_c.
  std::vector<double> tau_pool_widths{1.0, 0.5, 2.0};
  /// Spacing of the grid near eta_c (control-variable units): the study's refinement spacing.
  double spacing = 0.02;
  /// Points of the collapse: relative distance |eta - eta_c| / eta_c at most this (dimensionless),
  /// the outer edge of the beta and gamma windows.
  double collapse_t_max = 0.40;
  /// Half width of the collapse's eta_c search around the range of the eta_c(R) (control units).
  double collapse_eta_margin = 0.2;
};

struct SizeSummary {
  double R = 0.0;
  Value eta_c;                       ///< the eta_c the fits used, with its bootstrap error
  std::vector<PooledTau> tau;        ///< one per CriticalParams::tau_pool_widths
  EtaCSensitivity sensitivity;       ///< beta and gamma at eta_c -+ its error
};

struct CriticalSummary {
  std::vector<SizeSummary> sizes;
  CollapseFit collapse;
  EtaCExtrapolation eta_inf;
};

CriticalSummary critical_summary(const std::vector<Series>& series, const std::vector<SeriesAnalysis>& analyses,
                                 const AnalysisParams& p, const CriticalParams& c);

}  // namespace fragsim::analysis
