#pragma once
// Finite-size analysis across the series of a study (STUDY.md section 4): the data collapse
// of < M_2 / M_1 >(eta, R), the extrapolation of eta_c(R), tau from the events pooled near
// eta_c, and how beta and gamma move when eta_c moves by its error.
//
// The collapse. Near a continuous transition the mean fragment size of a body of size L
// follows y(eta, L) = L^a f((eta - eta_c) L^b) with a = gamma / nu and b = 1 / nu; L is
// whatever length the caller gives (the radius R, in cm, for the discs). The quality of a
// trial (eta_c, a, b) is the measure of Houdayer and Hartmann (Phys. Rev. B 70, 014418,
// 2004): every point (x_s, y_s) = ((eta - eta_c) L^b, y L^-a), with error dy_s = dy L^-a,
// is compared with the master curve Y(x_s) that the other curves give there, a weighted
// straight line through the two points of each other curve that bracket x_s, with its
// error dY from the line's covariance:
//   S = (1 / N) sum over points with at least one bracketing curve of
//       (y_s - Y)^2 / (dy_s^2 + dY^2).
// S is about 1 when the curves fall onto one within their errors. The best parameters
// minimise S over a box: a grid search refined around its best node (deterministic; no
// start point to choose), each level's sub-box moved along while its best node lies on one of
// its faces, so that the search follows the valley of correlated a and b. The error of each parameter is the half width of the interval,
// with the other two held at the minimum, over which S stays below
// S_min + max(1, S_min) / N: the one-sigma rule for N S read as a chi-square, rescaled by
// S_min when the collapse is worse than the errors allow (as a fit's errors are by its
// reduced chi-square). Holding the others fixed neglects their correlation, so the errors
// are lower bounds. An interval that reaches the box's edge on a side bounds nothing there:
// that parameter gets no error (NaN) and the reason (`unbounded`), and is not measured.
#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "analysis/scaling.hpp"
#include "analysis/stats.hpp"

namespace fragsim::analysis {

/// One curve of the collapse: y(eta) with standard errors, at one system size L.
struct CollapseCurve {
  double L = kNaN;                  ///< system size (the caller's length unit; > 0)
  std::vector<double> eta, y, se;   ///< eta increasing; y > 0; se > 0 (points without are left out)
};

struct CollapseQuality {
  double S = kNaN;                  ///< Houdayer-Hartmann quality (NaN when no point has a bracketing curve)
  std::size_t n = 0;                ///< points that entered S
};

/// S of the trial (eta_c, a, b); a point enters only if |x_s| <= x_window.
CollapseQuality collapse_quality(std::span<const CollapseCurve> curves, double eta_c, double a, double b,
                                 double x_window = std::numeric_limits<double>::infinity());

/// The box searched by fit_collapse and its grid.
struct CollapseSearch {
  double eta_c_lo = kNaN, eta_c_hi = kNaN;   ///< eta_c range (control-variable units)
  double a_lo = 0.0, a_hi = 3.0;             ///< gamma / nu range (dimensionless)
  double b_lo = 0.05, b_hi = 3.0;            ///< 1 / nu range (dimensionless)
  int nodes = 21;                            ///< grid nodes per parameter and level (>= 3)
  int levels = 4;                            ///< grid levels, each around the best node of the last
  double x_window = std::numeric_limits<double>::infinity();  ///< see collapse_quality
  std::size_t min_points = 6;                ///< fewer points in S: no collapse
};

struct CollapseFit {
  Value eta_c, a, b;                         ///< a = gamma / nu, b = 1 / nu
  double S = kNaN;                           ///< at the minimum
  std::size_t n = 0;                         ///< points in S at the minimum
  /// Empty when measured; else why not (too few curves or points, minimum on the box's edge).
  std::string reason;
  /// Per parameter (eta_c, a, b): empty when its error interval closes inside the box, else why
  /// it does not (S stays below its limit out to the box's edge), and so why it is not measured.
  std::array<std::string, 3> unbounded;
  bool ok() const { return reason.empty(); }
};

CollapseFit fit_collapse(std::span<const CollapseCurve> curves, const CollapseSearch& search);

/// eta_c(L) = eta_inf + A L^-b with b = 1 / nu given: a weighted straight line in L^-b.
/// eta_inf's error combines the line's error with the shift of eta_inf when b moves by
/// b_se (in quadrature; b_se may be NaN, then only the line's).
struct EtaCExtrapolation {
  LineFit line;                              ///< eta_c against L^-b
  Value eta_inf;
  std::string reason;                        ///< empty when measured
  bool ok() const { return reason.empty(); }
};
EtaCExtrapolation extrapolate_eta_c(std::span<const double> L, std::span<const Value> eta_c, double b, double b_se);

/// A power law y ~ L^k through points with errors: log y against log L, weighted by se / y.
/// k with its error, or NaN (with a reason) for fewer than min_points usable points.
struct PowerLaw {
  LineFit line;
  Value exponent;
  std::string reason;
  bool ok() const { return reason.empty(); }
};
PowerLaw fit_power_law(std::span<const double> L, std::span<const Value> y, std::size_t min_points = 2);

/// tau from the fragments of every grid point with |eta - eta_c| <= half_width, pooled:
/// F(m) of the pooled masses and the fit over [tau_lo_units u, tau_hi_cutoff m_xi], m_xi
/// = < M_3 / M_2 > over the pooled events, and the fit for every pair of edges of
/// AnalysisParams::tau_lo_scan x tau_hi_scan.
struct PooledTau {
  double eta_c = kNaN, half_width = kNaN;
  std::size_t points = 0, events = 0;
  LogHistogram F;
  double cutoff_mass = kNaN;                 ///< m_xi
  ExponentFit fit;
  std::vector<TauWindow> scan;
  /// Why there is nothing to fit, when no event lies within half_width of eta_c; else empty.
  std::string reason;
};
PooledTau tau_pooled(const Series& s, double eta_c, double half_width, const AnalysisParams& p);

/// beta and gamma with eta_c moved by -shift, 0 and +shift (shift: the error of eta_c).
struct EtaCSensitivity {
  double shift = kNaN;
  ExponentFit beta_lo, beta_mid, beta_hi;
  ExponentFit gamma_lo, gamma_mid, gamma_hi;
};
EtaCSensitivity eta_c_sensitivity(std::span<const PointSummary> points, double eta_c, double shift,
                                  const AnalysisParams& p);

}  // namespace fragsim::analysis
