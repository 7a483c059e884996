#include "study/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/event_adapter.hpp"
#include "analysis/scaling.hpp"
#include "fragsim/version.hpp"
#include "io/config.hpp"
#include "study/runner.hpp"
#include "study/study.hpp"

namespace fragsim {

namespace fs = std::filesystem;
using nlohmann::json;
namespace an = analysis;

namespace {

/// A CSV file written row by row with full precision; NaN is written as "nan".
class Csv {
 public:
  Csv(const fs::path& p, const std::string& header) : out_(p) {
    if (!out_) throw std::runtime_error("cannot write " + p.string());
    out_.precision(10);
    out_ << header << '\n';
  }
  template <class... T>
  void row(const T&... v) {
    bool first = true;
    ((out_ << (first ? "" : ",") << v, first = false), ...);
    out_ << '\n';
  }

 private:
  std::ofstream out_;
};

json value_error(double v, double e) {
  return {{"value", std::isfinite(v) ? json(v) : json(nullptr)}, {"error", std::isfinite(e) ? json(e) : json(nullptr)}};
}

/// An exponent fit as the report reads it; null when the fit could not be made.
json fit_json(const an::ExponentFit& f, double sign, double window_scale) {
  if (!f.ok()) return nullptr;
  const double err = std::isfinite(f.boot_sd) ? f.boot_sd : f.se;
  return {{"value", f.value},
          {"error", err},
          {"fit_error", f.se},
          {"bootstrap_mean", std::isfinite(f.boot_mean) ? json(f.boot_mean) : json(nullptr)},
          {"intercept", f.line.intercept},
          {"slope", f.line.slope},
          {"sign", sign},
          {"window", {f.window_lo * window_scale, f.window_hi * window_scale}},
          {"n", f.n()}};
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

double se_of(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

json or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// The run checks of every grid point (events, capped events, largest ledger error) and
/// the run length per R, into data/grid_points.csv and the analysis.json members
/// "grid_points", "capped_events" and "run_length". Capped events stay in every
/// average; these counts are how the report flags them.
void run_checks(const std::vector<an::SeriesAnalysis>& res,
                std::map<std::pair<double, int>, std::vector<const EventRecord*>>& by_point, const fs::path& data,
                json& out) {
  json points = json::array(), lengths = json::array();
  std::size_t capped_total = 0;
  Csv c(data / "grid_points.csv", "R,eta_index,eta,events,capped,max_rel_error");
  for (const an::SeriesAnalysis& a : res) {
    std::vector<double> crossings, steps;
    std::size_t capped_R = 0;
    for (const an::PointSummary& p : a.points) {
      const std::vector<const EventRecord*>& evs = by_point[{a.R, p.index}];
      std::size_t capped = 0;
      double worst = 0.0;  // NaN once any event's is NaN
      for (const EventRecord* e : evs) {
        capped += e->capped() ? 1 : 0;
        if (e->wave_time > 0.0) crossings.push_back(e->t_sim / e->wave_time);
        steps.push_back(static_cast<double>(e->steps));
        if (!std::isnan(worst) && !(e->max_rel_error <= worst)) worst = e->max_rel_error;
      }
      capped_R += capped;
      c.row(a.R, p.index, p.eta, evs.size(), capped, worst);
      points.push_back({{"R", a.R},
                        {"eta_index", p.index},
                        {"eta", or_null(p.eta)},
                        {"events", evs.size()},
                        {"capped", capped},
                        {"max_rel_error", or_null(worst)}});
    }
    capped_total += capped_R;
    lengths.push_back({{"R", a.R},
                       {"events", steps.size()},
                       {"capped", capped_R},
                       {"median_wave_crossings", or_null(median_of(crossings))},
                       {"median_steps", or_null(median_of(steps))}});
  }
  out["grid_points"] = points;
  out["capped_events"] = capped_total;
  out["run_length"] = lengths;
}

}  // namespace

json analyze_study(ResultsStore& store, const fs::path& report_dir, const an::AnalysisParams& params) {
  const fs::path data = report_dir / "data";
  fs::create_directories(data);
  const StudyDef def = parse_study(store.info().config_text, store.path().string());
  const std::vector<EventRecord> all = store.load_all();
  std::vector<EventRecord> grid;
  double cpu = 0.0;
  std::size_t capped_calibration = 0;
  for (const EventRecord& e : all) {
    cpu += e.wall;
    if (e.key.eta_index >= 0) {
      grid.push_back(e);
    } else if (e.capped()) {
      ++capped_calibration;
    }
  }
  if (grid.empty()) throw std::runtime_error("the store " + store.path().string() + " holds no grid events yet: run fragsim study first");

  // E_s re-measured from every grid event, pooled (STUDY.md section 1).
  double ER = 0.0, NB = 0.0;
  for (const EventRecord& e : grid) {
    ER += e.E_R;
    NB += e.broken;
  }
  const double E_s_cal = std::stod(store.get_meta("E_s_calibration").value_or("nan"));
  const double E_s = NB > 0 ? ER / NB : E_s_cal;
  const std::vector<an::Event> events = an::events_from_records(grid, E_s);
  const std::vector<an::Series> series = an::build_series(events);
  std::vector<an::SeriesAnalysis> res;
  for (const an::Series& s : series) res.push_back(an::analyse(s, params));
  const an::Series& S = series.back();  // the largest radius
  const an::SeriesAnalysis& A = res.back();
  const double eta_c = A.eta_c;

  // Per-R records grouped by grid point, for the energies.
  std::map<std::pair<double, int>, std::vector<const EventRecord*>> by_point;
  for (const EventRecord& e : grid) by_point[{e.key.R, e.key.eta_index}].push_back(&e);
  const double R_max = S.R;
  double Nc_max = 0.0, n_max = 0.0;
  for (const EventRecord& e : grid) {
    if (e.key.R == R_max) {
      Nc_max += e.N_c;
      n_max += 1.0;
    }
  }
  const double E_b = E_s * Nc_max / std::max(n_max, 1.0);

  {  // Figure 2: energies against eta, largest R.
    Csv c(data / "fig02_energy.csv", "eta,E_R_mean,E_R_se,E0_minus_ER_mean,E0_minus_ER_se,E_0_mean");
    for (const an::PointSummary& p : A.points) {
      std::vector<double> er, rest, e0;
      for (const EventRecord* e : by_point[{R_max, p.index}]) {
        er.push_back(e->E_R);
        rest.push_back(e->E_0 - e->E_R);
        e0.push_back(e->E_0);
      }
      c.row(p.eta, mean_of(er), se_of(er), mean_of(rest), se_of(rest), mean_of(e0));
    }
  }
  {
    Csv c3(data / "fig03_epsR.csv", "eta,mean,se");
    Csv c4(data / "fig04_order.csv", "eta,mean,se");
    for (const an::PointSummary& p : A.points) {
      c3.row(p.eta, p.eps_R.value, p.eps_R.se);
      c4.row(p.eta, p.order.value, p.order.se);
    }
  }
  {
    Csv c5(data / "fig05_epsR_by_R.csv", "R,eta,mean,se");
    Csv c8(data / "fig08_M2M1_by_R.csv", "R,eta,mean,se");
    Csv c7(data / "fig07_F_etac_by_R.csv", "R,m,F");
    for (const an::SeriesAnalysis& a : res) {
      for (const an::PointSummary& p : a.points) {
        c5.row(a.R, p.eta, p.eps_R.value, p.eps_R.se);
        c8.row(a.R, p.eta, p.mean_size.value, p.mean_size.se);
      }
      for (std::size_t b = 0; b < a.F_c.F.size(); ++b) {
        if (a.F_c.count[b] > 0 && std::isfinite(a.F_c.F[b])) c7.row(a.R, a.F_c.centre[b], a.F_c.F[b]);
      }
    }
  }
  {  // Figure 6: F(m) at up to six eta of the largest R, spread over the grid.
    Csv c(data / "fig06_F_eta.csv", "eta,m,F");
    const std::size_t n = S.points.size();
    const std::size_t stride = std::max<std::size_t>(1, (n + 5) / 6);
    for (std::size_t i = 0; i < n; i += stride) {
      const an::LogHistogram h = an::log_histogram(S.pooled[i], params.bins_per_decade);
      for (std::size_t b = 0; b < h.F.size(); ++b) {
        if (h.count[b] > 0) c.row(S.points[i].eta, h.centre[b], h.F[b]);
      }
    }
  }
  {  // Figure 9: moment scatter, every event of the largest R.
    Csv c(data / "fig09_moments.csv", "k,x,y");
    for (int k : {3, 5}) {
      for (const an::GridPoint& g : S.points) {
        for (const an::EventStats& e : g.events) {
          if (!e.mean_size || !(e.M[1] > 0.0)) continue;
          c.row(k, *e.mean_size, e.M[static_cast<std::size_t>(k)] / e.M[1]);
        }
      }
    }
  }
  {  // Figures 10 and 11: the beta and gamma fits.
    Csv c10(data / "fig10_beta.csv", "d,y,used");
    Csv c11(data / "fig11_gamma.csv", "d,y,used");
    for (const an::PointSummary& p : A.points) {
      const double d = std::fabs(p.eta - eta_c), t = d / std::fabs(eta_c);
      if (!(d > 0.0)) continue;
      if (p.eta < eta_c && p.order.value > 0) {
        c10.row(d, p.order.value, int(t >= params.beta_t_min && t <= params.beta_t_max));
      }
      if (p.eta > eta_c && p.mean_size.value > 0) {
        c11.row(d, p.mean_size.value, int(t >= params.gamma_t_min && t <= params.gamma_t_max));
      }
    }
  }

  // Damage threshold per R (meta written by the study).
  json thresholds = json::array();
  for (double R : def.radii) {
    std::vector<double> Ed, eta0;
    for (int j = 0; j < def.threshold_events; ++j) {
      if (auto m = store.get_meta(threshold_meta_key(R, def.seed + static_cast<std::uint64_t>(j)))) {
        const json t = json::parse(*m);
        const double E = t.at("E_0");
        Ed.push_back(E);
        eta0.push_back(std::sqrt(E / (static_cast<double>(t.at("N_c")) * E_s)));
      }
    }
    if (Ed.empty()) continue;
    thresholds.push_back({{"R", R},
                          {"E_d", mean_of(Ed)},
                          {"E_d_error", std::isfinite(se_of(Ed)) ? json(se_of(Ed)) : json(nullptr)},
                          {"eta_0", mean_of(eta0)},
                          {"eta_0_error", std::isfinite(se_of(eta0)) ? json(se_of(eta0)) : json(nullptr)},
                          {"n", Ed.size()}});
  }

  double v_lo = INFINITY, v_hi = 0.0;
  for (const EventRecord& e : grid) {
    v_lo = std::min(v_lo, e.v0);
    v_hi = std::max(v_hi, e.v0);
  }
  auto err = [](const an::ExponentFit& f) { return std::isfinite(f.boot_sd) ? f.boot_sd : f.se; };
  const an::ScalingTable table = an::scaling_table({A.tau.value, A.tau.se}, {A.beta.value, err(A.beta)},
                                                   {A.gamma.value, err(A.gamma)});
  json scaling = json::array();
  auto ve = [](const an::Value& v) {
    return json::array({std::isfinite(v.value) ? json(v.value) : json(nullptr),
                        std::isfinite(v.se) ? json(v.se) : json(nullptr)});
  };
  for (const an::ScalingRow& r : table.rows) {
    scaling.push_back({{"from", an::pair_name(r.pair)},
                       {"derived", an::derived_name(r.pair)},
                       {"sigma", ve(r.sigma)},
                       {"tau", ve(r.tau)},
                       {"beta", ve(r.beta)},
                       {"gamma", ve(r.gamma)},
                       {"alpha", ve(r.alpha)},
                       {"deviation", std::isfinite(r.deviation) ? json(r.deviation) : json(nullptr)}});
  }
  json per_R = json::array();
  for (const an::SeriesAnalysis& a : res) {
    per_R.push_back({{"R", a.R},
                     {"eta_c_epsR", value_error(a.eta_c_eps.value, a.eta_c_eps.boot_sd)},
                     {"eta_c_M2M1", value_error(a.eta_c_size.value, a.eta_c_size.boot_sd)}});
  }
  json moments = json::object();
  for (const an::MomentScatter* m : {&A.scatter3, &A.scatter5}) {
    if (!m->fit.ok()) {
      moments[std::to_string(m->k)] = nullptr;
      continue;
    }
    moments[std::to_string(m->k)] = {{"slope", m->fit.line.slope},
                                     {"error", err(m->fit)},
                                     {"intercept", m->fit.line.intercept},
                                     {"threshold", m->fit.window_lo},
                                     {"n", m->fit.n()},
                                     {"prediction", m->prediction},
                                     {"prediction_error", m->prediction_se}};
  }
  const json cfg = config_to_json(def.base);
  json tau = fit_json(A.tau, -1.0, 1.0);
  json out = {
      {"study", def.name},
      {"code_version", std::string(code_version())},
      {"configuration", store.info().config_text},
      {"events", all.size()},
      {"grid_events", grid.size()},
      {"cpu_seconds", cpu},
      {"radii", def.radii},
      {"material", cfg.at("material")},
      {"lattice", cfg.at("lattice")},
      {"E_s_calibration", E_s_cal},
      {"E_s", E_s},
      {"E_s_relative_change", (E_s - E_s_cal) / E_s_cal},
      {"E_b", E_b},
      {"threshold", thresholds},
      {"v0_range", {v_lo, v_hi}},
      {"eta_c_epsR", value_error(A.eta_c_eps.value, A.eta_c_eps.boot_sd)},
      {"eta_c_M2M1", value_error(A.eta_c_size.value, A.eta_c_size.boot_sd)},
      {"eta_c_by_R", per_R},
      {"beta", fit_json(A.beta, 1.0, std::fabs(eta_c))},
      {"gamma", fit_json(A.gamma, -1.0, std::fabs(eta_c))},
      {"tau", tau},
      {"tau_eta", A.points.empty() ? json(nullptr) : json(A.points[A.tau_point].eta)},
      {"moments", moments},
      {"scaling", scaling},
      {"windows",
       {{"bins_per_decade", params.bins_per_decade},
        {"parabola_half_window", params.parabola_half_window},
        {"bootstrap_replicates", params.bootstrap_replicates},
        {"beta_t (relative distance from eta_c)", {params.beta_t_min, params.beta_t_max}},
        {"gamma_t (relative distance from eta_c)", {params.gamma_t_min, params.gamma_t_max}},
        {"tau (fractions of the decades between smallest and largest mass)", {params.tau_lo, params.tau_hi}},
        {"scatter_min_size (x smallest piece mass)", params.scatter_min_size},
        {"min_fit_points", params.min_fit_points}}},
  };
  run_checks(res, by_point, data, out);
  out["capped_calibration_events"] = capped_calibration;
  std::ofstream(data / "analysis.json") << out.dump(2) << '\n';
  return out;
}

}  // namespace fragsim
