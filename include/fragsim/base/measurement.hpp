#pragma once
// What counts as a measurement: the one rule by which the analysis (data/analysis.json),
// the report (index.html) and the command line's summary decide that an estimate is
// shown as a value, or as "not measured" with the reason (docs/STUDY.md section 6).
//
// An estimate is not a measurement when
//   - it rests on a quantity that is not measured (beta and gamma are taken relative to
//     eta_c; a scaling relation derives from two exponents),
//   - its fit window is inverted (lower edge above the upper one) or empty,
//   - its fit has fewer points than it needs (Estimate::min_points, 3 by default),
//   - no estimate could be made (the value is not finite),
//   - it is a maximum found at the first or last grid point (not bracketed),
//   - it lies outside the physical range of its quantity (Quantity), or
//   - its error is not smaller than its magnitude (the value is consistent with zero).
// An error that vanishes to round-off (at most 1e-9 of the value: a bootstrap over grid points of
// one event each) is no error: the value is written and shown without one.
// analysis.json writes such a quantity as {"value": null, "error": null, "reason": "..."}
// (measurement_json); readers take it, and older files without a reason, through
// read_measurement, which applies the same rule again.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace fragsim {

/// What an estimate estimates; it sets the physical range.
enum class Quantity {
  eta_c,         ///< the transition point eta_c or a threshold eta_0 (dimensionless): > 0
  exponent,      ///< beta, gamma, sigma (dimensionless): > 0
  tau,           ///< the exponent of F(m) ~ m^-tau (dimensionless): 1 < tau < 3
  moment_ratio,  ///< mu_k / mu_2, the slope of a moment scatter (dimensionless): > 0
  any_sign,      ///< alpha, the power laws of the <M_2/M_1> peak in R: any finite value
};

/// One estimate and what the rule needs to know of it.
struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();  ///< NaN: none known (then not judged)
  long points = -1;             ///< points of its fit (grid points, bins, radii, events); -1: not a fit
  long min_points = 3;          ///< the fewest points the fit needs
  std::optional<std::pair<double, double>> window;  ///< the fit window [lo, hi], when it has one
  std::string window_unit;      ///< the window's unit in the reason ("g"); empty when dimensionless
  bool at_grid_edge = false;    ///< a maximum taken at the first or last grid point
  std::string upstream;         ///< non-empty: the quantity it rests on is not measured, said so here
                                ///< ("taken relative to eta_c, which is not measured: ...")
};

/// Empty when `e` is a measurement of `q`; otherwise why it is not, as a phrase in plain
/// text ("its error 0.36 is not smaller than the magnitude of its value 0.09, so ..."). `name`
/// names the quantity in the phrase ("tau", "eta_c").
std::optional<std::string> not_measured_reason(Quantity q, const std::string& name, const Estimate& e);

/// The physical range of `q` as text, e.g. "1 < tau < 3"; empty for Quantity::any_sign.
std::string physical_range_text(Quantity q, const std::string& name);

/// An estimate as analysis.json writes it: {"value", "error"} when it is a measurement, else
/// {"value": null, "error": null, "reason"}; the members of `extra` (the window, n, ...) are
/// kept either way.
nlohmann::json measurement_json(Quantity q, const std::string& name, const Estimate& e,
                                nlohmann::json extra = nlohmann::json::object());

/// What a reader shows of a member of analysis.json.
struct Reading {
  bool measured = false;
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();  ///< NaN: none given
  std::string reason;  ///< why it is not measured (empty when measured)
};

/// Reads an estimate of analysis.json: an object {"value", "error", "reason", "n", "window",
/// "at_grid_edge"} (value and error under the names given), a [value, error] pair or a bare
/// number. A "reason" makes it not measured; so does null or absence (reason `missing`);
/// everything else goes through not_measured_reason again, so that files written before the
/// rule existed are shown by the same rule.
Reading read_measurement(const nlohmann::json* j, Quantity q, const std::string& name,
                         const std::string& missing = "no estimate could be made",
                         const char* value_key = "value", const char* error_key = "error");

}  // namespace fragsim
