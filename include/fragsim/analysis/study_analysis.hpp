#pragma once
// The analysis of a study as a type: what `fragsim analyze` computes from a store and hands
// to the report, the command line's summary and Python. analysis.json is written from it and
// read back into it through one table of fields per record (src/analysis/study_analysis.cpp),
// so that a typed quantity is one member and one row of its table, and every consumer of a
// member is found by the compiler.
//
// Every member the analysis writes is typed. An estimate (a measurement or a "not measured"
// with its reason: fragsim/base/measurement.hpp) is kept in the form analysis.json gives it,
// an EstimateJson, and read with read_measurement; the echoed inputs ([material], [lattice]
// and the analysis windows, whose keys name their units) are kept as the objects they are.
// `rest` holds only what another producer adds (`fragsim percolation`'s reference members)
// or what an older file has that this version does not write.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fragsim {

/// A count of analysis.json: absent in a file of an older version (then not shown).
using Count = std::optional<std::int64_t>;

/// A member that a file of an older version lacks, or that a row has only in some cases: left
/// out of analysis.json when empty (a std::optional member is written as null instead).
template <class T>
struct Absent : std::optional<T> {
  using std::optional<T>::optional;
  using std::optional<T>::operator=;
};

/// The damage threshold at one R (analysis.json "threshold", one row per radius searched).
struct ThresholdRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;            ///< (unit: cm)
  double E_d = kNaN;          ///< mean of the bisections' thresholds (unit: erg)
  double E_d_error = kNaN;    ///< its standard error (unit: erg); NaN with one search
  double N_c = kNaN;          ///< beams of the intact pair (unit: -)
  double eta_0 = kNaN;        ///< (E_d / E_b)^(1/2) (unit: -)
  double eta_0_error = kNaN;  ///< (unit: -)
  Count n;                    ///< threshold searches
};

/// An estimate as analysis.json writes it ({"value", "error"} or {"value": null, "reason"},
/// with the members of its fit); null when absent.
using EstimateJson = nlohmann::json;

/// An input echoed as an object whose keys name their units ([material], [lattice], the
/// analysis windows): written and read as it is, shown as a table of its keys.
using SectionJson = nlohmann::json;

/// The transition at one R (analysis.json "eta_c_by_R").
struct RadiusRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;                 ///< (unit: cm)
  EstimateJson eta_c_epsR;         ///< eta_c from the maximum of <eps_R> (unit: -)
  EstimateJson eta_c_M2M1;         ///< eta_c from the maximum of <M_2/M_1> (unit: -)
  double epsR_max = kNaN;          ///< the largest <eps_R> (unit: -)
  double M2M1_peak_height = kNaN;  ///< the largest <M_2/M_1> (unit: g)
  double M2M1_peak_width = kNaN;   ///< its full width at half maximum in eta (unit: -)
  EstimateJson tau;                ///< the exponent of F(m) at the grid point nearest eta_c (unit: -)
  double tau_eta = kNaN;           ///< that grid point (unit: -)
  EstimateJson order_at_eta_c;     ///< <M_max/M_tot> there (unit: -)
  double unit_mass = kNaN;         ///< the mean polygon mass (unit: g)
  double tau_cutoff_mass = kNaN;   ///< m_xi = <M_3/M_2> there (unit: g)
  double scatter_threshold = kNaN; ///< the M_2/M_1 above which events enter the moment scatter (unit: g)
};

/// The run checks of one grid point (analysis.json "grid_points", data/grid_points.csv).
struct GridPointRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;              ///< (unit: cm)
  Count eta_index;              ///< the point's index on the eta axis of its R
  double eta = kNaN;            ///< (unit: -)
  Count events;                 ///< events stored at the point
  Count capped;                 ///< of which the time cap ended
  double max_rel_error = kNaN;  ///< the largest ledger error of its events, fraction of E_0 (unit: -)
};

/// The length of the runs at one R (analysis.json "run_length").
struct RunLengthRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;                      ///< (unit: cm)
  Count events;                         ///< grid events at R
  Count capped;                         ///< of which the time cap ended
  double median_wave_crossings = kNaN;  ///< t_sim c / 2R (unit: -)
  double median_steps = kNaN;           ///< (unit: -)
};

/// The <M_2/M_1> peak against R (analysis.json "M2M1_peak_scaling"): each the slope of a log-log
/// line fit across the radii, an estimate with its fit ("slope", "intercept", their errors, "n").
struct PeakScaling {
  EstimateJson height;  ///< "log_height_vs_log_R" (unit: -)
  EstimateJson width;   ///< "log_width_vs_log_R" (unit: -)
};

/// eta_c(R) of one estimator fitted a + b x across the radii, judged as eta_c(R -> inf) = a:
/// estimates with their line fit.
struct Extrapolation {
  EstimateJson inv_R;    ///< "1/R": x = 1/R (unit: -)
  EstimateJson inv_R34;  ///< "R^-3/4": x = R^(-3/4) (unit: -)
};

/// analysis.json "eta_c_extrapolation": an estimator is left out when one of its radii has a
/// measured eta_c without an error to weigh it by; both are left out below two radii.
struct EtaCExtrapolation {
  Absent<Extrapolation> epsR;  ///< from the maxima of <eps_R>
  Absent<Extrapolation> M2M1;  ///< from the maxima of <M_2/M_1>
};

/// The moment-scatter slopes at the largest R (analysis.json "moments"): each an estimate with its
/// fit ("slope", "intercept", "threshold", "n") and the gap-scaling "prediction" from tau.
struct Moments {
  EstimateJson mu3;  ///< "3": mu_3/mu_2 (unit: -)
  EstimateJson mu5;  ///< "5": mu_5/mu_2 (unit: -)
};

/// The moment-scatter slopes for one threshold (analysis.json "moment_thresholds").
struct MomentThresholdRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double fraction = kNaN;   ///< of the largest M_2/M_1 of the series (unit: -)
  double threshold = kNaN;  ///< the M_2/M_1 above which events enter (unit: g)
  EstimateJson mu3_mu2;     ///< with the fit's standard error (unit: -)
  EstimateJson mu5_mu2;     ///< (unit: -)
  Count n;                  ///< events fitted
};

/// One relation of the scaling table (analysis.json "scaling"): the exponents derived from a pair.
struct ScalingRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string from;        ///< the pair, "tau, beta"
  std::string derived;     ///< the exponent of the pair's relation that is derived
  EstimateJson sigma, tau, beta, gamma, alpha;  ///< (unit: -)
  double deviation = kNaN; ///< derived against measured, in standard errors; NaN unless both are measured (unit: -)
};

/// The members of a variant's row measured at its largest R (absent while it has no events).
struct VariantAtLargestR {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;                 ///< (unit: cm)
  EstimateJson eta_0;              ///< the damage threshold (unit: -)
  EstimateJson eta_c_epsR;         ///< (unit: -)
  EstimateJson eta_c_M2M1;         ///< (unit: -)
  double epsR_max = kNaN;          ///< (unit: -)
  EstimateJson order_at_eta_c;     ///< <M_max/M_tot> at the grid point nearest eta_c, with its "eta" (unit: -)
  EstimateJson order_at_1_5;       ///< "order_at_1.5": <M_max/M_tot> at the grid point nearest 1.5 (unit: -)
  EstimateJson tau;                ///< (unit: -)
  EstimateJson jet_fraction_at_1;  ///< <jet K / E_0> at the grid point nearest 1 (unit: -)
  double bending_share = kNaN;     ///< of the breaks, bending-dominated (unit: -)
  double compression_share = kNaN; ///< of the breaks, under compression (unit: -)
  Count capped;                    ///< capped events at that R
};

/// One variant of [study.vary] (analysis.json "variants"; the base configuration first).
struct VariantRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Count index;
  std::string name;
  Count events;                                 ///< its grid events
  double E_s = kNaN;                            ///< its calibrated E_s (unit: erg)
  std::optional<VariantAtLargestR> at_largest_R;  ///< its members written into the row itself
};

/// The largest (rank 0) or second-largest (rank 1) fragment at one grid point (analysis.json
/// "largest_fragments"): means with their standard errors.
struct LargestFragmentRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Count variant;
  double R = kNaN;  ///< (unit: cm)
  Count eta_index;
  double eta = kNaN;           ///< (unit: -)
  Count rank;
  Count events;
  EstimateJson mass_fraction;  ///< m / M_tot (unit: -)
  EstimateJson speed;          ///< in the centre-of-mass frame (unit: cm/s)
  EstimateJson spin;           ///< |spin| (unit: rad/s)
  Count spin_events;           ///< events with a spin
  Count spin_missing;          ///< events stored before the spin was kept
  EstimateJson angle_deg;      ///< direction of motion from the collision axis (unit: deg)
};

/// A point that a round of the refinement added (analysis.json "refinement", "planned", "points").
struct RefinePointRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Count eta_index;
  double eta = kNaN;  ///< (unit: -)
  Count n_events;     ///< planned
  Count events_stored;
};

/// One round of the refinement at one variant and R.
struct RefineRoundRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Count variant;
  std::string variant_name;
  double R = kNaN;  ///< (unit: cm)
  Count round;
  EstimateJson eta_c_epsR;     ///< the estimate the round started from (unit: -)
  EstimateJson eta_c_M2M1;     ///< (unit: -)
  std::vector<double> window;  ///< [lo, hi] (unit: -)
  std::vector<RefinePointRow> points;
  std::vector<double> present;  ///< eta of the window already in the grid (unit: -)
  std::string reason;           ///< the estimates and the window in words
};

/// [study.refine] and the rounds planned so far (analysis.json "refinement").
struct Refinement {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double spacing = kNaN;     ///< (unit: -)
  double half_width = kNaN;  ///< (unit: -)
  Count n_events;            ///< per added point
  Count rounds;
  Count max_points;          ///< per round
  std::vector<RefineRoundRow> planned;
};

/// The exact values of a collapse of 2D percolation (the twin's collapse only).
struct CollapseExact {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double inv_nu = kNaN, gamma_over_nu = kNaN, x_c = kNaN;  ///< (unit: -)
};

/// A data collapse of <M_2/M_1>(eta, R) at the parameters that minimise its quality S.
struct Collapse {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double quality_S = kNaN;     ///< Houdayer-Hartmann S (unit: -)
  Count points;
  std::string rule;            ///< how S and the errors are taken, in words
  EstimateJson eta_c;          ///< (unit: -)
  EstimateJson gamma_over_nu;  ///< (unit: -)
  EstimateJson inv_nu;         ///< (unit: -)
  std::string reason;          ///< why it is not measured; empty when it is
  Absent<CollapseExact> exact;
};

/// tau for one choice of the window's edges, at one pooled width.
struct TauScanRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double lo_units = kNaN;   ///< lower edge in mean polygon masses (unit: -)
  double hi_cutoff = kNaN;  ///< upper edge in units of the cut-off mass (unit: -)
  EstimateJson tau;         ///< (unit: -)
};

/// tau from F(m) pooled over the points within half_width of eta_c.
struct PooledTauRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double half_width = kNaN;   ///< (unit: -)
  Count points;
  Count events;
  double cutoff_mass = kNaN;  ///< (unit: g)
  EstimateJson tau;           ///< (unit: -)
  std::vector<TauScanRow> window_scan;
};

/// An exponent fitted with eta_c moved by minus its error, at eta_c and moved by plus its error.
struct AtShiftedEtaC {
  EstimateJson eta_c_minus, eta_c, eta_c_plus;  ///< (unit: -)
};

/// Near eta_c at one R (analysis.json "critical", "by_R").
struct CriticalRadiusRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;            ///< (unit: cm)
  EstimateJson eta_c;         ///< (unit: -)
  std::vector<PooledTauRow> tau_pooled;
  double eta_c_shift = kNaN;  ///< the shift of the sensitivity fits; NaN when eta_c is not measured (unit: -)
  AtShiftedEtaC beta, gamma;
};

/// The six quantities measured on a percolation twin, as estimates (measured, or their bias).
struct TwinEstimates {
  EstimateJson x_c, tau, beta, gamma, mu3_mu2, mu5_mu2;  ///< (unit: -)
};

/// Their exact values on the infinite lattice.
struct TwinExact {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double x_c = kNaN, tau = kNaN, beta = kNaN, gamma = kNaN, mu3_mu2 = kNaN, mu5_mu2 = kNaN;  ///< (unit: -)
};

/// One round of a twin's own refinement.
struct TwinRoundRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Count round;
  double x_c = kNaN, x_c_error = kNaN;  ///< (unit: -)
  std::vector<double> window;           ///< [lo, hi] (unit: -)
  std::vector<double> added;            ///< x of the added points (unit: -)
};

/// What a twin measured (the members of its row).
struct TwinMeasured {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Count L;                          ///< lattice side
  Count sites;                      ///< L^2
  double polygons_per_disc = kNaN;  ///< (unit: -)
  Count points;                     ///< its grid points
  std::vector<TwinRoundRow> rounds;
  EstimateJson x_c, tau, beta, gamma, mu3_mu2, mu5_mu2;  ///< measured (unit: -)
  TwinEstimates bias;               ///< measured - exact
  TwinExact exact;
};

/// The percolation twin of one R: measured, or the reason it has none.
struct TwinRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double R = kNaN;  ///< (unit: cm)
  Absent<std::string> reason;           ///< why there is no twin
  std::optional<TwinMeasured> measured; ///< its members written into the row itself
};

/// The critical point across sizes (analysis.json "critical").
struct Critical {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double spacing = kNaN;  ///< the spacing of the points near the transition (unit: -)
  Collapse collapse;
  EstimateJson eta_c_inf;  ///< eta_c(R -> inf), extrapolated with the collapse's 1/nu (unit: -)
  std::vector<CriticalRadiusRow> by_R;
  std::vector<TwinRow> twin;
  std::optional<Collapse> twin_collapse;  ///< null below two twins
};

/// The analysis of a study's store.
struct StudyAnalysis {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // What was analysed.
  std::string study;          ///< study.name
  std::string code_version;   ///< of the analysis
  std::string configuration;  ///< the study's canonical TOML
  Count events;               ///< every event of the store (calibration and grid)
  Count grid_events;          ///< those of the base configuration's grid
  double cpu_seconds = kNaN;  ///< the CPU time of every stored event (unit: s)
  std::vector<double> radii;  ///< (unit: cm)
  SectionJson material;       ///< the base configuration's [material]
  SectionJson lattice;        ///< and its [lattice]
  SectionJson windows;        ///< the analysis parameters, each key naming its unit
  // The energy scale.
  double E_s_calibration = kNaN;             ///< energy per broken beam of the calibration (unit: erg)
  double calibration_eta = kNaN;             ///< (unit: -)
  double calibration_R = kNaN;               ///< the radius of the calibration (unit: cm)
  double E_s_pooled = kNaN;                  ///< mean energy per break of all grid events (unit: erg)
  double E_s_pooled_relative_change = kNaN;  ///< (pooled - calibration) / calibration (unit: -)
  double E_s = kNaN;                         ///< the study's E_s: the calibration's (unit: erg)
  double E_b = kNaN;                         ///< E_s <N_c> at the largest R, the energy that breaks every beam (unit: erg)
  std::vector<double> v0_range;              ///< [lowest, highest] v0 of the grid events (unit: cm/s)
  std::vector<ThresholdRow> threshold;       ///< the damage threshold, per R searched
  std::vector<RadiusRow> eta_c_by_R;         ///< the transition, per R
  // The critical point and the exponents at the largest R (beta and gamma relative to eta_c,
  // tau at the grid point nearest it: none is measured when that eta_c is not).
  EstimateJson eta_c_epsR;         ///< eta_c from the maximum of <eps_R> (unit: -)
  EstimateJson eta_c_M2M1;         ///< eta_c from the maximum of <M_2/M_1> (unit: -)
  std::string eta_c_used;          ///< the key of the one the exponents rest on ("eta_c_epsR" or "eta_c_M2M1")
  EstimateJson beta;               ///< <M_max/M_tot> ~ (eta_c - eta)^beta below eta_c, with its fit (unit: -)
  EstimateJson gamma;              ///< <M_2/M_1> ~ |eta - eta_c|^-gamma above eta_c, with its fit (unit: -)
  EstimateJson tau;                ///< F(m) ~ m^-tau at the grid point tau_eta, with its fit (unit: -)
  double tau_eta = kNaN;           ///< the grid point nearest eta_c (unit: -)
  double tau_cutoff_mass = kNaN;   ///< m_xi = <M_3/M_2> there (unit: g)
  double unit_mass = kNaN;         ///< the mean polygon mass at the largest R (unit: g)
  std::vector<EstimateJson> tau_windows;  ///< tau for every choice of its window's edges, each with them
  std::optional<Moments> moments;
  std::vector<MomentThresholdRow> moment_thresholds;
  std::vector<ScalingRow> scaling;
  // Finite size and the critical point across sizes.
  EtaCExtrapolation eta_c_extrapolation;
  std::optional<PeakScaling> M2M1_peak_scaling;  ///< null below two radii
  Absent<Critical> critical;
  // The variants, the largest fragments and the refinement.
  std::vector<VariantRow> variants;
  Absent<std::vector<LargestFragmentRow>> largest_fragments;
  Absent<Count> largest_fragments_events_without_spin;  ///< events stored before the spin was kept
  Absent<std::optional<Refinement>> refinement;         ///< null without [study.refine]
  // The run checks: capped events stay in every average, these counts flag them.
  std::vector<GridPointRow> grid_points;
  std::vector<RunLengthRow> run_length;
  Count capped_events;              ///< capped grid events
  Count capped_calibration_events;  ///< capped calibration events
  /// The members that no table of this version names (another producer's, an older file's), as
  /// analysis.json holds them; none of the typed members' keys.
  nlohmann::json rest = nlohmann::json::object();
};

/// analysis.json's content: the typed members by their tables, then `rest`.
nlohmann::json analysis_json(const StudyAnalysis& a);

/// The inverse: the typed members read by the same tables (an absent or null number is NaN,
/// an absent count is empty; the members of a nested record that its table does not name are
/// dropped), the other top-level members left in `rest`. Throws std::runtime_error
/// naming the key when a typed member has the wrong JSON type.
StudyAnalysis study_analysis_from_json(const nlohmann::json& j);

}  // namespace fragsim
