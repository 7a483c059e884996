#include "study/analyze.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <optional>
#include <span>
#include <string>
#include <tuple>

#include "study/analyze_critical.hpp"
#include "study/data_csv.hpp"
#include "study/event_adapter.hpp"
#include "analysis/scaling.hpp"
#include "fragsim/base/version.hpp"
#include "io/atomic_file.hpp"
#include "report/data_files.hpp"
#include "fragsim/config/config.hpp"
#include "fragsim/base/measurement.hpp"
#include "study/event_fields.hpp"
#include "study/refine.hpp"
#include "study/runner.hpp"
#include "study/study.hpp"

namespace fragsim {

namespace fs = std::filesystem;
using nlohmann::json;
namespace an = analysis;

namespace {


json value_error(double v, double e) {
  return {{"value", std::isfinite(v) ? json(v) : json(nullptr)}, {"error", std::isfinite(e) ? json(e) : json(nullptr)}};
}

/// The error of a fit as the report quotes it: the bootstrap standard deviation when
/// there is one, else the fit's standard error.
double fit_error(const an::ExponentFit& f) { return std::isfinite(f.boot_sd) ? f.boot_sd : f.se; }

json or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// ------------------------------------------------------------------ measured or not
//
// Every estimate of analysis.json goes through the one rule of fragsim/base/measurement.hpp: a
// measurement is written {"value", "error", ...}, anything else {"value": null, "error": null,
// "reason", ...} with the members that say why (window, n).

/// "taken relative to eta_c (...), which is not measured: <why>": the upstream reason of what
/// rests on an estimate that is not measured; empty when `why` is.
std::string rests_on(const std::string& how, const std::string& what, const std::optional<std::string>& why) {
  return why ? how + " " + what + ", which is not measured: " + *why : std::string();
}

/// The name of an eta_c estimator in the reasons.
std::string eta_c_name(an::CriticalFrom from) {
  return from == an::CriticalFrom::eps_R ? "eta_c (the maximum of <eps_R>)" : "eta_c (the maximum of <M2/M1>)";
}

/// A maximum over the grid as the rule sees it: eta_c with its bootstrap error, the grid points
/// with a finite mean (a parabola needs 3), and whether the largest mean is the first or the
/// last of them (then the maximum is not bracketed).
Estimate eta_c_estimate(const an::CriticalPoint& c, std::span<const an::PointSummary> pts, an::CriticalFrom from) {
  Estimate e;
  e.value = c.value;
  e.error = c.boot_sd;
  std::size_t first = pts.size(), last = 0;
  long n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double y = from == an::CriticalFrom::eps_R ? pts[i].eps_R.value : pts[i].M2M1.value;
    if (!std::isfinite(y) || !std::isfinite(pts[i].eta)) continue;
    first = std::min(first, i);
    last = i;
    ++n;
  }
  e.points = n;
  e.at_grid_edge = n > 0 && c.fit.ok() && (c.fit.i_max == first || c.fit.i_max == last);
  return e;
}

/// eta_c of one estimator as analysis.json writes it.
json eta_c_json(const an::CriticalPoint& c, std::span<const an::PointSummary> pts, an::CriticalFrom from) {
  const Estimate e = eta_c_estimate(c, pts, from);
  return measurement_json(Quantity::eta_c, "eta_c", e, {{"n", e.points}, {"at_grid_edge", e.at_grid_edge}});
}

}  // namespace

std::optional<std::string> eta_c_reason(const an::SeriesAnalysis& a) {
  const an::CriticalPoint& c = a.eta_c_source == an::CriticalFrom::eps_R ? a.eta_c_eps : a.eta_c_M2M1;
  return not_measured_reason(Quantity::eta_c, "eta_c", eta_c_estimate(c, a.points, a.eta_c_source));
}

namespace {

/// The rule's view of an exponent fit: the exponent, its error, the points, the window (times
/// window_scale, in `unit`).
Estimate fit_estimate(const an::ExponentFit& f, double window_scale,
                      std::string upstream, std::string unit = "") {
  Estimate e;
  e.value = f.value;
  e.error = fit_error(f);
  e.points = static_cast<long>(f.n());
  e.min_points = static_cast<long>(f.min_points);
  e.window = std::pair{f.window_lo * window_scale, f.window_hi * window_scale};
  e.window_unit = std::move(unit);
  e.upstream = std::move(upstream);
  return e;
}

/// An exponent fit as the report reads it: the window, the points and the sign always; the
/// exponent, its errors and the line when it is a measurement, else the reason.
json fit_json(Quantity q, const std::string& name, const an::ExponentFit& f, double sign, double window_scale,
              std::string upstream, std::string unit = "") {
  const Estimate e = fit_estimate(f, window_scale, std::move(upstream), std::move(unit));
  json j = measurement_json(q, name, e,
                            {{"sign", sign}, {"window", {or_null(e.window->first), or_null(e.window->second)}},
                             {"n", f.n()}});
  if (j.contains("reason")) return j;
  j["fit_error"] = or_null(f.se);
  j["bootstrap_mean"] = or_null(f.boot_mean);
  j["intercept"] = f.line.intercept;
  j["slope"] = f.line.slope;
  return j;
}

/// The tau fit of a series: at the grid point nearest its eta_c, so not measured when that is not.
json tau_json(const an::ExponentFit& f, const std::optional<std::string>& eta_c_why, an::CriticalFrom from) {
  return fit_json(Quantity::tau, "tau", f, -1.0, 1.0,
                  rests_on("taken at the grid point nearest", eta_c_name(from), eta_c_why), "g");
}

double mean_of(const std::vector<double>& v) { return an::mean_se(v).value; }
double se_of(const std::vector<double>& v) { return an::mean_se(v).se; }

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

/// The index of the grid point whose eta is nearest x (0 for an empty list).
std::size_t nearest_point(const std::vector<an::PointSummary>& pts, double x) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (std::fabs(pts[i].eta - x) < std::fabs(pts[k].eta - x)) k = i;
  }
  return k;
}

/// Full width at half maximum of y(x) on a grid, by linear interpolation between grid
/// points on each side of the largest y; NaN when y does not fall below half its
/// maximum on both sides.
double half_width(const std::vector<double>& x, const std::vector<double>& y) {
  std::size_t m = 0;
  bool any = false;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (std::isfinite(y[i]) && (!any || y[i] > y[m])) {
      m = i;
      any = true;
    }
  }
  if (!any || !(y[m] > 0.0)) return NAN;
  const double h = 0.5 * y[m];
  double lo = NAN, hi = NAN;
  for (std::size_t i = m; i-- > 0;) {
    if (std::isfinite(y[i]) && y[i] < h) {
      const std::size_t j = i + 1;  // y[j] >= h, or NaN (then the width is NaN)
      lo = x[i] + (h - y[i]) * (x[j] - x[i]) / (y[j] - y[i]);
      break;
    }
  }
  for (std::size_t i = m + 1; i < y.size(); ++i) {
    if (std::isfinite(y[i]) && y[i] < h) {
      const std::size_t j = i - 1;
      hi = x[j] + (y[j] - h) * (x[i] - x[j]) / (y[j] - y[i]);
      break;
    }
  }
  return hi - lo;
}

/// Per-event records of one variant's grid, grouped by (R, eta_index).
using ByPoint = std::map<std::pair<double, int>, std::vector<const EventRecord*>>;

/// The events of one grid point (none when the point has no events).
const std::vector<const EventRecord*>& events_at(const ByPoint& b, double R, int index) {
  static const std::vector<const EventRecord*> none;
  const auto it = b.find({R, index});
  return it == b.end() ? none : it->second;
}

/// Mean and standard error of f(event) over the events of a grid point.
template <class F>
an::Mean over(const std::vector<const EventRecord*>& evs, F f) {
  std::vector<double> v;
  v.reserve(evs.size());
  for (const EventRecord* e : evs) v.push_back(f(*e));
  return an::mean_se(v);
}

/// The damage threshold of one (variant, R) from the store's meta entries:
/// E_d = <E_0 at the first break>, eta_0 = sqrt(<E_d> / E_b), E_b = <N_c> E_s
/// (STUDY.md section 1). n = 0 when none is stored.
struct ThresholdAt {
  double R = 0.0;
  an::Mean E_d;
  double N_c = NAN, eta_0 = NAN, eta_0_error = NAN;
};
ThresholdAt threshold_at(ResultsStore& store, const StudyDef& def, int variant, double R, double E_s) {
  ThresholdAt t;
  t.R = R;
  std::vector<double> Ed, Nc;
  for (int j = 0; j < def.threshold_events; ++j) {
    if (auto m = store.get_meta(threshold_meta_key(R, def.seed + static_cast<std::uint64_t>(j), variant))) {
      const json v = json::parse(*m);
      Ed.push_back(v.at("E_0"));
      Nc.push_back(v.at("N_c"));
    }
  }
  t.E_d = an::mean_se(Ed);
  t.N_c = an::mean_se(Nc).value;
  if (t.E_d.n > 0 && E_s > 0.0 && t.N_c > 0.0) {
    t.eta_0 = std::sqrt(t.E_d.value / (t.N_c * E_s));
    t.eta_0_error = 0.5 * t.eta_0 * t.E_d.se / t.E_d.value;  // d sqrt(x) = sqrt(x) dx / (2 x)
  }
  return t;
}

/// One variant analysed: its events on the eta axis of its own calibrated E_s.
/// by_point points into grid, so it may be moved (the vector keeps its buffer) but never copied.
struct VariantAnalysis {
  std::vector<EventRecord> grid;
  double E_s_cal = NAN;
  std::vector<an::Series> series;
  std::vector<an::SeriesAnalysis> res;
  ByPoint by_point;

  VariantAnalysis() = default;
  VariantAnalysis(VariantAnalysis&&) = default;
  VariantAnalysis& operator=(VariantAnalysis&&) = default;
  VariantAnalysis(const VariantAnalysis&) = delete;
  VariantAnalysis& operator=(const VariantAnalysis&) = delete;
};

VariantAnalysis analyse_variant(std::vector<EventRecord> grid, double E_s_cal, const an::AnalysisParams& params) {
  VariantAnalysis v;
  v.grid = std::move(grid);
  v.E_s_cal = E_s_cal;
  // The calibrated E_s fixes the eta axis (STUDY.md section 1, revision 2): each event's
  // eta follows from its own v0, N_c and masses with that E_s, never a re-measured one.
  const std::vector<an::Event> events =
      an::events_from_records(v.grid, std::isfinite(E_s_cal) ? std::optional<double>(E_s_cal) : std::nullopt);
  v.series = an::build_series(events);
  for (const an::Series& s : v.series) v.res.push_back(an::analyse(s, params));
  for (const EventRecord& e : v.grid) v.by_point[{e.key.R, e.key.eta_index}].push_back(&e);
  return v;
}

/// Energy per broken beam over all the given events (records or pointers to them).
template <class Events>
double energy_per_break(const Events& evs) {
  return fragsim::energy_per_break(evs, [](const EventRecord&) { return true; });
}

/// The run checks of every grid point (events, capped events, largest ledger error) and
/// the run length per R, into data/grid_points.csv and the analysis.json members
/// "grid_points", "capped_events" and "run_length". Capped events stay in every
/// average; these counts are how the report flags them.
void run_checks(const std::vector<an::SeriesAnalysis>& res, const ByPoint& by_point, const fs::path& data,
                StudyAnalysis& out) {
  std::int64_t capped_total = 0;
  DataCsv c(data, data_files::kGridPoints);
  for (const an::SeriesAnalysis& a : res) {
    std::vector<double> crossings, steps;
    std::size_t capped_R = 0;
    for (const an::PointSummary& p : a.points) {
      const std::vector<const EventRecord*>& evs = events_at(by_point, a.R, p.index);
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
      out.grid_points.push_back({.R = a.R,
                                 .eta_index = p.index,
                                 .eta = p.eta,
                                 .events = static_cast<std::int64_t>(evs.size()),
                                 .capped = static_cast<std::int64_t>(capped),
                                 .max_rel_error = worst});
    }
    capped_total += static_cast<std::int64_t>(capped_R);
    out.run_length.push_back({.R = a.R,
                              .events = static_cast<std::int64_t>(steps.size()),
                              .capped = static_cast<std::int64_t>(capped_R),
                              .median_wave_crossings = median_of(crossings),
                              .median_steps = median_of(steps)});
  }
  out.capped_events = capped_total;
}


/// Every stored event (data/events.csv: the key, the variant's name and every field of
/// the store) and its fragments (data/fragments.csv: every field of kStoredFragmentFields,
/// "nan" where a store migrated from schema 3 has none), for readers without SQLite.
void write_events_csv(const std::vector<EventRecord>& all, const StudyDef& def, const fs::path& data) {
  AtomicFile ev_file(data / "events.csv"), fr_file(data / "fragments.csv");
  std::ofstream& ev = ev_file.stream();
  std::ofstream& fr = fr_file.stream();
  ev.precision(17);
  fr.precision(17);
  ev << "event,variant,variant_name,R,eta_index,seed";
  for (const EventField& f : kEventFields) ev << ',' << f.column;
  ev << '\n';
  fr << "event,rank";
  for (const FragmentField& f : kStoredFragmentFields) fr << ',' << f.column;
  fr << '\n';
  for (std::size_t k = 0; k < all.size(); ++k) {
    const EventRecord& e = all[k];
    const std::string vname = static_cast<std::size_t>(e.key.variant) < def.variants.size()
                                  ? def.variants[static_cast<std::size_t>(e.key.variant)].name
                                  : std::string("?");
    std::string q;
    for (char ch : vname) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    ev << k << ',' << e.key.variant << ",\"" << q << "\"," << e.key.R << ',' << e.key.eta_index << ',' << e.key.seed;
    for (const EventField& f : kEventFields) {
      std::visit([&](auto m) { ev << ',' << m(e); }, f.member);
    }
    ev << '\n';
    for (std::size_t r = 0; r < e.fragments.size(); ++r) {
      const Fragment& g = e.fragments[r];
      fr << k << ',' << r;
      for (const FragmentField& f : kStoredFragmentFields) {
        std::visit([&](auto m) { fr << ',' << m(g); }, f.member);
      }
      fr << '\n';
    }
  }
  ev_file.commit();
  fr_file.commit();
}

// ------------------------------------------------------------------ the stored events

/// The stored events sorted out for the analysis.
struct StoredEvents {
  std::vector<std::vector<EventRecord>> grids;  ///< the grid events of each variant, in store order
  double cpu = 0.0;                             ///< wall time of every stored event (unit: s)
  std::size_t capped_calibration = 0;           ///< calibration events that reached the cap
};

StoredEvents sort_stored_events(const std::vector<EventRecord>& all, std::size_t n_var) {
  StoredEvents s;
  s.grids.resize(n_var);
  for (const EventRecord& e : all) {
    s.cpu += e.wall;
    if (e.key.variant < 0 || static_cast<std::size_t>(e.key.variant) >= n_var) continue;
    if (e.key.eta_index >= 0) {
      s.grids[static_cast<std::size_t>(e.key.variant)].push_back(e);
    } else if (e.capped()) {
      ++s.capped_calibration;
    }
  }
  return s;
}

/// Every variant analysed on the eta axis of its own calibrated E_s (NaN when none is stored).
std::vector<VariantAnalysis> analyse_variants(ResultsStore& store, std::vector<std::vector<EventRecord>> grids,
                                              const an::AnalysisParams& params) {
  std::vector<VariantAnalysis> var;
  var.reserve(grids.size());
  for (std::size_t v = 0; v < grids.size(); ++v) {
    const double E_s_cal =
        std::stod(store.get_meta(calibration_meta_key(static_cast<int>(v))).value_or("nan"));
    var.push_back(analyse_variant(std::move(grids[v]), E_s_cal, params));
  }
  return var;
}

// ------------------------------------------------------------------ the figures' data

/// Figure 2: energies against eta, largest R.
void write_energy_figure(const an::SeriesAnalysis& A, const ByPoint& by_point, double R_max, const fs::path& data) {
  DataCsv c(data, data_files::kEnergy);
  for (const an::PointSummary& p : A.points) {
    std::vector<double> er, rest, e0;
    for (const EventRecord* e : events_at(by_point, R_max, p.index)) {
      er.push_back(e->E_R);
      rest.push_back(e->E_0 - e->E_R);
      e0.push_back(e->E_0);
    }
    c.row(p.eta, mean_of(er), se_of(er), mean_of(rest), se_of(rest), mean_of(e0));
  }
}

/// Figures 3 and 4: <eps_R> (with 1 - K_rigid/E_0 beside it) and the order parameter against eta, largest R.
void write_order_figures(const an::SeriesAnalysis& A, const ByPoint& by_point, double R_max, const fs::path& data) {
  DataCsv c3(data, data_files::kEpsR);
  DataCsv c4(data, data_files::kOrder);
  for (const an::PointSummary& p : A.points) {
    const an::Mean nr =
        over(events_at(by_point, R_max, p.index), [](const EventRecord& e) { return 1.0 - (e.K_trans + e.K_rot) / e.E_0; });
    c3.row(p.eta, p.eps_R.value, p.eps_R.se, nr.value, nr.se);
    c4.row(p.eta, p.order.value, p.order.se);
  }
}

/// Figures 5, 7 and 8: <eps_R>, F(m) at eta_c and <M_2/M_1>, every R.
void write_figures_by_R(const std::vector<an::SeriesAnalysis>& res, const fs::path& data) {
  DataCsv c5(data, data_files::kEpsRByR);
  DataCsv c8(data, data_files::kM2M1ByR);
  DataCsv c7(data, data_files::kFEtacByR);
  for (const an::SeriesAnalysis& a : res) {
    for (const an::PointSummary& p : a.points) {
      c5.row(a.R, p.eta, p.eps_R.value, p.eps_R.se);
      c8.row(a.R, p.eta, p.M2M1.value, p.M2M1.se);
    }
    // Empty bins are written with F = 0, so that a curve breaks there on log axes
    // instead of bridging the gap between the small- and the large-fragment peak.
    for (std::size_t b = 0; b < a.F_c.F.size(); ++b) {
      if (std::isfinite(a.F_c.F[b])) c7.row(a.R, a.F_c.centre[b], a.F_c.F[b], a.F_c.count[b]);
    }
  }
}

/// Figure 6: F(m) at up to six eta of the largest R, spread over the grid.
void write_F_eta_figure(const an::Series& S, const an::AnalysisParams& params, const fs::path& data) {
  DataCsv c(data, data_files::kFEta);
  const std::size_t n = S.points.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + 5) / 6);
  for (std::size_t i = 0; i < n; i += stride) {
    const an::LogHistogram h = an::log_histogram(S.pooled[i], params.bins_per_decade);
    for (std::size_t b = 0; b < h.F.size(); ++b) c.row(S.points[i].eta, h.centre[b], h.F[b], h.count[b]);
  }
}

/// Figure 9: moment scatter, every event of the largest R.
void write_moment_figure(const an::Series& S, const an::SeriesAnalysis& A, const fs::path& data) {
  DataCsv c(data, data_files::kMoments);
  for (int k : {3, 5}) {
    for (const an::GridPoint& g : S.points) {
      for (const an::EventStats& e : g.events) {
        if (!e.M2M1 || !(e.M[1] > 0.0)) continue;
        c.row(k, *e.M2M1, e.M[static_cast<std::size_t>(k)] / e.M[1], int(*e.M2M1 >= A.scatter_threshold));
      }
    }
  }
}

/// Figures 10 and 11: the beta and gamma fits.
void write_exponent_figures(const an::SeriesAnalysis& A, const an::AnalysisParams& params, const fs::path& data) {
  const double eta_c = A.eta_c;
  DataCsv c10(data, data_files::kBeta);
  DataCsv c11(data, data_files::kGamma);
  for (const an::PointSummary& p : A.points) {
    const double d = std::fabs(p.eta - eta_c), t = d / std::fabs(eta_c);
    if (!(d > 0.0)) continue;
    if (p.eta < eta_c && p.order.value > 0) {
      c10.row(d, p.order.value, int(t >= params.beta_t_min && t <= params.beta_t_max));
    }
    if (p.eta > eta_c && p.M2M1.value > 0) {
      c11.row(d, p.M2M1.value, int(t >= params.gamma_t_min && t <= params.gamma_t_max));
    }
  }
}

/// Figure 14: E_s(eta), the mean energy per break at every grid point, by R.
void write_Es_eta_figure(const VariantAnalysis& V, const fs::path& data) {
  DataCsv c(data, data_files::kEsEta);
  for (const an::SeriesAnalysis& a : V.res) {
    for (const an::PointSummary& p : a.points) {
      const auto& evs = events_at(V.by_point, a.R, p.index);
      const an::Mean m = over(evs, [](const EventRecord& e) { return e.broken > 0 ? e.E_R / e.broken : NAN; });
      c.row(a.R, p.eta, energy_per_break(evs), m.value, m.se, V.E_s_cal);
    }
  }
}

/// Figure 15: where E_0 went at the end; figure 16: the jets; figure 18: the split in four, stacked.
void write_energy_split_figures(const std::vector<an::SeriesAnalysis>& res, const ByPoint& by_point,
                                const fs::path& data) {
  DataCsv c(data, data_files::kEnergySplit);
  DataCsv j(data, data_files::kJets);
  DataCsv st(data, data_files::kEnergyStack);
  for (const an::SeriesAnalysis& a : res) {
    for (const an::PointSummary& p : a.points) {
      const auto& evs = events_at(by_point, a.R, p.index);
      auto frac = [&](auto f) { return over(evs, [&](const EventRecord& e) { return f(e) / e.E_0; }); };
      const an::Mean er = frac([](const EventRecord& e) { return e.E_R; });
      const an::Mean kt = frac([](const EventRecord& e) { return e.K_trans; });
      const an::Mean kr = frac([](const EventRecord& e) { return e.K_rot; });
      const an::Mean ki = frac([](const EventRecord& e) { return e.K_internal; });
      const an::Mean us = frac([](const EventRecord& e) { return e.final_energy.U_beams + e.final_energy.U_contacts; });
      const an::Mean ed = frac([](const EventRecord& e) { return e.final_energy.E_diss; });
      const an::Mean le = frac([](const EventRecord& e) { return e.ledger_error; });
      c.row(a.R, p.eta, er.value, er.se, kt.value, kt.se, kr.value, kr.se, ki.value, ki.se, us.value, us.se, ed.value,
            ed.se, le.value);
      st.row(a.R, p.eta, er.value, kt.value + kr.value, ed.value, ki.value + us.value, le.value);
      const an::Mean jk = frac([](const EventRecord& e) { return e.jet_K; });
      const an::Mean jm = over(evs, [](const EventRecord& e) { return e.jet_mass / e.M_tot; });
      const an::Mean jn = over(evs, [](const EventRecord& e) { return static_cast<double>(e.jet_fragments); });
      j.row(a.R, p.eta, jk.value, jk.se, jm.value, jm.se, jn.value);
    }
  }
}

/// How tau moves with its window, and the scatter slopes with their threshold.
void write_window_scans(const std::vector<an::SeriesAnalysis>& res, const fs::path& data) {
  DataCsv c(data, data_files::kTauWindows);
  DataCsv d(data, data_files::kScatterThresholds);
  for (const an::SeriesAnalysis& a : res) {
    for (const an::TauWindow& w : a.tau_scan)
      c.row(a.R, w.lo_units, w.hi_cutoff, a.tau_cutoff_mass, w.fit.window_lo, w.fit.window_hi, w.fit.value, w.fit.se,
            w.fit.n());
    for (const an::ScatterThreshold& t : a.scatter_scan) {
      d.row(a.R, t.fraction, t.threshold, 3, t.fit3.value, t.fit3.se, t.fit3.n());
      d.row(a.R, t.fraction, t.threshold, 5, t.fit5.value, t.fit5.se, t.fit5.n());
    }
  }
}

/// The data of every figure of the base variant, in data/.
void write_figures(const VariantAnalysis& V, const an::AnalysisParams& params, const fs::path& data) {
  const an::Series& S = V.series.back();  // the largest radius
  const an::SeriesAnalysis& A = V.res.back();
  write_energy_figure(A, V.by_point, S.R, data);
  write_order_figures(A, V.by_point, S.R, data);
  write_figures_by_R(V.res, data);
  write_F_eta_figure(S, params, data);
  write_moment_figure(S, A, data);
  write_exponent_figures(A, params, data);
  write_Es_eta_figure(V, data);
  write_energy_split_figures(V.res, V.by_point, data);
  write_window_scans(V.res, data);
}

// ------------------------------------------------------------------ the largest fragments

/// The two heaviest fragments of an event (ties: the lower rank); nullptr where it has fewer.
std::array<const Fragment*, 2> two_largest(const EventRecord& e) {
  std::array<const Fragment*, 2> top{nullptr, nullptr};
  for (const Fragment& f : e.fragments) {
    if (!top[0] || f.mass > top[0]->mass) {
      top[1] = top[0];
      top[0] = &f;
    } else if (!top[1] || f.mass > top[1]->mass) {
      top[1] = &f;
    }
  }
  return top;
}

/// The velocity of the centre of mass of the system: sum m v / sum m over the fragments (unit: cm/s).
std::array<double, 2> system_velocity(const EventRecord& e) {
  double px = 0.0, py = 0.0, m = 0.0;
  for (const Fragment& f : e.fragments) {
    px += f.mass * f.vx;
    py += f.mass * f.vy;
    m += f.mass;
  }
  return m > 0.0 ? std::array<double, 2>{px / m, py / m} : std::array<double, 2>{0.0, 0.0};
}

/// The motion of a fragment as data/largest_fragments.csv reports it: its velocity relative to
/// the centre of mass of the system (the frame of the jets), turned by 180 degrees for a fragment
/// of disc B (body 1). The collision is symmetric under that turn (A at (-x, -b/2) moving +x, B at
/// (x, b/2) moving -x), so fragments of A and of B that move symmetrically get the same numbers.
struct FoldedMotion {
  double speed = NAN;      ///< |v - V_cm| (unit: cm/s)
  double angle_deg = NAN;  ///< of the folded velocity from +x, in [-180, 180]: 0 = on along the
                           ///< disc's own motion, +-180 = back, positive towards +y (unit: degree)
};
FoldedMotion folded_motion(const Fragment& f, const std::array<double, 2>& u) {
  const double sign = f.body == 1 ? -1.0 : 1.0;
  const double wx = sign * (f.vx - u[0]), wy = sign * (f.vy - u[1]);
  FoldedMotion m;
  m.speed = std::hypot(wx, wy);
  if (m.speed > 0.0) m.angle_deg = std::atan2(wy, wx) * (180.0 / std::numbers::pi);
  return m;
}

/// The mean direction of angles in degrees: the circular mean (the direction of the summed unit
/// vectors), moved by the mean of the deviations from it (each in [-180, 180]), whose standard
/// error is the error. Angles on both sides of +-180 (fragments thrown back) average to about
/// +-180, not to 0. NaN when there are none or the unit vectors cancel.
an::Mean mean_direction(const std::vector<double>& deg) {
  double S = 0.0, C = 0.0;
  for (const double a : deg) {
    if (!std::isfinite(a)) continue;
    S += std::sin(a * (std::numbers::pi / 180.0));
    C += std::cos(a * (std::numbers::pi / 180.0));
  }
  if (S == 0.0 && C == 0.0) return {};
  const double mu = std::atan2(S, C) * (180.0 / std::numbers::pi);
  std::vector<double> d;
  for (const double a : deg)
    if (std::isfinite(a)) d.push_back(std::remainder(a - mu, 360.0));
  an::Mean m = an::mean_se(d);
  m.value = std::remainder(mu + m.value, 360.0);
  return m;
}

/// Per variant, R and eta: the largest (rank 0) and second-largest (rank 1) fragment's mass
/// fraction m / M_tot, speed, |spin| and direction of motion (folded_motion), means with their
/// standard errors, into data/largest_fragments.csv and the analysis.json members
/// "largest_fragments" and "largest_fragments_events_without_spin". Events stored before schema 4
/// have no spin (NaN): they are left out of the spin columns only, and counted.
void add_largest_fragments(const std::vector<VariantAnalysis>& var, const fs::path& data, StudyAnalysis& A) {
  std::vector<LargestFragmentRow> rows;
  std::size_t without_spin = 0;
  DataCsv c(data, data_files::kLargestFragments);
  for (std::size_t v = 0; v < var.size(); ++v) {
    const VariantAnalysis& W = var[v];
    for (const EventRecord& e : W.grid)
      if (!e.fragments.empty() && std::isnan(e.fragments.front().spin)) ++without_spin;
    for (const an::SeriesAnalysis& a : W.res) {
      for (const an::PointSummary& p : a.points) {
        const std::vector<const EventRecord*>& evs = events_at(W.by_point, a.R, p.index);
        for (std::size_t rank = 0; rank < 2; ++rank) {
          std::vector<double> frac, speed, spin, angle;
          for (const EventRecord* e : evs) {
            const Fragment* f = two_largest(*e)[rank];
            if (!f) continue;
            const FoldedMotion m = folded_motion(*f, system_velocity(*e));
            frac.push_back(f->mass / e->M_tot);
            speed.push_back(m.speed);
            spin.push_back(std::fabs(f->spin));  // NaN (skipped by the mean) before schema 4
            angle.push_back(m.angle_deg);
          }
          const an::Mean mf = an::mean_se(frac), sp = an::mean_se(speed), w = an::mean_se(spin);
          const an::Mean th = mean_direction(angle);
          const std::size_t missing = spin.size() - w.n;
          c.row(v, a.R, p.index, p.eta, rank, frac.size(), mf.value, mf.se, sp.value, sp.se, w.value, w.se, w.n, missing,
                th.value, th.se);
          auto count = [](std::size_t n) { return static_cast<std::int64_t>(n); };
          rows.push_back({.variant = count(v),
                          .R = a.R,
                          .eta_index = p.index,
                          .eta = p.eta,
                          .rank = count(rank),
                          .events = count(frac.size()),
                          .mass_fraction = value_error(mf.value, mf.se),
                          .speed = value_error(sp.value, sp.se),
                          .spin = value_error(w.value, w.se),
                          .spin_events = count(w.n),
                          .spin_missing = count(missing),
                          .angle_deg = value_error(th.value, th.se)});
        }
      }
    }
  }
  A.largest_fragments = std::move(rows);
  A.largest_fragments_events_without_spin = static_cast<std::int64_t>(without_spin);
}

// ------------------------------------------------------------------ analysis.json

/// The damage threshold of the base configuration per R (meta written by the study), for the radii that have one.
std::vector<ThresholdRow> thresholds(ResultsStore& store, const StudyDef& def, double E_s) {
  std::vector<ThresholdRow> rows;
  for (double R : def.radii) {
    const ThresholdAt t = threshold_at(store, def, 0, R, E_s);
    if (t.E_d.n == 0) continue;
    rows.push_back({.R = R,
                    .E_d = t.E_d.value,
                    .E_d_error = t.E_d.se,
                    .N_c = t.N_c,
                    .eta_0 = t.eta_0,
                    .eta_0_error = t.eta_0_error,
                    .n = static_cast<std::int64_t>(t.E_d.n)});
  }
  return rows;
}

/// The pair of exponents a row of the scaling table starts from.
std::array<const char*, 2> pair_inputs(an::ExponentPair p) {
  switch (p) {
    case an::ExponentPair::tau_beta:
      return {"tau", "beta"};
    case an::ExponentPair::tau_gamma:
      return {"tau", "gamma"};
    case an::ExponentPair::beta_gamma:
      return {"beta", "gamma"};
  }
  return {"", ""};
}

/// The exponent relations (scaling table) from tau, beta and gamma. A row rests on the two exponents it starts
/// from: where either is not measured, so is everything it derives; each derived value goes through the rule too
/// (sigma and the exponents positive, 1 < tau < 3, alpha of any sign). Each entry is {"value", "error"} or
/// {"value": null, "error": null, "reason"}; "deviation" is null unless both sides are measured.
std::vector<ScalingRow> scaling_rows(const an::SeriesAnalysis& A, const std::map<std::string, Estimate>& inputs) {
  const an::ScalingTable table = an::scaling_table({A.tau.value, A.tau.se}, {A.beta.value, fit_error(A.beta)},
                                                   {A.gamma.value, fit_error(A.gamma)});
  auto quantity = [](const std::string& k) {
    return k == "tau" ? Quantity::tau : k == "alpha" ? Quantity::any_sign : Quantity::exponent;
  };
  std::vector<ScalingRow> scaling;
  for (const an::ScalingRow& r : table.rows) {
    const auto in = pair_inputs(r.pair);
    std::string upstream;
    for (const char* k : in) {
      const Estimate& e = inputs.at(k);
      if (upstream.empty()) upstream = rests_on("derived from", k, not_measured_reason(quantity(k), k, e));
    }
    ScalingRow& row = scaling.emplace_back();
    row.from = an::pair_name(r.pair);
    row.derived = an::derived_name(r.pair);
    struct Entry {
      const char* key;
      const an::Value* v;
      EstimateJson ScalingRow::*out;
    };
    const Entry entries[] = {{"sigma", &r.sigma, &ScalingRow::sigma},
                             {"tau", &r.tau, &ScalingRow::tau},
                             {"beta", &r.beta, &ScalingRow::beta},
                             {"gamma", &r.gamma, &ScalingRow::gamma},
                             {"alpha", &r.alpha, &ScalingRow::alpha}};
    const EstimateJson* derived = nullptr;
    for (const auto& [k, v, out] : entries) {
      const std::string key = k;
      const bool is_input = key == in[0] || key == in[1];
      Estimate e;
      if (is_input) {
        e = inputs.at(key);
      } else {
        e.value = v->value;
        e.error = v->se;
        e.upstream = upstream;
      }
      row.*out = measurement_json(quantity(key), key, e);
      if (key == row.derived) derived = &(row.*out);
    }
    const bool both = derived && !derived->contains("reason") &&
                      !not_measured_reason(quantity(row.derived), row.derived, inputs.at(row.derived)).has_value();
    row.deviation = both ? r.deviation : NAN;
  }
  return scaling;
}

/// The moment-scatter slopes mu_3/mu_2 and mu_5/mu_2, and their predictions (1 + k - tau) / (3 - tau) from
/// tau (not measured when tau is not): {"value", "error", "slope", "intercept", "threshold", "n", "prediction"}.
Moments moments_of(const an::SeriesAnalysis& A, const Estimate& tau) {
  Moments moments;
  const std::string tau_upstream = rests_on("predicted from", "tau", not_measured_reason(Quantity::tau, "tau", tau));
  for (const an::MomentScatter* m : {&A.scatter3, &A.scatter5}) {
    const std::string name = "mu_" + std::to_string(m->k) + "/mu_2";
    Estimate e = fit_estimate(m->fit, 1.0, "");
    e.window.reset();  // from the threshold to the largest M_2/M_1 of the events fitted: never inverted
    Estimate pred;
    pred.value = m->prediction;
    pred.error = m->prediction_se;
    pred.upstream = tau_upstream;
    json j = measurement_json(Quantity::moment_ratio, name, e,
                              {{"threshold", or_null(m->fit.window_lo)}, {"n", m->fit.n()}});
    if (!j.contains("reason")) {
      j["slope"] = m->fit.line.slope;
      j["intercept"] = m->fit.line.intercept;
    }
    j["prediction"] = measurement_json(Quantity::moment_ratio, name, pred);
    (m->k == 3 ? moments.mu3 : moments.mu5) = j;
  }
  return moments;
}

/// tau for every choice of window edges, each judged by the rule (inverted windows, too few bins, tau outside
/// 1 < tau < 3, and everything when eta_c is not measured).
std::vector<EstimateJson> tau_windows(const an::SeriesAnalysis& A, const std::string& upstream) {
  std::vector<EstimateJson> tau_scan;
  for (const an::TauWindow& w : A.tau_scan) {
    const Estimate e = fit_estimate(w.fit, 1.0, upstream, "g");
    tau_scan.push_back(measurement_json(Quantity::tau, "tau", e,
                                        {{"lo_polygons", w.lo_units},
                                         {"hi_cutoff", w.hi_cutoff},
                                         {"window", {or_null(w.fit.window_lo), or_null(w.fit.window_hi)}},
                                         {"n", w.fit.n()}}));
  }
  return tau_scan;
}

/// The moment-scatter slopes for every threshold (the fits' standard errors: the scan is not bootstrapped).
std::vector<MomentThresholdRow> moment_thresholds(const an::SeriesAnalysis& A) {
  std::vector<MomentThresholdRow> scatter_scan;
  auto slope = [&](const an::ExponentFit& f, int k) {
    Estimate e = fit_estimate(f, 1.0, "");
    e.error = f.se;
    e.window.reset();
    return measurement_json(Quantity::moment_ratio, "mu_" + std::to_string(k) + "/mu_2", e, {{"n", f.n()}});
  };
  for (const an::ScatterThreshold& t : A.scatter_scan) {
    scatter_scan.push_back({.fraction = t.fraction,
                            .threshold = t.threshold,
                            .mu3_mu2 = slope(t.fit3, 3),
                            .mu5_mu2 = slope(t.fit5, 5),
                            .n = static_cast<std::int64_t>(t.fit3.n())});
  }
  return scatter_scan;
}

/// The critical point and the exponents of the base configuration at the largest R, into the analysis.json
/// members "eta_c_epsR", "eta_c_M2M1", "eta_c_used", "beta", "gamma", "tau", "tau_eta", "tau_windows",
/// "tau_cutoff_mass", "unit_mass", "moments", "moment_thresholds" and "scaling". beta and gamma are taken
/// relative to eta_c, and tau at the grid point nearest it: none of them is measured when that eta_c is not.
void add_critical_point(const VariantAnalysis& V, StudyAnalysis& S) {
  const an::SeriesAnalysis& A = V.res.back();
  const double eta_c = A.eta_c;
  const std::optional<std::string> why = eta_c_reason(A);
  const std::string relative = rests_on("taken relative to", eta_c_name(A.eta_c_source), why);
  const std::string nearest = rests_on("taken at the grid point nearest", eta_c_name(A.eta_c_source), why);
  S.eta_c_epsR = eta_c_json(A.eta_c_eps, A.points, an::CriticalFrom::eps_R);
  S.eta_c_M2M1 = eta_c_json(A.eta_c_M2M1, A.points, an::CriticalFrom::M2M1);
  S.eta_c_used = A.eta_c_source == an::CriticalFrom::eps_R ? "eta_c_epsR" : "eta_c_M2M1";
  S.beta = fit_json(Quantity::exponent, "beta", A.beta, 1.0, std::fabs(eta_c), relative);
  S.gamma = fit_json(Quantity::exponent, "gamma", A.gamma, -1.0, std::fabs(eta_c), relative);
  S.tau = tau_json(A.tau, why, A.eta_c_source);
  S.tau_eta = A.points.empty() ? NAN : A.points[A.tau_point].eta;
  S.tau_windows = tau_windows(A, nearest);
  S.tau_cutoff_mass = A.tau_cutoff_mass;
  S.unit_mass = V.series.back().unit_mass;
  const std::map<std::string, Estimate> inputs = {
      {"tau", fit_estimate(A.tau, 1.0, nearest, "g")},
      {"beta", fit_estimate(A.beta, std::fabs(eta_c), relative)},
      {"gamma", fit_estimate(A.gamma, std::fabs(eta_c), relative)}};
  S.moments = moments_of(A, inputs.at("tau"));
  S.moment_thresholds = moment_thresholds(A);
  S.scaling = scaling_rows(A, inputs);
}

/// Full width at half maximum of <M_2/M_1> against eta of one series.
double peak_width(const an::SeriesAnalysis& a) {
  std::vector<double> x, y;
  for (const an::PointSummary& p : a.points) {
    x.push_back(p.eta);
    y.push_back(p.M2M1.value);
  }
  return half_width(x, y);
}

/// One R of the finite-size analysis: eta_c by both estimators, the <M_2/M_1> peak, tau and its grid point.
RadiusRow radius_row(const an::SeriesAnalysis& a, double unit_mass, double height, double width) {
  const an::PointSummary& pc = a.points[a.tau_point];
  return {.R = a.R,
          .eta_c_epsR = eta_c_json(a.eta_c_eps, a.points, an::CriticalFrom::eps_R),
          .eta_c_M2M1 = eta_c_json(a.eta_c_M2M1, a.points, an::CriticalFrom::M2M1),
          .epsR_max = a.eta_c_eps.fit.y_max,
          .M2M1_peak_height = height,
          .M2M1_peak_width = width,
          .tau = tau_json(a.tau, eta_c_reason(a), a.eta_c_source),
          .tau_eta = pc.eta,
          .order_at_eta_c = value_error(pc.order.value, pc.order.se),
          .unit_mass = unit_mass,
          .tau_cutoff_mass = a.tau_cutoff_mass,
          .scatter_threshold = a.scatter_threshold};
}

/// eta_c(R) of one estimator across the radii, for its extrapolation: the radii whose eta_c is measured with a
/// positive error (the weights), and the first radius whose eta_c is not measured, with why.
struct EtaCByR {
  std::vector<double> invR, invR34, y, e;
  std::size_t without_error = 0;      ///< measured, but with no positive error to weigh it by
  std::string first_not_measured;     ///< "eta_c at R = 10 cm, which is not measured: ..."

  void add(const an::SeriesAnalysis& a, const an::CriticalPoint& c, an::CriticalFrom from) {
    if (const auto why = not_measured_reason(Quantity::eta_c, "eta_c", eta_c_estimate(c, a.points, from))) {
      if (first_not_measured.empty()) {
        std::ostringstream r;
        r << "rests on eta_c at R = " << a.R << " cm, which is not measured: " << *why;
        first_not_measured = r.str();
      }
      return;
    }
    if (!(c.boot_sd > 0.0)) {
      ++without_error;
      return;
    }
    invR.push_back(1.0 / a.R);
    invR34.push_back(std::pow(a.R, -0.75));
    y.push_back(c.value);
    e.push_back(c.boot_sd);
  }
};

/// What the finite-size fits take from every R: eta_c of each estimator, and log R and the logs of the
/// <M_2/M_1> peak's height and width where both are positive.
struct FiniteSizePoints {
  EtaCByR eps, size;
  std::vector<double> logR, log_height, log_width;

  void add(const an::SeriesAnalysis& a, double height, double width) {
    eps.add(a, a.eta_c_eps, an::CriticalFrom::eps_R);
    size.add(a, a.eta_c_M2M1, an::CriticalFrom::M2M1);
    if (height > 0 && width > 0) {
      logR.push_back(std::log(a.R));
      log_height.push_back(std::log(height));
      log_width.push_back(std::log(width));
    }
  }
};

/// A weighted line fit eta_c = a + b x across the radii, judged as eta_c(R -> inf) = a: {"value", "error" (of a),
/// "intercept", "intercept_error", "slope", "slope_error", "n", "weighted"}, or the reason.
json extrapolated_json(const std::vector<double>& x, const EtaCByR& c, std::size_t n_radii,
                       const an::AnalysisParams& p) {
  Estimate e;
  e.upstream = c.first_not_measured;
  e.min_points = static_cast<long>(std::max<std::size_t>(p.min_fit_points, 3));
  e.points = static_cast<long>(c.y.size());
  an::LineFit f;
  if (e.upstream.empty() && c.y.size() == n_radii && c.y.size() >= 2) {
    f = an::fit_line(x, c.y, c.e);
    e.value = f.intercept;
    e.error = f.intercept_se;
  }
  json j = measurement_json(Quantity::eta_c, "eta_c(R -> inf)", e, {{"n", e.points}, {"weighted", true}});
  if (j.contains("reason")) return j;
  j["intercept"] = f.intercept;
  j["intercept_error"] = or_null(f.intercept_se);
  j["slope"] = f.slope;
  j["slope_error"] = or_null(f.slope_se);
  return j;
}

/// eta_c(R) of each estimator extrapolated in 1/R and in R^-3/4, for studies of at least two radii; an
/// estimator some of whose radii have a measured eta_c without an error is left out (no weight for it).
EtaCExtrapolation extrapolation(const FiniteSizePoints& f, std::size_t n_radii, const an::AnalysisParams& p) {
  EtaCExtrapolation extrapolation;
  if (n_radii < 2) return extrapolation;
  auto extrapolate = [&](const EtaCByR& c, Absent<Extrapolation>& out) {
    if (c.without_error > 0 && c.first_not_measured.empty()) return;
    out = Extrapolation{.inv_R = extrapolated_json(c.invR, c, n_radii, p),
                        .inv_R34 = extrapolated_json(c.invR34, c, n_radii, p)};
  };
  extrapolate(f.eps, extrapolation.epsR);
  extrapolate(f.size, extrapolation.M2M1);
  return extrapolation;
}

/// A power law of the <M_2/M_1> peak in R: the slope of log y against log R, judged as an exponent of any sign
/// (at least min_fit_points radii): {"value", "error" (of the slope), "slope", "slope_error", "intercept",
/// "intercept_error", "n"} or the reason.
json peak_law_json(const std::vector<double>& logR, const std::vector<double>& logy, const an::AnalysisParams& p) {
  const an::LineFit f = an::fit_line(logR, logy);
  Estimate e;
  e.value = f.ok() ? f.slope : NAN;
  e.error = f.slope_se;
  e.points = static_cast<long>(logR.size());
  e.min_points = static_cast<long>(std::max<std::size_t>(p.min_fit_points, 3));
  json j = measurement_json(Quantity::any_sign, "the exponent", e, {{"n", logR.size()}});
  if (j.contains("reason")) return j;
  j["slope"] = f.slope;
  j["slope_error"] = or_null(f.slope_se);
  j["intercept"] = f.intercept;
  j["intercept_error"] = or_null(f.intercept_se);
  return j;
}

/// Finite size (STUDY.md section 5): eta_c(R) by both estimators, its extrapolation, and
/// the height and width of the <M_2/M_1> peak against R, into the analysis.json members
/// "eta_c_by_R", "eta_c_extrapolation" and "M2M1_peak_scaling".
void add_finite_size(const VariantAnalysis& V, const an::AnalysisParams& p, StudyAnalysis& A) {
  FiniteSizePoints f;
  for (std::size_t r = 0; r < V.res.size(); ++r) {
    const an::SeriesAnalysis& a = V.res[r];
    const double height = a.eta_c_M2M1.fit.y_max, width = peak_width(a);
    A.eta_c_by_R.push_back(radius_row(a, V.series[r].unit_mass, height, width));
    f.add(a, height, width);
  }
  if (f.logR.size() >= 2) {
    A.M2M1_peak_scaling = PeakScaling{.height = peak_law_json(f.logR, f.log_height, p),
                                      .width = peak_law_json(f.logR, f.log_width, p)};
  }
  A.eta_c_extrapolation = extrapolation(f, V.res.size(), p);
}

/// A mean at a grid point, with the grid point's eta.
json mean_at(double eta, const an::Mean& m) {
  return {{"eta", eta}, {"value", or_null(m.value)}, {"error", or_null(m.se)}};
}

/// The breaks and the capped events of a variant's events at one R.
struct BreakCounts {
  double broken = 0.0, bending = 0.0, compression = 0.0;
  std::size_t capped = 0;
};

BreakCounts break_counts(const std::vector<EventRecord>& grid, double R) {
  BreakCounts b;
  for (const EventRecord& e : grid) {
    if (e.key.R != R) continue;
    b.broken += e.broken;
    b.bending += e.breaks_bending;
    b.compression += e.breaks_compression;
    b.capped += e.capped() ? 1 : 0;
  }
  return b;
}

/// The members of a variant's row in "variants" that are measured at its largest R, and that R's <eps_R>
/// into data/variants_epsR.csv.
void add_variant_at_largest_R(ResultsStore& store, const StudyDef& def, std::size_t v, const VariantAnalysis& W,
                              DataCsv<data_files::kVariantsEpsR.width>& c,
                              VariantAtLargestR& row) {
  const an::SeriesAnalysis& a = W.res.back();
  for (const an::PointSummary& p : a.points) c.row(v, p.eta, p.eps_R.value, p.eps_R.se);
  const ThresholdAt t = threshold_at(store, def, static_cast<int>(v), a.R, W.E_s_cal);
  const an::PointSummary& pc = a.points[a.tau_point];
  const an::PointSummary& p15 = a.points[nearest_point(a.points, 1.5)];
  const an::PointSummary& p10 = a.points[nearest_point(a.points, 1.0)];
  const an::Mean jet =
      over(events_at(W.by_point, a.R, p10.index), [](const EventRecord& e) { return e.jet_K / e.E_0; });
  const BreakCounts b = break_counts(W.grid, a.R);
  row.R = a.R;
  row.eta_0 = value_error(t.eta_0, t.eta_0_error);
  row.eta_c_epsR = eta_c_json(a.eta_c_eps, a.points, an::CriticalFrom::eps_R);
  row.eta_c_M2M1 = eta_c_json(a.eta_c_M2M1, a.points, an::CriticalFrom::M2M1);
  row.epsR_max = a.eta_c_eps.fit.y_max;
  row.order_at_eta_c = mean_at(pc.eta, pc.order);
  row.order_at_1_5 = mean_at(p15.eta, p15.order);
  row.tau = tau_json(a.tau, eta_c_reason(a), a.eta_c_source);
  row.jet_fraction_at_1 = mean_at(p10.eta, jet);
  row.bending_share = b.broken > 0 ? b.bending / b.broken : NAN;
  row.compression_share = b.broken > 0 ? b.compression / b.broken : NAN;
  row.capped = static_cast<std::int64_t>(b.capped);
}

/// The variants side by side, at the largest R (docs/STUDY.md section 9): the analysis.json member "variants"
/// and data/variants_epsR.csv.
std::vector<VariantRow> variant_rows(ResultsStore& store, const StudyDef& def, const std::vector<VariantAnalysis>& var,
                                     const fs::path& data) {
  std::vector<VariantRow> variants;
  DataCsv c(data, data_files::kVariantsEpsR);
  for (std::size_t v = 0; v < var.size(); ++v) {
    const VariantAnalysis& W = var[v];
    VariantRow& row = variants.emplace_back();
    row.index = static_cast<std::int64_t>(v);
    row.name = def.variants[v].name;
    row.events = static_cast<std::int64_t>(W.grid.size());
    row.E_s = W.E_s_cal;
    if (!W.res.empty()) add_variant_at_largest_R(store, def, v, W, c, row.at_largest_R.emplace());
  }
  return variants;
}

/// E_b = E_s <N_c>, the energy that breaks every beam, with <N_c> over the base configuration's events at the
/// largest R.
double energy_to_break_all(const VariantAnalysis& V) {
  const double R_max = V.series.back().R;
  double Nc_max = 0.0, n_max = 0.0;
  for (const EventRecord& e : V.grid) {
    if (e.key.R == R_max) {
      Nc_max += e.N_c_breakable;
      n_max += 1.0;
    }
  }
  return V.E_s_cal * Nc_max / std::max(n_max, 1.0);
}

/// The smallest and the largest v0 of the grid events.
std::vector<double> v0_range(const std::vector<EventRecord>& grid) {
  double v_lo = INFINITY, v_hi = 0.0;
  for (const EventRecord& e : grid) {
    v_lo = std::min(v_lo, e.v0);
    v_hi = std::max(v_hi, e.v0);
  }
  return {v_lo, v_hi};
}

/// What was analysed and the energy scale of the base configuration, into the analysis.json members "study",
/// "code_version", "configuration", "events", "grid_events", "cpu_seconds", "radii", "material", "lattice",
/// "E_s*", "calibration_*", "E_b" and "v0_range".
void add_study(const StudyDef& def, const std::string& config_text, std::size_t n_events, double cpu,
               const VariantAnalysis& V, StudyAnalysis& out) {
  const double E_s_cal = V.E_s_cal;
  // The mean energy per break of all grid events pooled: a diagnostic of how E_s moves
  // with eta, never the axis.
  const double E_s_pooled = energy_per_break(V.grid);
  const json cfg = config_to_json(def.base);
  out.study = def.name;
  out.code_version = std::string(code_version());
  out.configuration = config_text;
  out.events = static_cast<std::int64_t>(n_events);
  out.grid_events = static_cast<std::int64_t>(V.grid.size());
  out.cpu_seconds = cpu;
  out.radii = def.radii;
  out.material = cfg.at("material");
  out.lattice = cfg.at("lattice");
  out.E_s_calibration = E_s_cal;
  out.calibration_eta = def.calibration_eta;
  out.calibration_R = def.calibration_radius();
  out.E_s = E_s_cal;  // the calibrated E_s is the study's E_s
  out.E_s_pooled = E_s_pooled;
  out.E_s_pooled_relative_change = (E_s_pooled - E_s_cal) / E_s_cal;
  out.E_b = energy_to_break_all(V);
  out.v0_range = v0_range(V.grid);
}

/// The analysis parameters, into the analysis.json member "windows": each name says its unit.
json windows_json(const an::AnalysisParams& params) {
  return {{"bins_per_decade (bins of F(m) per decade of mass)", params.bins_per_decade},
          {"parabola_half_window (grid points on each side of the largest mean)", params.parabola_half_window},
          {"bootstrap_replicates (resamplings of the events)", params.bootstrap_replicates},
          {"beta_t (relative distance from eta_c, dimensionless)", {params.beta_t_min, params.beta_t_max}},
          {"gamma_t (relative distance from eta_c, dimensionless)", {params.gamma_t_min, params.gamma_t_max}},
          {"tau (from tau_lo_units polygon masses to tau_hi_cutoff times m_xi = <M3/M2>)",
           {params.tau_lo_units, params.tau_hi_cutoff}},
          {"scatter_fraction (of the largest M2/M1 of the series, dimensionless)", params.scatter_fraction},
          {"min_fit_points (points a fit needs; fewer: not measured)", params.min_fit_points},
          {"min_exponent_points (grid points a beta or gamma fit needs; fewer: not measured)",
           params.min_exponent_points}};
}

/// The rounds of [study.refine] stored so far (refine.hpp), into data/refinement.csv (one row per
/// added point) and the analysis.json member "refinement": the settings and, per variant, R and
/// round, the two estimates of eta_c it started from, the window, the points added (with the
/// events stored at each) and those of the window already in the grid. Null without [study.refine].
std::optional<Refinement> refinement(ResultsStore& store, const StudyDef& def, const std::vector<EventRecord>& all,
                                     const fs::path& data) {
  if (!def.refine) return std::nullopt;
  std::map<std::tuple<int, double, int>, std::size_t> stored;  // events per (variant, R, eta_index)
  for (const EventRecord& e : all) ++stored[{e.key.variant, e.key.R, e.key.eta_index}];
  const RefineDef& rd = *def.refine;
  Refinement out{.spacing = rd.spacing,
                 .half_width = rd.half_width,
                 .n_events = rd.n_events,
                 .rounds = rd.rounds,
                 .max_points = rd.max_points,
                 .planned = {}};
  DataCsv c(data, data_files::kRefinement);
  for (int var = 0; var < static_cast<int>(def.variants.size()); ++var) {
    for (double R : def.radii) {
      for (int round = 1; round <= def.refine->rounds; ++round) {
        const auto m = store.get_meta(refine_meta_key(var, R, round));
        if (!m) break;
        const RefineRound r = refine_round_from_json(*m);
        RefineRoundRow& row = out.planned.emplace_back();
        for (const RefinePoint& p : r.points) {
          const auto it = stored.find({var, R, p.eta_index});
          const std::size_t n = it == stored.end() ? 0 : it->second;
          row.points.push_back({.eta_index = p.eta_index,
                                .eta = p.eta,
                                .n_events = p.n_events,
                                .events_stored = static_cast<std::int64_t>(n)});
          c.row(var, R, round, p.eta_index, p.eta, p.n_events, n, r.eta_c_epsR, r.eta_c_epsR_error, r.eta_c_M2M1,
                r.eta_c_M2M1_error, r.window_lo, r.window_hi);
        }
        row.variant = var;
        row.variant_name = def.variants[static_cast<std::size_t>(var)].name;
        row.R = R;
        row.round = round;
        row.eta_c_epsR = value_error(r.eta_c_epsR, r.eta_c_epsR_error);
        row.eta_c_M2M1 = value_error(r.eta_c_M2M1, r.eta_c_M2M1_error);
        row.window = {r.window_lo, r.window_hi};
        row.present = r.present;
        row.reason = r.reason;
      }
    }
  }
  return out;
}

}  // namespace

StudyAnalysis analyze_study(ResultsStore& store, const fs::path& report_dir, const an::AnalysisParams& params) {
  const fs::path data = report_dir / "data";
  fs::create_directories(data);
  const StudyDef def = parse_study(store.info().config_text, store.path().string());
  const std::vector<EventRecord> all = store.load_all();
  StoredEvents stored = sort_stored_events(all, def.variants.size());
  if (stored.grids.front().empty())
    throw std::runtime_error("the store " + store.path().string() +
                             " holds no grid events yet: run fragsim study first");
  const std::vector<VariantAnalysis> var = analyse_variants(store, std::move(stored.grids), params);
  const VariantAnalysis& V = var.front();  // the base configuration: every figure
  write_figures(V, params, data);
  StudyAnalysis A;
  A.threshold = thresholds(store, def, V.E_s_cal);
  add_critical_point(V, A);
  add_finite_size(V, params, A);
  std::vector<std::optional<std::string>> eta_c_why;
  for (const an::SeriesAnalysis& a : V.res) eta_c_why.push_back(eta_c_reason(a));
  A.critical = critical_summary(def, V.series, V.res, eta_c_why, params, data);
  A.variants = variant_rows(store, def, var, data);
  add_study(def, store.info().config_text, all.size(), stored.cpu, V, A);
  A.windows = windows_json(params);
  run_checks(V.res, V.by_point, data, A);
  add_largest_fragments(var, data, A);
  A.capped_calibration_events = static_cast<std::int64_t>(stored.capped_calibration);
  A.refinement = refinement(store, def, all, data);
  write_events_csv(all, def, data);
  write_file_atomically(data / "analysis.json", analysis_json(A).dump(2) + '\n');
  return A;
}

}  // namespace fragsim
