#pragma once
// Where a refinement adds points (STUDY.md section 1, revision 3), as a pure function of the
// estimates of the transition: used by the study's refinement (src/study/refine.cpp) and by
// its percolation twin (percolation_twin.hpp), so that both refine by the same rule.
//
// The rule: the window holds every estimate with its error (where they disagree it covers
// them all), widened by half_width on each side and clipped to the coarse grid's range. The
// points added are those of the lattice k * spacing inside the window that the grid does not
// hold yet (within 1e-3 spacing); when more than max_points, the max_points nearest the
// window's centre before widening (ties: the lower value), in increasing order.
#include <cstddef>
#include <span>
#include <vector>

namespace fragsim::analysis {

/// One estimate of the transition point with its error (NaN error: none; NaN value: no estimate).
struct TransitionEstimate {
  double value;
  double error;
};

/// Point k of the lattice: k * spacing rounded to 10 decimals (0.62, not 0.6200000000000001).
double lattice_value(int k, double spacing);

struct RefineWindow {
  bool ok = false;                 ///< false: no estimate, no window, nothing added
  double lo = 0.0, hi = 0.0;       ///< the window after widening and clipping
  double centre = 0.0;             ///< centre of the estimates' span, before widening
  std::vector<int> added;          ///< lattice indices k of the points to add, increasing
  std::vector<double> present;     ///< lattice values in the window that the grid holds already
  std::size_t candidates = 0;      ///< points the window offered before trimming to max_points
};

RefineWindow refine_window(std::span<const TransitionEstimate> estimates, double half_width, double spacing,
                           double grid_lo, double grid_hi, std::span<const double> grid, int max_points);

}  // namespace fragsim::analysis
