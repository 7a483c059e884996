#pragma once
// The analysis of a study as a type: what `fragsim analyze` computes from a store and hands
// to the report, the command line's summary and Python. analysis.json is written from it and
// read back into it through one table of fields per record (src/analysis/study_analysis.cpp),
// so that a typed quantity is one member and one row of its table, and every consumer of a
// member is found by the compiler.
//
// Typed so far: what was analysed, the energy scale, the damage threshold per R, the
// transition per R, eta_c and the exponents at the largest R, and the run checks (grid
// points, run lengths, capped events). An estimate
// (a measurement or a "not measured" with its reason: fragsim/base/measurement.hpp) is kept
// in the form analysis.json gives it, an EstimateJson, and read with read_measurement. The
// moments, the scaling relations, tau's windows, "critical", the finite-size fits, the
// variants and the refinement are still JSON, in `rest`, written as before; they move into
// the type member by member.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fragsim {

/// A count of analysis.json: absent in a file of an older version (then not shown).
using Count = std::optional<std::int64_t>;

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
  // The energy scale.
  double E_s_calibration = kNaN;             ///< energy per broken beam of the calibration (unit: erg)
  double calibration_eta = kNaN;             ///< (unit: -)
  double calibration_R = kNaN;               ///< the radius of the calibration (unit: cm)
  double E_s_pooled = kNaN;                  ///< mean energy per break of all grid events (unit: erg)
  double E_s_pooled_relative_change = kNaN;  ///< (pooled - calibration) / calibration (unit: -)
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
  // The run checks: capped events stay in every average, these counts flag them.
  std::vector<GridPointRow> grid_points;
  std::vector<RunLengthRow> run_length;
  Count capped_events;              ///< capped grid events
  Count capped_calibration_events;  ///< capped calibration events
  /// The members not typed yet (the fits, "critical", "variants", "refinement", ...), as
  /// analysis.json holds them; none of the typed members' keys.
  nlohmann::json rest = nlohmann::json::object();
};

/// analysis.json's content: the typed members by their tables, then `rest`.
nlohmann::json analysis_json(const StudyAnalysis& a);

/// The inverse: the typed members read by the same tables (an absent or null number is NaN,
/// an absent count is empty), the other members left in `rest`. Throws std::runtime_error
/// naming the key when a typed member has the wrong JSON type.
StudyAnalysis study_analysis_from_json(const nlohmann::json& j);

}  // namespace fragsim
