#pragma once
// The percolation twin of a study (STUDY.md section 7): the method's own bias measured on a
// system whose answer is known. For each size of the study, bond percolation on an L x L
// lattice with about as many sites as one disc has polygons runs through the same grid
// design, the same refinement rule (refine_window.hpp), the same events per point and the
// same analysis (analyse(), tau_pooled(), the collapse); each exponent's bias is its
// measured value minus the exact one (PercolationExact), where it is measured.
//
// The grid. The twin's control variable is x = 1 - p (percolation.hpp). The study's grid,
// refinement spacing and widths are carried over scaled by x_c / eta_ref, where eta_ref is
// the study's own estimate of eta_c at that size and x_c = 1/2: the twin's grid then sits
// around its transition as the study's sits around its own, with the same relative
// resolution. This places the grid only; every estimate on it is made blind, as the study's.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/finite_size.hpp"
#include "analysis/percolation.hpp"
#include "analysis/refine_window.hpp"
#include "analysis/stats.hpp"

namespace fragsim::analysis {

struct TwinSpec {
  int L = 32;                       ///< lattice side (sites; L^2 about the polygons of one disc)
  std::vector<double> x;            ///< coarse grid of x = 1 - p, increasing
  std::vector<int> n;               ///< realisations per coarse point (parallel to x)
  double spacing = 0.01;            ///< refinement lattice in x (unit: -)
  double half_width = 0.01;         ///< widening of the window on each side (unit: -)
  int n_refine = 10;                ///< realisations per added point
  int rounds = 1;                   ///< refinement rounds (0 to 2)
  int max_points = 25;              ///< most points added per round
  std::uint64_t seed = 1;
};

/// L for a disc of `polygons` polygons: the nearest integer to sqrt(polygons) (>= 2).
int twin_side(double polygons);

/// A study's grid carried over to x (see the header comment): every eta times 0.5 / eta_ref.
TwinSpec twin_spec(int L, const std::vector<double>& eta, const std::vector<int>& n_events, double spacing,
                   double half_width, int n_refine, int rounds, int max_points, double eta_ref, std::uint64_t seed);

struct TwinRound {
  int round = 1;
  double x_c = kNaN, x_c_error = kNaN;  ///< max < M_2 / M_1 > on the grid before the round, bootstrap error
  RefineWindow window;
  std::vector<double> added;            ///< x of the added points
};

struct TwinResult {
  int L = 0;
  std::vector<TwinRound> rounds;
  Series series;                        ///< every realisation (mass quantum 1)
  SeriesAnalysis analysis;              ///< with CriticalFrom::M2M1
  PooledTau tau;                        ///< pooled within one spacing of x_c
};

/// Runs the twin: the coarse grid, then `rounds` refinements, then the analysis. Realisation
/// r at point i (points numbered in the order they were added) uses the stream index
/// i * 2^32 + r, so the result is a function of the spec alone.
TwinResult percolation_twin(const TwinSpec& spec, const AnalysisParams& p);

/// The curves of < M_2 / M_1 >(x) of several twins (L as the size), for fit_collapse: the
/// points with |x - x_c(L)| <= t_max x_c(L), x_c(L) each twin's own estimate.
std::vector<CollapseCurve> twin_curves(const std::vector<TwinResult>& twins,
                                       double t_max = std::numeric_limits<double>::infinity());

}  // namespace fragsim::analysis
