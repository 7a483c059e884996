// The refinement plan of one (variant, R, round); see refine.hpp.
#include "study/refine.hpp"

#include "analysis/refine_window.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/stats.hpp"
#include "study/event_adapter.hpp"

namespace fragsim {

namespace {

using nlohmann::json;

json or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double or_nan(const json& j) { return j.is_null() ? kRefineNaN : j.get<double>(); }

/// "0.612 +- 0.031", "0.612 (no error)" or "not found".
std::string estimate_text(double v, double e) {
  if (!std::isfinite(v)) return "not found";
  char b[96];
  if (std::isfinite(e)) {
    std::snprintf(b, sizeof b, "%.4g +- %.2g", v, e);
  } else {
    std::snprintf(b, sizeof b, "%.4g (no error)", v);
  }
  return b;
}

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

std::string refine_meta_key(int variant, double R, int round) {
  std::ostringstream s;
  s.precision(17);
  s << "refine:";
  if (variant != 0) s << "variant=" << variant << ":";
  s << "R=" << R << ":round=" << round;
  return s.str();
}

std::string refine_round_to_json(const RefineRound& r) {
  json pts = json::array();
  for (const RefinePoint& p : r.points) pts.push_back({{"eta_index", p.eta_index}, {"eta", p.eta}, {"n_events", p.n_events}});
  json present = json::array();
  for (double x : r.present) present.push_back(x);
  return json{{"variant", r.variant},
              {"R", r.R},
              {"round", r.round},
              {"eta_c_epsR", or_null(r.eta_c_epsR)},
              {"eta_c_epsR_error", or_null(r.eta_c_epsR_error)},
              {"eta_c_M2M1", or_null(r.eta_c_M2M1)},
              {"eta_c_M2M1_error", or_null(r.eta_c_M2M1_error)},
              {"window_lo", or_null(r.window_lo)},
              {"window_hi", or_null(r.window_hi)},
              {"points", pts},
              {"present", present},
              {"reason", r.reason}}
      .dump();
}

RefineRound refine_round_from_json(const std::string& text) {
  const json j = json::parse(text);
  RefineRound r;
  r.variant = j.at("variant");
  r.R = j.at("R");
  r.round = j.at("round");
  r.eta_c_epsR = or_nan(j.at("eta_c_epsR"));
  r.eta_c_epsR_error = or_nan(j.at("eta_c_epsR_error"));
  r.eta_c_M2M1 = or_nan(j.at("eta_c_M2M1"));
  r.eta_c_M2M1_error = or_nan(j.at("eta_c_M2M1_error"));
  r.window_lo = or_nan(j.at("window_lo"));
  r.window_hi = or_nan(j.at("window_hi"));
  for (const json& p : j.at("points")) r.points.push_back({p.at("eta_index"), p.at("eta"), p.at("n_events")});
  for (const json& x : j.at("present")) r.present.push_back(x);
  r.reason = j.at("reason");
  return r;
}

double refine_eta(int k, double spacing) { return analysis::lattice_value(k, spacing); }

int refine_index(int k) { return kRefineIndexBase + k; }

RefineRound plan_refinement(const StudyDef& def, int variant, double R, int round, std::span<const EventRecord> events,
                            double E_s, const std::vector<double>& grid_eta) {
  const RefineDef& rd = def.refine.value();
  RefineRound out;
  out.variant = variant;
  out.R = R;
  out.round = round;

  // The study's estimators, as `fragsim analyze` computes them (default windows, bootstrap seed).
  const std::vector<analysis::Event> evs = analysis::events_from_records(
      events, std::isfinite(E_s) && E_s > 0.0 ? std::optional<double>(E_s) : std::nullopt);
  const std::vector<analysis::Series> series = analysis::build_series(evs);
  if (series.size() == 1) {
    const analysis::SeriesAnalysis a = analysis::analyse(series.front());
    out.eta_c_epsR = a.eta_c_eps.value;
    out.eta_c_epsR_error = a.eta_c_eps.boot_sd;
    out.eta_c_M2M1 = a.eta_c_M2M1.value;
    out.eta_c_M2M1_error = a.eta_c_M2M1.boot_sd;
  }
  const std::string estimates = "max <eps_R> at eta " + estimate_text(out.eta_c_epsR, out.eta_c_epsR_error) +
                                ", max <M_2/M_1> at eta " + estimate_text(out.eta_c_M2M1, out.eta_c_M2M1_error);

  // Both estimates with their errors: where they disagree, the window covers both; then the
  // lattice points inside it (analysis/refine_window.hpp, the rule the percolation twin uses).
  const analysis::TransitionEstimate est[2] = {{out.eta_c_epsR, out.eta_c_epsR_error},
                                               {out.eta_c_M2M1, out.eta_c_M2M1_error}};
  const analysis::RefineWindow w = analysis::refine_window(est, rd.half_width, rd.spacing, def.eta.front(),
                                                           def.eta.back(), grid_eta, rd.max_points);
  if (!w.ok) {
    out.reason = estimates + ": no window, nothing added";
    return out;
  }
  const double lo = w.lo, hi = w.hi, centre = w.centre;
  out.window_lo = lo;
  out.window_hi = hi;
  out.present = w.present;
  std::vector<RefinePoint> cand;
  for (int k : w.added) cand.push_back({refine_index(k), refine_eta(k, rd.spacing), rd.n_events});
  std::string trimmed;
  if (w.candidates > cand.size()) {
    trimmed = " (trimmed from " + std::to_string(w.candidates) + " to max_points = " + std::to_string(rd.max_points) +
              ", nearest the centre " + g(centre) + ")";
  }
  out.points = std::move(cand);
  out.reason = estimates + ": window [" + g(lo) + ", " + g(hi) + "] (both estimates +- error, +- half_width " +
               g(rd.half_width) + ", within the grid's " + g(def.eta.front()) + " to " + g(def.eta.back()) + "); " +
               std::to_string(out.points.size()) + " points at spacing " + g(rd.spacing) + trimmed + ", " +
               std::to_string(out.present.size()) + " already in the grid";
  return out;
}

}  // namespace fragsim
