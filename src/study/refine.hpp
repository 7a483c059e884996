#pragma once
// The refinement of a study's grid around the transition (STUDY.md section 1, revision 3;
// [study.refine]): per variant, R and round, the eta points to add, planned from the stored
// events alone (no clock, no thread order), so that a resumed or repeated study adds the
// same points. A plan is stored in the store's meta table (refine_meta_key) before its
// events run, and a stored plan is never planned again.
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "study/event.hpp"
#include "study/study.hpp"

namespace fragsim {

inline constexpr double kRefineNaN = std::numeric_limits<double>::quiet_NaN();

/// One point added by a refinement round.
struct RefinePoint {
  int eta_index = 0;  ///< kRefineIndexBase + k for eta = k * spacing
  double eta = 0.0;   ///< control value (unit: -)
  int n_events = 0;   ///< events at the point (unit: -)
};

/// One round of the refinement of one (variant, R): the estimates it started from, the
/// window they give and the points it added.
struct RefineRound {
  int variant = 0;
  double R = 0.0;   ///< disc radius (unit: cm)
  int round = 1;    ///< 1 or 2
  /// The two estimates of eta_c from the grid before this round, each with its bootstrap
  /// error (NaN where there is none; unit: -).
  double eta_c_epsR = kRefineNaN, eta_c_epsR_error = kRefineNaN;
  double eta_c_M2M1 = kRefineNaN, eta_c_M2M1_error = kRefineNaN;
  /// The window: both estimates with their errors, widened by half_width on each side and
  /// clipped to the coarse grid's eta range (NaN when neither estimate exists; unit: -).
  double window_lo = kRefineNaN, window_hi = kRefineNaN;
  std::vector<RefinePoint> points;  ///< added, in increasing eta
  std::vector<double> present;      ///< eta values of the window already in the grid, not added again
  std::string reason;               ///< the estimates and the window in words, for the report
};

/// Key of the plan of one (variant, R, round) in the store's meta table.
std::string refine_meta_key(int variant, double R, int round);
/// A plan as the JSON text of the meta table, and back (finite doubles bit for bit, NaN as null).
std::string refine_round_to_json(const RefineRound& r);
RefineRound refine_round_from_json(const std::string& text);

/// The eta of point k of the refinement lattice, k * spacing rounded to 10 decimals
/// (0.62, not 0.6200000000000001), and its eta_index.
double refine_eta(int k, double spacing);
int refine_index(int k);

/// Plans round `round` of (variant, R) from `events`: the grid events of that variant and R
/// (coarse points and the points of earlier rounds, complete), with the eta axis of the
/// calibrated E_s. `grid_eta`: the eta of every point already in the grid there. Uses the
/// study's own estimators (analysis::analyse with the default AnalysisParams).
RefineRound plan_refinement(const StudyDef& def, int variant, double R, int round, std::span<const EventRecord> events,
                            double E_s, const std::vector<double>& grid_eta);

}  // namespace fragsim
