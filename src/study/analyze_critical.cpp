#include "study/analyze_critical.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "analysis/critical.hpp"
#include "analysis/percolation_twin.hpp"
#include "fragsim/base/measurement.hpp"
#include "study/data_csv.hpp"

namespace fragsim {

namespace fs = std::filesystem;
using nlohmann::json;
namespace an = analysis;

namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// The spacing of the points near the transition: the refinement's, else the smallest gap of
/// the coarse grid (unit: -).
double grid_spacing(const StudyDef& def) {
  if (def.refine) return def.refine->spacing;
  double s = INFINITY;
  for (std::size_t i = 1; i < def.eta.size(); ++i) s = std::min(s, def.eta[i] - def.eta[i - 1]);
  return std::isfinite(s) ? s : 0.0;
}

json fit_measurement(Quantity q, const std::string& name, const an::ExponentFit& f,
                     const std::string& upstream = "") {
  Estimate e;
  e.value = f.value;
  e.error = std::isfinite(f.boot_sd) ? f.boot_sd : f.se;
  e.points = static_cast<long>(f.n());
  e.min_points = static_cast<long>(f.min_points);
  if (std::isfinite(f.window_lo) && std::isfinite(f.window_hi)) e.window = std::pair{f.window_lo, f.window_hi};
  e.upstream = upstream;
  return measurement_json(q, name, e, {{"n", f.n()}});
}

json value_measurement(Quantity q, const std::string& name, an::Value v, const std::string& reason) {
  Estimate e;
  e.value = v.value;
  e.error = v.se;
  if (!reason.empty()) e.upstream = reason;
  return measurement_json(q, name, e);
}

std::int64_t count(std::size_t n) { return static_cast<std::int64_t>(n); }

PooledTauRow pooled_row(const an::PooledTau& t, std::string upstream) {
  if (upstream.empty()) upstream = t.reason;
  PooledTauRow row{.half_width = t.half_width,
                   .points = count(t.points),
                   .events = count(t.events),
                   .cutoff_mass = t.cutoff_mass,
                   .tau = fit_measurement(Quantity::tau, "tau", t.fit, upstream),
                   .window_scan = {}};
  for (const an::TauWindow& w : t.scan) {
    row.window_scan.push_back(
        {.lo_units = w.lo_units, .hi_cutoff = w.hi_cutoff, .tau = fit_measurement(Quantity::tau, "tau", w.fit, upstream)});
  }
  return row;
}

Collapse collapse_of(const an::CollapseFit& c, double t_max) {
  const std::string why = c.ok() ? "" : "the collapse is not measured: " + c.reason;
  auto why_of = [&](int d) { return why.empty() ? c.unbounded[static_cast<std::size_t>(d)] : why; };
  return {.quality_S = c.S,
          .points = count(c.n),
          .rule = "Houdayer-Hartmann S over the points with |eta - eta_c(R)| <= " + std::to_string(t_max).substr(0, 4) +
                  " eta_c(R); errors where S rises by max(1, S_min) / n, the other parameters held",
          .eta_c = value_measurement(Quantity::eta_c, "eta_c", c.eta_c, why_of(0)),
          .gamma_over_nu = value_measurement(Quantity::exponent, "gamma/nu", c.a, why_of(1)),
          .inv_nu = value_measurement(Quantity::exponent, "1/nu", c.b, why_of(2)),
          .reason = c.ok() ? std::string() : c.reason,
          .exact = {}};
}

/// The scaled points of the best collapse, for its figure (figure 19).
void write_collapse_csv(const fs::path& data, const std::vector<an::SeriesAnalysis>& res, const an::CollapseFit& c,
                        double t_max) {
  DataCsv f(data, data_files::kCollapse);
  if (!std::isfinite(c.eta_c.value)) return;
  for (const an::SeriesAnalysis& a : res) {
    if (!std::isfinite(a.eta_c)) continue;
    const double Lb = std::pow(a.R, c.b.value), La = std::pow(a.R, -c.a.value);
    for (const an::PointSummary& q : a.points) {
      if (!(std::fabs(q.eta - a.eta_c) <= t_max * std::fabs(a.eta_c))) continue;
      f.row(a.R, q.eta, (q.eta - c.eta_c.value) * Lb, q.M2M1.value * La, q.M2M1.se * La);
    }
  }
}

}  // namespace

Critical critical_summary(const StudyDef& def, const std::vector<an::Series>& series, const std::vector<an::SeriesAnalysis>& res,
                   const std::vector<std::optional<std::string>>& eta_c_why, const an::AnalysisParams& p,
                   const fs::path& data) {
  an::CriticalParams cp;
  cp.spacing = grid_spacing(def);
  const an::CriticalSummary cs = an::critical_summary(series, res, p, cp);
  Critical out;
  out.spacing = cp.spacing;
  out.collapse = collapse_of(cs.collapse, cp.collapse_t_max);
  write_collapse_csv(data, res, cs.collapse, cp.collapse_t_max);
  const std::string inf_why = cs.eta_inf.ok() ? "" : cs.eta_inf.reason;
  out.eta_c_inf = value_measurement(Quantity::eta_c, "eta_c(R -> inf)", cs.eta_inf.eta_inf, inf_why);

  {
    DataCsv o(data, data_files::kTauPooled);
    for (std::size_t r = 0; r < cs.sizes.size(); ++r) {
      const an::SizeSummary& s = cs.sizes[r];
      const std::optional<std::string> why = r < eta_c_why.size() ? eta_c_why[r] : std::nullopt;
      const std::string up = why ? "rests on eta_c at R = " + num(s.R).dump() + " cm, which is not measured: " + *why : "";
      std::vector<PooledTauRow> pooled;
      for (const an::PooledTau& t : s.tau) {
        pooled.push_back(pooled_row(t, up));
        o.row(s.R, t.half_width, t.points, t.events, p.tau_lo_units, p.tau_hi_cutoff, t.fit.value, t.fit.se, t.fit.n());
      }
      const auto& z = s.sensitivity;
      auto three = [&](Quantity q, const char* name, const an::ExponentFit& lo, const an::ExponentFit& mid,
                       const an::ExponentFit& hi) {
        return AtShiftedEtaC{.eta_c_minus = fit_measurement(q, name, lo, up),
                             .eta_c = fit_measurement(q, name, mid, up),
                             .eta_c_plus = fit_measurement(q, name, hi, up)};
      };
      // eta_c as a measurement (null with the reason where the study's rule refuses it), and the shift of
      // the sensitivity fits only where it is one.
      out.by_R.push_back({.R = s.R,
                          .eta_c = value_measurement(Quantity::eta_c, "eta_c", s.eta_c, why ? *why : ""),
                          .tau_pooled = std::move(pooled),
                          .eta_c_shift = why ? NAN : z.shift,
                          .beta = three(Quantity::exponent, "beta", z.beta_lo, z.beta_mid, z.beta_hi),
                          .gamma = three(Quantity::exponent, "gamma", z.gamma_lo, z.gamma_mid, z.gamma_hi)});
    }
  }

  // The percolation twin of every R with a measured eta_c.
  std::vector<an::TwinResult> twins;
  for (std::size_t i = 0; i < res.size() && i < series.size(); ++i) {
    const an::SeriesAnalysis& a = res[i];
    double polygons = NAN;
    for (const an::GridPoint& g : series[i].points) {
      if (!g.events.empty() && g.events.front().unit_mass > 0.0) {
        polygons = g.events.front().M_tot / g.events.front().unit_mass / 2.0;  // one disc of the two
        break;
      }
    }
    const std::optional<std::string> why = i < eta_c_why.size() ? eta_c_why[i] : std::nullopt;
    if (why || !std::isfinite(a.eta_c) || !(a.eta_c > 0.0) || !std::isfinite(polygons)) {
      TwinRow& row = out.twin.emplace_back();
      row.R = a.R;
      row.reason = why ? "no twin: its grid is placed around eta_c, which is not measured: " + *why
                       : std::string("no twin: the polygons of a disc at this R are not known");
      continue;
    }
    std::vector<int> n;
    for (std::size_t k = 0; k < def.eta.size(); ++k) n.push_back(def.events_at(k));
    const bool refine = def.refine.has_value();
    const an::TwinSpec spec = an::twin_spec(an::twin_side(polygons), def.eta, n, cp.spacing,
                                            refine ? def.refine->half_width : 0.0, refine ? def.refine->n_events : 0,
                                            refine ? def.refine->rounds : 0, refine ? def.refine->max_points : 0,
                                            a.eta_c, def.seed);
    twins.push_back(an::percolation_twin(spec, p));
    const an::TwinResult& t = twins.back();
    const an::SeriesAnalysis& ta = t.analysis;
    TwinRow& row = out.twin.emplace_back();
    row.R = a.R;
    TwinMeasured& m = row.measured.emplace();
    m.L = t.L;
    m.sites = t.L * t.L;
    m.polygons_per_disc = polygons;
    m.points = count(ta.points.size());
    for (const an::TwinRound& r : t.rounds)
      m.rounds.push_back(
          {.round = r.round, .x_c = r.x_c, .x_c_error = r.x_c_error, .window = {r.window.lo, r.window.hi}, .added = r.added});
    const std::optional<std::string> x_c_why = eta_c_reason(ta);
    m.x_c = value_measurement(Quantity::eta_c, "x_c", {ta.eta_c, ta.eta_c_M2M1.boot_sd}, x_c_why.value_or(""));
    m.tau = fit_measurement(Quantity::tau, "tau", t.tau.fit);
    m.beta = fit_measurement(Quantity::exponent, "beta", ta.beta);
    m.gamma = fit_measurement(Quantity::exponent, "gamma", ta.gamma);
    m.mu3_mu2 = fit_measurement(Quantity::moment_ratio, "mu3/mu2", ta.scatter3.fit);
    m.mu5_mu2 = fit_measurement(Quantity::moment_ratio, "mu5/mu2", ta.scatter5.fit);
    using X = an::PercolationExact;
    m.exact = {.x_c = 1.0 - X::p_c,
               .tau = X::tau,
               .beta = X::beta,
               .gamma = X::gamma,
               .mu3_mu2 = (4.0 - X::tau) / (3.0 - X::tau),
               .mu5_mu2 = (6.0 - X::tau) / (3.0 - X::tau)};
    // The bias of a measured quantity: measured - exact; none where nothing was measured.
    struct Of {
      const char* key;
      EstimateJson TwinMeasured::*measured;
      double TwinExact::*exact;
      EstimateJson TwinEstimates::*bias;
    };
    static constexpr Of kOf[] = {{"x_c", &TwinMeasured::x_c, &TwinExact::x_c, &TwinEstimates::x_c},
                                 {"tau", &TwinMeasured::tau, &TwinExact::tau, &TwinEstimates::tau},
                                 {"beta", &TwinMeasured::beta, &TwinExact::beta, &TwinEstimates::beta},
                                 {"gamma", &TwinMeasured::gamma, &TwinExact::gamma, &TwinEstimates::gamma},
                                 {"mu3_mu2", &TwinMeasured::mu3_mu2, &TwinExact::mu3_mu2, &TwinEstimates::mu3_mu2},
                                 {"mu5_mu2", &TwinMeasured::mu5_mu2, &TwinExact::mu5_mu2, &TwinEstimates::mu5_mu2}};
    for (const Of& o : kOf) {
      const json& v = m.*o.measured;
      m.bias.*o.bias = v.at("value").is_number()
                           ? json{{"value", v.at("value").get<double>() - m.exact.*o.exact}, {"error", v.at("error")}}
                           : json{{"value", nullptr}, {"reason", std::string(o.key) + " of the twin is not measured"}};
    }
  }
  {
    DataCsv o(data, data_files::kTwin);
    for (const an::TwinResult& t : twins) {
      for (const an::PointSummary& q : t.analysis.points) o.row(t.L, q.eta, q.M2M1.value, q.M2M1.se, q.n_events);
    }
  }
  // The twin's own collapse, in L: exact 1/nu = 3/4 and gamma/nu = 43/24.
  if (twins.size() >= 2) {
    const std::vector<an::CollapseCurve> curves = an::twin_curves(twins, cp.collapse_t_max);
    an::CollapseSearch box;
    box.eta_c_lo = 0.3;
    box.eta_c_hi = 0.7;
    const an::CollapseFit tc = an::fit_collapse(curves, box);
    out.twin_collapse = collapse_of(tc, cp.collapse_t_max);
    out.twin_collapse->exact = CollapseExact{.inv_nu = 0.75, .gamma_over_nu = 43.0 / 24.0, .x_c = 0.5};
  }
  return out;
}

}  // namespace fragsim
