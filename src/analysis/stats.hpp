#pragma once
// Statistical analysis of a study (STUDY.md sections 2, 3 and 4).
//
// The library works on plain data and knows nothing of the simulation: an event is a
// list of pieces (mass and body id) plus a few scalars. The same code analyses the
// fragments of colliding discs and the clusters of bond percolation (STUDY.md
// section 7; see percolation.hpp). The adapter from the study's stored records is in
// event_adapter.hpp.
//
// Conventions.
// - "eta" is the control variable of a grid point; for percolation it is x = 1 - p.
// - Logarithms are natural; slopes do not depend on the base.
// - A quantity that is undefined is NaN (means, fits) or an empty std::optional
//   (the per-event mean fragment size M_2 / M_1).
// - Every window of every fit is a member of AnalysisParams, with its unit and
//   default; the same defaults serve every study and are never tuned per result.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace fragsim::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------
// Input

/// One piece of an event: a fragment (or a percolation cluster).
struct Piece {
  int body = 0;        ///< body id; the largest piece of each body id present is excluded from the moments
  double mass = 0.0;   ///< any mass unit (g for fragments, number of sites for clusters)
};

/// One event (one collision, or one percolation realisation).
struct Event {
  double R = 0.0;        ///< size label of the series (disc radius in cm; lattice side L for percolation)
  int point = 0;         ///< grid point index (the study's eta_index); events with equal (R, point) are averaged
  double eta = kNaN;     ///< control value of this event (eta; x = 1 - p for percolation)
  double E_0 = kNaN;     ///< impact energy; NaN when the system has none (percolation)
  double E_R = kNaN;     ///< released energy
  double M_tot = 0.0;    ///< total mass of the bodies (same unit as the piece masses)
  double unit_mass = kNaN;  ///< mean mass of one lattice element: a polygon (M_tot / polygons), a site (1)
  std::vector<Piece> fragments;
};

// ---------------------------------------------------------------------------------
// Per-event quantities (STUDY.md section 2)

/// Which pieces the single-event moments leave out.
enum class Exclusion {
  largest_of_each_body,  ///< the largest piece of every body id present (fragments: A and B; percolation: body 0 only)
  none,                  ///< every piece counts
};

/// Single-event moments M_k = sum' m^k, k = 0..5, and how many pieces were excluded.
struct Moments {
  std::array<double, 6> M{};
  std::size_t excluded = 0;
};
/// Moments of one event. With Exclusion::largest_of_each_body exactly one piece per
/// body id is left out (the first of equal largest masses), and nothing else.
Moments single_event_moments(std::span<const Piece> pieces, Exclusion rule = Exclusion::largest_of_each_body);

/// Derived quantities of one event.
struct EventStats {
  double eta = kNaN;
  double eps_R = kNaN;                 ///< E_R / E_0 (NaN when E_0 is not positive or not given)
  double M_max = 0.0;                  ///< sum over body ids of the largest piece of each
  double M_tot = 0.0;
  double order = kNaN;                 ///< M_max / M_tot (NaN when M_tot is not positive)
  std::array<double, 6> M{};           ///< moments without the largest piece of each body
  std::optional<double> M2M1;     ///< M_2 / M_1; empty when no piece is left after the exclusion
  std::size_t n_pieces = 0;
  double m_min = kNaN;                 ///< smallest piece mass (NaN for an event without pieces)
  double unit_mass = kNaN;             ///< Event::unit_mass
};
EventStats event_stats(const Event& e);

// ---------------------------------------------------------------------------------
// Averages and the fragment mass distribution (STUDY.md section 3)

/// Mean with its standard error (sample standard deviation / sqrt(n)); NaN entries are
/// skipped. value is NaN for n = 0, se is NaN for n < 2.
struct Mean {
  double value = kNaN;
  double se = kNaN;
  std::size_t n = 0;
};
Mean mean_se(std::span<const double> v);

/// The events of one grid point, reduced to their derived quantities.
struct GridPoint {
  int index = 0;                   ///< grid point index (Event::point)
  double eta = kNaN;               ///< mean of the events' eta
  std::vector<EventStats> events;
};

/// Averages over the events of one grid point.
struct PointSummary {
  int index = 0;
  double eta = kNaN;
  std::size_t n_events = 0;
  Mean eps_R;                      ///< < E_R / E_0 >
  Mean order;                      ///< < M_max / M_tot >
  Mean M2M1;                  ///< < M_2 / M_1 > over the events where it is defined (n says how many)
  std::array<Mean, 6> M;           ///< < M_k >
};
PointSummary summarise(const GridPoint& g);

/// All piece masses of the events of a grid point, pooled: (mass, multiplicity), sorted by mass.
struct PooledMasses {
  std::vector<std::pair<double, std::uint64_t>> counts;
  std::uint64_t total = 0;         ///< number of pieces
};

/// One series: every grid point at one R, sorted by eta, with the pooled masses.
struct Series {
  double R = 0.0;
  /// 0 for continuous masses (fragments); q > 0 when every mass is a multiple of q
  /// (percolation: q = 1 site). Then a histogram bin's width is q times the number of
  /// multiples of q inside it, so that bins are not biased by discreteness.
  double mass_quantum = 0.0;
  std::vector<GridPoint> points;
  std::vector<PooledMasses> pooled;  ///< parallel to points
  double unit_mass = kNaN;           ///< mean over the events of EventStats::unit_mass
};

/// Accumulates events into series without keeping their piece lists (so very many
/// events, e.g. percolation realisations, fit in memory).
class SeriesBuilder {
 public:
  explicit SeriesBuilder(double mass_quantum = 0.0) : quantum_(mass_quantum) {}
  void add(const Event& e);
  /// One series per R (increasing), points sorted by eta.
  std::vector<Series> finish() const;

 private:
  struct Acc {
    double R;
    int point;
    std::vector<EventStats> events;
    std::vector<std::pair<double, std::uint64_t>> masses;  // merged now and then, and in finish()
    std::uint64_t total = 0;
    std::size_t merged = 0;  // size of masses after the last merge
  };
  double quantum_;
  std::vector<Acc> acc_;
};
/// Convenience: build the series of a list of events.
std::vector<Series> build_series(std::span<const Event> events, double mass_quantum = 0.0);

/// F(m): pooled counts in bins equidistant in log m, divided by the bin width and the
/// total number of pieces, so sum F * width = 1 and a power law m^-tau has slope -tau.
/// Bin rule: a fixed number of bins per decade; the first bin starts at the smallest
/// mass, edges are m_min * 10^(i / bins_per_decade), and the last bin holds the
/// largest mass. With a mass quantum, bins holding no multiple of it have width 0 and
/// F = NaN (they are left out of fits).
struct LogHistogram {
  std::vector<double> lo, hi;      ///< bin edges
  std::vector<double> centre;      ///< geometric centre sqrt(lo * hi)
  std::vector<double> width;       ///< bin width (effective width with a mass quantum)
  std::vector<std::uint64_t> count;
  std::vector<double> F;           ///< count / width / total
  std::uint64_t total = 0;
  double m_min = kNaN, m_max = kNaN;
};
LogHistogram log_histogram(const PooledMasses& masses, double bins_per_decade, double mass_quantum = 0.0);
LogHistogram log_histogram(std::span<const double> masses, double bins_per_decade, double mass_quantum = 0.0);

// ---------------------------------------------------------------------------------
// Fits

/// Straight line y = intercept + slope x by least squares.
struct LineFit {
  std::size_t n = 0;
  double slope = kNaN, slope_se = kNaN;
  double intercept = kNaN, intercept_se = kNaN;
  double chi2 = kNaN;              ///< residual sum of squares (weighted: sum of squared residuals / sigma^2)
  double x_lo = kNaN, x_hi = kNaN; ///< range of the x values used
  bool ok() const { return n >= 2 && std::isfinite(slope); }
};
/// Points with a non-finite x or y are skipped.
/// Ordinary least squares. slope_se = sqrt(RSS / (n - 2) / Sxx) (NaN for n = 2).
LineFit fit_line(std::span<const double> x, std::span<const double> y);
/// Weighted least squares with known errors sigma_y (weights 1 / sigma^2); the
/// standard errors are the ones that follow from sigma_y (not rescaled by chi2).
/// Points with a non-finite or non-positive sigma are skipped.
LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> sigma_y);

/// Maximum of y(x) from a parabola through the largest finite y and up to half_window
/// neighbours on each side (clipped at the ends; least squares when more than three
/// points). When the parabola is not concave or its vertex lies outside the window,
/// x_max is the x of the largest y and vertex_inside is false. half_window < 1 counts as 1.
struct ParabolaMax {
  double x_max = kNaN;
  double y_max = kNaN;
  std::size_t i_max = 0;           ///< index of the largest y
  std::size_t lo = 0, hi = 0;      ///< window [lo, hi] of indices used
  bool vertex_inside = false;
  bool ok() const { return std::isfinite(x_max); }
};
ParabolaMax parabola_max(std::span<const double> x, std::span<const double> y, int half_window = 2);

// ---------------------------------------------------------------------------------
// Bootstrap over events

/// Mean and standard deviation over bootstrap replicates of each component of a
/// statistic; replicates where a component is NaN are left out of that component.
struct BootstrapResult {
  std::vector<double> mean, sd;
  std::vector<std::size_t> valid;
  std::size_t replicates = 0;
};
/// Replicate r resamples, at every grid point, as many events as it has, with
/// replacement, and evaluates stat on the resampled points. Random stream:
/// Rng(seed, Stream(200), r), stream id 200 = bootstrap (reserved here; see
/// base/random.hpp for the other streams). Deterministic for a given seed.
BootstrapResult bootstrap(std::span<const GridPoint> points,
                          const std::function<std::vector<double>(std::span<const GridPoint>)>& stat,
                          std::size_t replicates, std::uint64_t seed);

// ---------------------------------------------------------------------------------
// The transition point and the exponents (STUDY.md section 4)

/// Which maximum defines the eta_c used by the beta and gamma fits.
enum class CriticalFrom {
  eps_R,      ///< maximum of < eps_R >(eta) (STUDY.md default); falls back to M2M1 when no event has an energy
  M2M1,  ///< maximum of < M_2 / M_1 >(eta) (percolation has no energies)
};

/// Every window and setting of the analysis, one set for every study.
struct AnalysisParams {
  /// F(m) bins per decade of mass (dimensionless). 5 keeps about ten bins across the
  /// two to three decades between the cut-offs of the reference discs.
  double bins_per_decade = 5.0;
  /// Parabola through the largest value and this many grid points on each side (points).
  int parabola_half_window = 2;
  /// Bootstrap replicates and seed of the resampling.
  std::size_t bootstrap_replicates = 200;
  std::uint64_t bootstrap_seed = 1;
  CriticalFrom critical_from = CriticalFrom::eps_R;
  /// beta window: grid points with eta < eta_c and relative distance
  /// t = (eta_c - eta) / eta_c in [beta_t_min, beta_t_max] (dimensionless). The lower
  /// cut leaves out the points rounded by the finite size, the upper one the far side
  /// where M_max / M_tot saturates at 1.
  double beta_t_min = 0.04;
  double beta_t_max = 0.40;
  /// gamma window: grid points with eta > eta_c and t = (eta - eta_c) / eta_c in
  /// [gamma_t_min, gamma_t_max] (dimensionless): near eta_c only.
  double gamma_t_min = 0.04;
  double gamma_t_max = 0.40;
  /// tau window (STUDY.md section 4, revision 2), set from the distribution itself: bins
  /// of F(m; eta_c) whose centre lies in [tau_lo_units u, tau_hi_cutoff m_xi].
  /// - u is the mean mass of one polygon (Series::unit_mass): single polygons reach
  ///   about 2 u, so the lower edge lies above the single-polygon peak.
  /// - m_xi = < M_3 / M_2 > over the events of that grid point (moments without the
  ///   largest piece of each body) is the finite-size cut-off mass: for
  ///   n(m) ~ m^-tau f(m / m_xi), M_3 / M_2 is proportional to m_xi. The fraction keeps
  ///   the upper edge below the bump that precedes the cut-off.
  /// On bond percolation at p_c (L = 256, tests/analysis/test_percolation.cpp) the local
  /// slope falls from 2.03 at [4, 200] sites to 1.91 at [4, 6400]; m_xi is about 5400
  /// sites there, and the default edges give [4, 540].
  double tau_lo_units = 4.0;
  double tau_hi_cutoff = 0.1;
  /// The edges tried for the table of tau against its window (same units).
  std::vector<double> tau_lo_scan{2.0, 4.0, 8.0};
  std::vector<double> tau_hi_scan{0.05, 0.1, 0.2};
  /// Moment scatter (STUDY.md section 4, revision 2): the events whose M_2 / M_1 is at
  /// least scatter_fraction times the largest M_2 / M_1 of the series (dimensionless):
  /// the near-critical events, for which the moment relations hold.
  double scatter_fraction = 0.1;
  /// The fractions tried for the table of the slopes against the threshold.
  std::vector<double> scatter_scan{0.02, 0.05, 0.1, 0.2, 0.3, 0.5};
  /// A fit with fewer points than this is not made (its slope is NaN).
  std::size_t min_fit_points = 3;
  /// A beta or gamma fit with fewer grid points than this is not made: a straight line (two
  /// parameters) through 3 grid points has one degree of freedom, too few to tell a power law.
  std::size_t min_exponent_points = 4;
};

/// A fit of an exponent: its window (in the unit stated by the field), the points and
/// the line, the exponent with its standard error from the fit, and the bootstrap
/// mean and standard deviation (which include the uncertainty of eta_c).
struct ExponentFit {
  double window_lo = kNaN, window_hi = kNaN;  ///< beta, gamma: relative distance t; tau: mass; scatter: M_2 / M_1
  std::vector<double> x, y;                   ///< the fitted points (logs)
  LineFit line;
  double value = kNaN, se = kNaN;
  double boot_mean = kNaN, boot_sd = kNaN;
  std::size_t min_points = 2;                 ///< the points this fit needed (fewer: not made)
  std::size_t n() const { return line.n; }
  bool ok() const { return std::isfinite(value); }
};

struct CriticalPoint {
  ParabolaMax fit;
  double value = kNaN;             ///< x_max of the parabola
  double boot_mean = kNaN, boot_sd = kNaN;
};

/// tau with one choice of window edges.
struct TauWindow {
  double lo_units = kNaN, hi_cutoff = kNaN;   ///< the edges, in polygon masses and in cut-off masses m_xi
  ExponentFit fit;
};

/// The moment-scatter slopes with one threshold.
struct ScatterThreshold {
  double fraction = kNaN;                     ///< of the largest M_2 / M_1 of the series
  double threshold = kNaN;                    ///< M_2 / M_1 (mass unit)
  ExponentFit fit3, fit5;
};

struct MomentScatter {
  int k = 0;
  ExponentFit fit;                 ///< value = mu_k / mu_2
  double prediction = kNaN;        ///< (1 + k - tau) / (3 - tau) with the fitted tau
  double prediction_se = kNaN;     ///< from the error of tau
};

struct SeriesAnalysis {
  double R = 0.0;
  std::vector<PointSummary> points;
  CriticalPoint eta_c_eps;         ///< maximum of < eps_R >
  CriticalPoint eta_c_M2M1;        ///< maximum of < M_2 / M_1 >
  CriticalFrom eta_c_source = CriticalFrom::eps_R;  ///< the one used by the fits
  double eta_c = kNaN;
  ExponentFit beta, gamma, tau;
  std::size_t tau_point = 0;       ///< index of the grid point nearest eta_c, where F is taken
  LogHistogram F_c;                ///< F(m) at that point
  MomentScatter scatter3, scatter5;
  double max_M2M1 = kNaN;     ///< largest M_2 / M_1 of any event of the series
  double scatter_threshold = kNaN; ///< scatter_fraction * max_M2M1
  double tau_cutoff_mass = kNaN;   ///< m_xi = < M_3 / M_2 > at the grid point of F_c
  std::vector<TauWindow> tau_scan;         ///< tau for every pair of tau_lo_scan x tau_hi_scan
  std::vector<ScatterThreshold> scatter_scan;  ///< the slopes for every scatter_scan fraction
};

/// eta_c from a summary column (by default < eps_R > or < M_2 / M_1 >).
ParabolaMax critical_point(std::span<const PointSummary> s, CriticalFrom from, int half_window);
/// beta: slope of log <M_max / M_tot> against log(eta_c - eta), eta < eta_c in the window.
ExponentFit fit_beta(std::span<const PointSummary> s, double eta_c, const AnalysisParams& p);
/// gamma: minus the slope of log <M_2 / M_1> against log(eta - eta_c), eta > eta_c in the window.
ExponentFit fit_gamma(std::span<const PointSummary> s, double eta_c, const AnalysisParams& p);
/// tau: minus the slope of log F against log m over the bins whose centre lies in
/// [m_lo, m_hi] (empty bins are left out).
ExponentFit fit_tau(const LogHistogram& F, double m_lo, double m_hi, const AnalysisParams& p);
/// mu_k / mu_2: slope of log(M_k / M_1) against log(M_2 / M_1) over the events of all
/// points with M_2 / M_1 >= threshold.
ExponentFit fit_moment_scatter(std::span<const GridPoint> points, int k, double threshold, const AnalysisParams& p);

/// The whole analysis of one series.
SeriesAnalysis analyse(const Series& s, const AnalysisParams& p = {});

}  // namespace fragsim::analysis
