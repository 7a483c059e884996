// The rule of what counts as a measurement (include/fragsim/base/measurement.hpp).
#include "fragsim/base/measurement.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <limits>

namespace fragsim {

namespace {

using nlohmann::json;

/// Three significant digits, as the reasons quote numbers.
std::string g3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::string with_unit(double v, const std::string& unit) { return unit.empty() ? g3(v) : g3(v) + " " + unit; }

/// True when v lies at or below lo, the bound included to round-off (a tau fit through bins of one
/// fragment each gives 1 + 2e-16, which is tau = 1).
bool at_or_below(double v, double lo) { return v <= lo + 1e-9 * std::max(1.0, std::fabs(lo)); }
bool at_or_above(double v, double hi) { return v >= hi - 1e-9 * std::max(1.0, std::fabs(hi)); }

/// Why v is outside the physical range of q; empty when inside.
std::string out_of_range(Quantity q, const std::string& name, double v) {
  const std::string is = name + " = " + g3(v);
  switch (q) {
    case Quantity::eta_c:
    case Quantity::exponent:
    case Quantity::moment_ratio:
      return at_or_below(v, 0.0) ? is + " is not positive: " + physical_range_text(q, name) : "";
    case Quantity::tau:
      if (at_or_below(v, 1.0))
        return is + " is outside " + physical_range_text(q, name) +
               ": at tau <= 1 the number of fragments of a power law diverges at large masses";
      if (at_or_above(v, 3.0))
        return is + " is outside " + physical_range_text(q, name) +
               ": at tau >= 3 the mean fragment size M_2/M_1 would not diverge at eta_c";
      return "";
    case Quantity::any_sign:
      return "";
  }
  return "";
}

/// An error that vanishes to round-off (a bootstrap over grid points of one event each resamples the same
/// events every time) is no error: NaN, so that the value is shown alone, never as "v ± 0.000000000000".
double usable_error(double value, double error) {
  if (!std::isfinite(error) || error < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (error <= 1e-9 * std::fabs(value)) return std::numeric_limits<double>::quiet_NaN();
  return error;
}

}  // namespace

std::string physical_range_text(Quantity q, const std::string& name) {
  switch (q) {
    case Quantity::eta_c:
    case Quantity::exponent:
    case Quantity::moment_ratio:
      return name + " > 0";
    case Quantity::tau:
      return "1 < " + name + " < 3";
    case Quantity::any_sign:
      return "";
  }
  return "";
}

std::optional<std::string> not_measured_reason(Quantity q, const std::string& name, const Estimate& e) {
  if (!e.upstream.empty()) return e.upstream;
  if (e.window) {
    const auto [lo, hi] = *e.window;
    if (std::isfinite(lo) && std::isfinite(hi) && lo > hi)
      return "its fit window is inverted: the lower edge " + with_unit(lo, e.window_unit) + " lies above the upper edge " +
             with_unit(hi, e.window_unit);
    if (std::isfinite(lo) && std::isfinite(hi) && lo == hi)
      return "its fit window " + with_unit(lo, e.window_unit) + " ... " + with_unit(hi, e.window_unit) + " is empty";
  }
  if (e.points >= 0 && e.points < e.min_points) {
    if (e.points == 0) return "no point lies in its fit window; a fit needs " + std::to_string(e.min_points);
    return "its fit has " + std::to_string(e.points) + (e.points == 1 ? " point" : " points") + ", fewer than the " +
           std::to_string(e.min_points) + " it needs";
  }
  if (!std::isfinite(e.value)) return "no estimate could be made";
  if (e.at_grid_edge)
    return "the largest value lies at the edge of the grid, so the maximum is not bracketed: extend the grid of eta";
  if (std::string r = out_of_range(q, name, e.value); !r.empty()) return r;
  if (const double err = usable_error(e.value, e.error); std::isfinite(err) && err >= std::fabs(e.value))
    return "its error " + g3(err) + " is not smaller than the magnitude of its value " + g3(e.value) +
           ", so it is consistent with zero";
  return std::nullopt;
}

json measurement_json(Quantity q, const std::string& name, const Estimate& e, json extra) {
  json out = extra.is_object() ? std::move(extra) : json::object();
  if (const auto why = not_measured_reason(q, name, e)) {
    out["value"] = nullptr;
    out["error"] = nullptr;
    out["reason"] = *why;
  } else {
    const double err = usable_error(e.value, e.error);
    out["value"] = e.value;
    out["error"] = std::isfinite(err) ? json(err) : json(nullptr);
  }
  return out;
}

namespace {

double number(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Reading read_measurement(const json* j, Quantity q, const std::string& name, const std::string& missing,
                         const char* value_key, const char* error_key) {
  Reading r;
  if (j == nullptr || j->is_null()) {
    r.reason = missing;
    return r;
  }
  Estimate e;
  if (j->is_number()) {
    e.value = j->get<double>();
  } else if (j->is_array() && !j->empty()) {
    if ((*j)[0].is_number()) e.value = (*j)[0].get<double>();
    if (j->size() > 1 && (*j)[1].is_number()) e.error = (*j)[1].get<double>();
  } else if (j->is_object()) {
    if (const auto it = j->find("reason"); it != j->end() && it->is_string()) {
      r.reason = it->get<std::string>();
      return r;
    }
    e.value = number(*j, value_key);
    e.error = number(*j, error_key);
    const double n = number(*j, "n");
    if (std::isfinite(n)) e.points = static_cast<long>(n);
    if (const auto w = j->find("window"); w != j->end() && w->is_array() && w->size() == 2 && (*w)[0].is_number() &&
                                          (*w)[1].is_number())
      e.window = std::pair{(*w)[0].get<double>(), (*w)[1].get<double>()};
    if (const auto g = j->find("at_grid_edge"); g != j->end() && g->is_boolean()) e.at_grid_edge = g->get<bool>();
  } else {
    r.reason = missing;
    return r;
  }
  if (const auto why = not_measured_reason(q, name, e)) {
    r.reason = !std::isfinite(e.value) && e.points < 0 && !e.window ? missing : *why;
    return r;
  }
  r.measured = true;
  r.value = e.value;
  r.error = usable_error(e.value, e.error);
  return r;
}

}  // namespace fragsim
