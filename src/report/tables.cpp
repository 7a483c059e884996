#include "report/tables.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "fragsim/config/config.hpp"

namespace fragsim::report_detail {

std::string row(std::initializer_list<std::string> cells, bool header) {
  std::string s = "<tr>";
  bool first = true;
  for (const auto& c : cells) {
    const char* tag = header ? "th" : (first ? "th" : "td");
    s += std::string("<") + tag + (header || first ? "" : " class=\"num\"") + ">" + c + "</" + tag + ">";
    first = false;
  }
  return s + "</tr>\n";
}

std::string kv_table(const json* obj) {
  if (obj == nullptr || !obj->is_object() || obj->empty()) return "<p class=\"note\">Not given in analysis.json.</p>\n";
  std::string s = "<table>\n";
  for (const auto& [k, v] : obj->items()) s += row({escape_markup(k), json_html(v)});
  return s + "</table>\n";
}

std::string config_table(const json* obj, const char* section) {
  if (obj == nullptr || !obj->is_object() || obj->empty()) return "<p class=\"note\">Not given in analysis.json.</p>\n";
  std::map<std::string, ConfigKeyInfo> keys;
  for (const ConfigKeyInfo& k : config_keys()) {
    if (k.section == section) keys[k.key] = k;
  }
  std::string s = "<table class=\"compact\">\n" + row({"key", "value", "unit", "meaning"}, true);
  for (const auto& [k, v] : obj->items()) {
    const auto it = keys.find(k);
    const std::string unit = it == keys.end() ? "?" : it->second.unit == "-" ? "dimensionless" : it->second.unit;
    const std::string meaning = it == keys.end() ? "" : it->second.meaning;
    s += "<tr><th><code>" + escape_markup(k) + "</code></th><td class=\"num\">" + json_html(v) + "</td><td>" +
         escape_markup(unit) + "</td><td>" + escape_markup(meaning) + "</td></tr>\n";
  }
  return s + "</table>\n";
}

namespace {

/// ", R = 20 cm" when the analysis names the radius of the calibration (older analyses do not).
std::string calibration_radius_text(const StudyAnalysis& a) {
  const double R = a.calibration_R;
  return std::isfinite(R) ? ", R = " + fmt_num(R, 4, Style::html) + " cm" : "";
}

/// "lo … hi" of a window, "—" when there is none.
std::string range_html(const std::optional<std::pair<double, double>>& w, const char* unit = "") {
  if (!w) return "—";
  return fmt_num(w->first, 3, Style::html) + " … " + fmt_num(w->second, 3, Style::html) + unit;
}

/// The note under a table of dimensionless quantities.
constexpr char kDimensionless[] =
    "<p class=\"sub\">η, η<sub>0</sub>, η<sub>c</sub>, ε<sub>R</sub>, the exponents and the ratios of masses and "
    "moments are dimensionless; errors are bootstrap (η<sub>c</sub>, β, γ, moment slopes) or fit standard errors "
    "(τ, extrapolations).</p>\n";

// The readings of the estimates the tables show (fragsim/base/measurement.hpp).
Reading moment_of(const EstimateJson& m, const char* name) { return reading(m, Quantity::moment_ratio, name, "slope"); }

/// The moment-scatter slopes by k.
struct MomentOf {
  const char* k;
  EstimateJson Moments::*fit;
};
constexpr MomentOf kMomentsByK[] = {{"3", &Moments::mu3}, {"5", &Moments::mu5}};

}  // namespace

// ---------------------------------------------------------------- results at a glance

namespace {

/// The rows of E_s, eta_0, eta_c per R and its extrapolations.
std::string transition_rows(const StudyAnalysis& A, Reasons& why) {
  std::string s = row({"E<sub>s</sub> (calibration at η = " + fmt_num(A.calibration_eta, 3, Style::html) +
                           calibration_radius_text(A) + ", erg)",
                       fmt_num(A.E_s_calibration, 4, Style::html)});
  for (const ThresholdRow& t : A.threshold)
    s += row({"η<sub>0</sub> at R = " + fmt_num(t.R, 4, Style::html) + " cm",
              fmt_pm(t.eta_0, t.eta_0_error, Style::html)});
  for (const RadiusRow& r : A.eta_c_by_R) {
    const std::string at = "η<sub>c</sub> at R = " + fmt_num(r.R, 4, Style::html) + " cm, from the maximum of ";
    s += row({at + "⟨ε<sub>R</sub>⟩", why.cell(reading(r.eta_c_epsR, Quantity::eta_c, "eta_c"))});
    s += row({at + "⟨M<sub>2</sub>/M<sub>1</sub>⟩", why.cell(reading(r.eta_c_M2M1, Quantity::eta_c, "eta_c"))});
  }
  const std::pair<const char*, const Absent<Extrapolation>*> estimators[] = {
      {"M2M1", &A.eta_c_extrapolation.M2M1}, {"epsR", &A.eta_c_extrapolation.epsR}};
  for (const auto& [est, ex] : estimators) {
    if (!*ex) continue;
    for (const auto& [form, fit] : {std::pair{"1/R", &(*ex)->inv_R}, std::pair{"R^-3/4", &(*ex)->inv_R34}}) {
      const Reading r = reading(*fit, Quantity::eta_c, "eta_c(R -> inf)", "intercept", "intercept_error");
      s += row({"η<sub>c</sub>(R → ∞), " + escape_markup(est) + ", fitted a + b " + escape_markup(form), why.cell(r)});
    }
  }
  return s;
}

/// The rows of beta, gamma, tau and the moment ratios mu_3/mu_2, mu_5/mu_2 with their gap-scaling predictions.
std::string exponent_rows(const StudyAnalysis& A, Reasons& why) {
  std::string s;
  struct Exp {
    EstimateJson StudyAnalysis::*member;
    const char* k;
    Quantity q;
  };
  const Exp exps[] = {{&StudyAnalysis::beta, "beta", Quantity::exponent},
                      {&StudyAnalysis::gamma, "gamma", Quantity::exponent},
                      {&StudyAnalysis::tau, "tau", Quantity::tau}};
  for (const auto& [m, k, q] : exps) {
    const Reading r = reading(A.*m, q, k);
    const json* fit = present(A.*m);
    s += row({k, why.cell(r) + (r.measured && fit ? " (n = " + fmt_num(num(*fit, "n"), 4, Style::html) + ")" : "")});
  }
  if (A.moments) {
    for (const auto& [k, m] : kMomentsByK) {
      const std::string name = std::string("mu_") + k + "/mu_2";
      const EstimateJson& f = (*A.moments).*m;
      const Reading pred = present(f) ? reading(f, "prediction", Quantity::moment_ratio, name.c_str()) : Reading{};
      s += row({std::string("μ<sub>") + k + "</sub>/μ<sub>2</sub> (gap scaling from τ: " +
                    (present(f) ? why.cell(pred) : std::string("—")) + ")",
                why.cell(moment_of(f, name.c_str()))});
    }
  }
  return s;
}

}  // namespace

std::string at_a_glance(const Ctx& ctx) {
  Reasons why;
  std::string s = "<section id=\"glance\" class=\"table\">\n<h2>Results at a glance</h2>\n<div class=\"tables\">\n";
  s += "<div><h3>Material and transition</h3>\n<table>\n";
  s += transition_rows(ctx.A, why);
  s += "</table>\n" + why.list() + "</div>\n";
  Reasons why_exp;
  s += "<div><h3>Exponents (" + ctx.largest_R_html() + ")</h3>\n<table>\n";
  s += exponent_rows(ctx.A, why_exp);
  s += "</table>\n" + why_exp.list() +
       "<p class=\"sub\">Scaling relations: <a href=\"#table13\">Table 13</a>. Flagged events: "
       "<a href=\"#run-checks\">Run checks</a> (" +
       fmt_num(num(ctx.A.capped_events), 6, Style::html) + " capped grid events).</p>\n</div>\n</div>\n" +
       kDimensionless + "</section>\n";
  return s;
}

// ---------------------------------------------------------------- table 12

namespace {

std::string energy_per_break_table(const StudyAnalysis& A) {
  std::string s = "<div><h3>Energy per broken beam E<sub>s</sub></h3>\n<table>\n";
  const auto cal = val_err(A.E_s_calibration);
  const auto pooled = val_err(A.E_s_pooled);
  s += row({"E<sub>s</sub> from the calibration at η = " + fmt_num(A.calibration_eta, 3, Style::html) +
                calibration_radius_text(A) + " (erg): fixes the η axis",
            fmt_ve(cal, Style::html)});
  s += row({"mean energy per break of all grid events, pooled (erg): a diagnostic, see Figure 14",
            fmt_ve(pooled, Style::html)});
  const double rel = A.E_s_pooled_relative_change;
  s += row({"relative difference (pooled − calibration) / calibration (%)",
            std::isfinite(rel) ? fmt_num(100.0 * rel, 3, Style::html) + " %" : "—"});
  const double Eb = A.E_b;
  if (std::isfinite(Eb))
    s += row({"E<sub>b</sub> = ⟨N<sub>c</sub>⟩ E<sub>s</sub>, the binding energy of the pair: E<sub>s</sub> times "
              "the mean number N<sub>c</sub> of beams of both bodies (at the largest R), the energy that breaks "
              "them all (erg); η = (E<sub>0</sub>/E<sub>b</sub>)<sup>1/2</sup>",
              fmt_num(Eb, 4, Style::html)});
  s += "</table>\n</div>\n";
  return s;
}

std::string threshold_table(const StudyAnalysis& a) {
  std::string s = "<div><h3>Damage threshold</h3>\n";
  if (!a.threshold.empty()) {
    s += "<table>\n" +
         row({"R (cm)", "E<sub>d</sub> (erg)",
              "η<sub>0</sub> = (E<sub>d</sub>/E<sub>b</sub>)<sup>1/2</sup> (dimensionless)", "events"},
             true);
    for (const ThresholdRow& t : a.threshold) {
      const double Ed = t.E_d, Ede = t.E_d_error, eta0 = t.eta_0;
      double eta0e = t.eta_0_error;
      // eta_0 = sqrt(E_d / E_b): its relative error is half that of E_d.
      if (!std::isfinite(eta0e) && std::isfinite(Ede) && finite_pos(Ed)) eta0e = 0.5 * eta0 * Ede / Ed;
      s += row({fmt_num(t.R, 4, Style::html), fmt_pm(Ed, Ede, Style::html), fmt_pm(eta0, eta0e, Style::html),
                fmt_num(num(t.n), 6, Style::html)});
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"note\">Not given in analysis.json.</p>\n";
  }
  s += "</div>\n";
  return s;
}

}  // namespace

std::string table12(const Ctx& ctx) {
  std::string s =
      "<section id=\"table12\" class=\"table\">\n<h2>Table 12. Material, lattice and measured energies</h2>\n"
      "<div class=\"tables\">\n";
  s += "<div><h3>Material</h3>\n" + config_table(&ctx.A.material, "material") + "</div>\n";
  s += "<div><h3>Lattice</h3>\n" + config_table(&ctx.A.lattice, "lattice") + "</div>\n";
  s += energy_per_break_table(ctx.A);
  s += threshold_table(ctx.A);
  s += "<div><h3>Impact velocities</h3>\n<table>\n";
  const auto v0 = range_of(ctx.A.v0_range);
  s += row({"v<sub>0</sub> range (cm/s)",
            v0 ? fmt_num(v0->first, 4, Style::html) + " … " + fmt_num(v0->second, 4, Style::html) : "—"});
  if (!ctx.A.radii.empty()) s += row({"radii R (cm)", json_html(json(ctx.A.radii))});
  if (ctx.A.events) s += row({"events (count)", std::to_string(*ctx.A.events)});
  s += "</table>\n</div>\n</div>\n</section>\n";
  return s;
}

// ---------------------------------------------------------------- table 13

namespace {

std::string window_text(const json* fit, const char* unit) {
  if (fit == nullptr) return "—";
  return range_html(range_of(member(*fit, "window")), unit);
}

/// The rows of the moment-scatter slopes, each with the gap-scaling prediction from tau.
std::string moment_rows(const std::optional<Moments>& moments, Reasons& why) {
  std::string s;
  if (!moments) return s;
  for (const auto& [k, m] : kMomentsByK) {
    const EstimateJson& fit = (*moments).*m;
    if (!present(fit)) continue;
    const std::string name = std::string("mu_") + k + "/mu_2";
    std::string label = std::string("μ<sub>") + k + "</sub>/μ<sub>2</sub>: slope of the k = " + k + " moment scatter";
    std::string value = why.cell(moment_of(fit, name.c_str()));
    // The gap-scaling prediction (1 + k - tau) / (3 - tau), computed by the analysis from the fitted tau.
    value += "<br><span class=\"sub\">from τ: (1 + k − τ)/(3 − τ) = " +
             why.cell(reading(fit, "prediction", Quantity::moment_ratio, name.c_str())) + "</span>";
    const double thr = num(fit, "threshold");
    s += row({label, value, std::isfinite(thr) ? "M<sub>2</sub>/M<sub>1</sub> ≥ " + fmt_num(thr, 3, Style::html) + " g" : "—",
              fmt_num(num(fit, "n"), 6, Style::html)});
  }
  return s;
}

std::string measured_table(const Ctx& ctx) {
  Reasons why;
  std::string s = "<div><h3>Measured</h3>\n<table>\n" +
                  row({"quantity", "value ± error", "fit window (τ: fragment mass m, g; β, γ: |η − η<sub>c</sub>|, "
                       "dimensionless; moments: M<sub>2</sub>/M<sub>1</sub>, g)",
                       "points"},
                      true);
  struct Exp {
    EstimateJson StudyAnalysis::*member;
    const char* key;
    Quantity q;
    const char* label;
    const char* unit;
  };
  static const Exp exps[] = {
      {&StudyAnalysis::tau, "tau", Quantity::tau, "τ: −slope of log F(m; η<sub>c</sub>) against log m (largest R)", " g"},
      {&StudyAnalysis::beta, "beta", Quantity::exponent,
       "β: slope of log ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ against log |η − η<sub>c</sub>|, η &lt; η<sub>c</sub>", ""},
      {&StudyAnalysis::gamma, "gamma", Quantity::exponent,
       "γ: −slope of log ⟨M<sub>2</sub>/M<sub>1</sub>⟩ against log |η − η<sub>c</sub>|, η &gt; η<sub>c</sub>", ""},
  };
  for (const auto& e : exps) {
    const json* fit = present(ctx.A.*e.member);
    s += row({e.label, why.cell(reading(ctx.A.*e.member, e.q, e.key)), window_text(fit, e.unit),
              fit ? fmt_num(num(*fit, "n"), 6, Style::html) : "—"});
  }
  s += row({"η<sub>c</sub> from the maximum of ⟨ε<sub>R</sub>⟩", why.cell(ctx.etac_reading), "", ""});
  s += row({"η<sub>c</sub> from the maximum of ⟨M<sub>2</sub>/M<sub>1</sub>⟩", why.cell(ctx.etac_m2_reading), "", ""});
  s += moment_rows(ctx.A.moments, why);
  s += "</table>\n" + why.list() + "</div>\n";
  return s;
}

std::string scaling_table(const std::vector<ScalingRow>& sc, const json& a) {
  std::string s =
      "<div><h3>Scaling relations</h3>\n<p class=\"sub\">Each row derives the other exponents from the pair it "
      "names (STUDY.md section 4), with propagated errors; all are dimensionless. A row whose pair is not "
      "measured derives nothing.</p>\n";
  const json* exact = member(a, "exact_percolation");  // another producer's: fragsim percolation
  const bool rows = !sc.empty();
  if (!rows && !exact) return s + "<p class=\"note\">No scaling relations in analysis.json.</p>\n</div>\n";
  bool with_dev = false;
  for (const ScalingRow& r : sc) with_dev = with_dev || std::isfinite(r.deviation);
  Reasons why;
  s += "<table>\n<tr><th>from</th><th>σ</th><th>τ</th><th>β</th><th>γ</th><th>α</th>" +
       std::string(with_dev ? "<th>deviation (σ units)</th>" : "") + "</tr>\n";
  struct Column {
    const char* k;
    Quantity q;
    EstimateJson ScalingRow::*of;
  };
  static constexpr Column kColumns[] = {{"sigma", Quantity::exponent, &ScalingRow::sigma},
                                        {"tau", Quantity::tau, &ScalingRow::tau},
                                        {"beta", Quantity::exponent, &ScalingRow::beta},
                                        {"gamma", Quantity::exponent, &ScalingRow::gamma},
                                        {"alpha", Quantity::any_sign, &ScalingRow::alpha}};
  for (const ScalingRow& r : sc) {
    s += "<tr><th>" + (r.from.empty() ? std::string("—") : escape_markup(r.from)) + "</th>";
    for (const Column& c : kColumns) s += "<td class=\"num\">" + why.cell(reading(r.*c.of, c.q, c.k)) + "</td>";
    if (with_dev) s += "<td class=\"num\">" + fmt_num(r.deviation, 3, Style::html) + "</td>";
    s += "</tr>\n";
  }
  if (exact) {
    s += "<tr class=\"exact\"><th>exact, 2D percolation</th>";
    for (const Column& c : kColumns) s += "<td class=\"num\">" + fmt_ve(val_err(member(*exact, c.k)), Style::html) + "</td>";
    s += std::string(with_dev ? "<td></td>" : "") + "</tr>\n";
  }
  return s + "</table>\n" + why.list() + "</div>\n";
}

}  // namespace

std::string table13(const Ctx& ctx) {
  std::string s =
      "<section id=\"table13\" class=\"table\">\n<h2>Table 13. Exponents and scaling relations</h2>\n"
      "<div class=\"tables single\">\n";
  s += measured_table(ctx);
  s += scaling_table(ctx.A.scaling, ctx.a);
  s += "</div>\n";
  if (const json* perc = member(ctx.a, "percolation")) {
    s += "<details><summary>Reference: bond percolation on square lattices (analysis.json <code>percolation</code>)"
         "</summary>\n<pre>" +
         escape_markup(perc->dump(2)) + "</pre>\n</details>\n";
  }
  s += kDimensionless;
  s += "</section>\n";
  return s;
}

// ---------------------------------------------------------------- finite size

namespace {

/// eta_c, the <M_2/M_1> peak and tau by R, with the power laws of the peak in R.
std::string by_radius_tables(const std::vector<RadiusRow>& per, const std::optional<PeakScaling>& ps) {
  Reasons why;
  std::string s =
      "<div class=\"wide\"><h3>By radius</h3>\n<table class=\"compact\">\n" +
      row({"R (cm)", "η<sub>c</sub> (max ⟨ε<sub>R</sub>⟩)", "η<sub>c</sub> (max ⟨M<sub>2</sub>/M<sub>1</sub>⟩)",
           "max ⟨ε<sub>R</sub>⟩", "peak ⟨M<sub>2</sub>/M<sub>1</sub>⟩ (g)", "peak width (FWHM in η)",
           "⟨M<sub>max</sub>/M<sub>tot</sub>⟩ at η<sub>c</sub>", "τ", "τ window (g)"},
          true);
  for (const RadiusRow& r : per) {
    const Reading tau = reading(r.tau, Quantity::tau, "tau");
    const json* fit = present(r.tau);
    const auto win = tau.measured && fit ? range_of(member(*fit, "window")) : std::nullopt;
    s += row({fmt_num(r.R, 4, Style::html), why.cell(reading(r.eta_c_epsR, Quantity::eta_c, "eta_c")),
              why.cell(reading(r.eta_c_M2M1, Quantity::eta_c, "eta_c")), fmt_num(r.epsR_max, 3, Style::html),
              fmt_num(r.M2M1_peak_height, 3, Style::html), fmt_num(r.M2M1_peak_width, 3, Style::html),
              ve_html(r.order_at_eta_c), why.cell(tau), range_html(win)});
  }
  s += "</table>\n";
  if (ps) {
    s += "<table>\n" + row({"power law in R (cm)", "exponent (dimensionless)", "radii"}, true);
    for (const auto& [k, fit] : {std::pair{"log_height_vs_log_R", &ps->height}, std::pair{"log_width_vs_log_R", &ps->width}}) {
      if (!present(*fit)) continue;
      const Reading r = reading(*fit, Quantity::any_sign, "the exponent", "slope", "slope_error");
      s += row({k, why.cell(r), fmt_num(num(*fit, "n"), 3, Style::html)});
    }
    s += "</table>\n";
  }
  return s + why.list() + "</div>\n";
}

std::string tau_window_table(const Ctx& ctx, const std::vector<EstimateJson>& tw) {
  Reasons why;
  std::string s =
      "<div><h3>τ against its window (" + ctx.largest_R_html() +
      ")</h3>\n<p class=\"sub\">Lower edge in mean "
      "polygon masses, upper edge in units of the cut-off mass m<sub>ξ</sub> = ⟨M<sub>3</sub>/M<sub>2</sub>⟩ = " +
      fmt_num(ctx.A.tau_cutoff_mass, 3, Style::html) +
      " g at the grid point of F(m; η<sub>c</sub>). The τ of the page is the one of the default window "
      "(4 polygons to 0.1 m<sub>ξ</sub>); the others show how it moves.</p>\n<table>\n" +
      row({"lower (polygons)", "upper (× m<sub>ξ</sub>)", "window (g)", "τ", "bins"}, true);
  for (const auto& w : tw) {
    s += row({fmt_num(num(w, "lo_polygons"), 3, Style::html), fmt_num(num(w, "hi_cutoff"), 3, Style::html),
              range_html(range_of(member(w, "window"))), why.cell(fragsim::read_measurement(&w, Quantity::tau, "tau")),
              fmt_num(num(w, "n"), 3, Style::html)});
  }
  return s + "</table>\n" + why.list() + "</div>\n";
}

std::string moment_threshold_table(const Ctx& ctx, const std::vector<MomentThresholdRow>& mt) {
  Reasons why;
  std::string s =
      "<div><h3>Moment-scatter slopes against the threshold</h3>\n<p class=\"sub\">Events with "
      "M<sub>2</sub>/M<sub>1</sub> at least the fraction of the largest one at " +
      ctx.largest_R_html() + "; the slopes are dimensionless, with their fit standard errors.</p>\n<table>\n" +
      row({"fraction", "threshold (g)", "μ<sub>3</sub>/μ<sub>2</sub>", "μ<sub>5</sub>/μ<sub>2</sub>", "events"}, true);
  for (const MomentThresholdRow& t : mt) {
    s += row({fmt_num(t.fraction, 3, Style::html), fmt_num(t.threshold, 3, Style::html),
              why.cell(reading(t.mu3_mu2, Quantity::moment_ratio, "mu_3/mu_2")),
              why.cell(reading(t.mu5_mu2, Quantity::moment_ratio, "mu_5/mu_2")), fmt_num(num(t.n), 4, Style::html)});
  }
  return s + "</table>\n" + why.list() + "</div>\n";
}

}  // namespace

std::string finite_size_tables(const Ctx& ctx) {
  std::string s =
      "<section id=\"finite-size\" class=\"table\">\n<h2>Finite size and the fit windows</h2>\n"
      "<div class=\"tables\">\n";
  if (!ctx.A.eta_c_by_R.empty()) s += by_radius_tables(ctx.A.eta_c_by_R, ctx.A.M2M1_peak_scaling);
  if (!ctx.A.tau_windows.empty()) s += tau_window_table(ctx, ctx.A.tau_windows);
  if (!ctx.A.moment_thresholds.empty()) s += moment_threshold_table(ctx, ctx.A.moment_thresholds);
  s += "</div>\n" + std::string(kDimensionless) + "</section>\n";
  return s;
}

// ---------------------------------------------------------------- variants

std::string variants_table(const Ctx& ctx) {
  const std::vector<VariantRow>& v = ctx.A.variants;
  if (v.size() < 2) return {};
  Reasons why;
  std::string s =
      "<section id=\"variants\" class=\"table\">\n<h2>Variants</h2>\n<p class=\"sub\">One key changed at a "
      "time from the base configuration; each variant has its own calibration of E<sub>s</sub> and its "
      "own η axis. At " +
      ctx.largest_R_html() +
      "; errors are bootstrap (η<sub>c</sub>) or standard errors; η, the ratios and τ are "
      "dimensionless.</p>\n";
  // Two tables of the same rows, so that each fits the page: the transition, then how the beams broke.
  std::string transition = "<table class=\"compact\">\n" +
                           row({"variant", "events", "E<sub>s</sub> (erg)", "η<sub>0</sub>", "η<sub>c</sub> (ε<sub>R</sub>)",
                                "η<sub>c</sub> (M<sub>2</sub>/M<sub>1</sub>)", "max ⟨ε<sub>R</sub>⟩",
                                "⟨M<sub>max</sub>/M<sub>tot</sub>⟩ at η<sub>c</sub>",
                                "⟨M<sub>max</sub>/M<sub>tot</sub>⟩ at η = 1.5", "τ"},
                               true);
  std::string breaking = "<table class=\"compact\">\n" +
                         row({"variant", "jet share of E<sub>0</sub> at η = 1 (fraction)", "bending-dominated breaks (%)",
                              "breaks under compression (%)", "capped events"},
                             true);
  for (const VariantRow& r : v) {
    auto share = [&](double x) {
      return std::isfinite(x) ? fmt_num(100.0 * x, 3, Style::html) + " %" : std::string("—");
    };
    const std::string name = escape_markup(r.name.empty() ? std::string("?") : r.name);
    // A variant without events yet has none of the members measured at the largest R.
    const VariantAtLargestR none;
    const VariantAtLargestR& m = r.at_largest_R ? *r.at_largest_R : none;
    transition += row({name, fmt_num(num(r.events), 5, Style::html), fmt_num(r.E_s, 4, Style::html),
                       ve_html(m.eta_0), why.cell(reading(m.eta_c_epsR, Quantity::eta_c, "eta_c")),
                       why.cell(reading(m.eta_c_M2M1, Quantity::eta_c, "eta_c")), fmt_num(m.epsR_max, 3, Style::html),
                       ve_html(m.order_at_eta_c), ve_html(m.order_at_1_5),
                       r.at_largest_R ? why.cell(reading(m.tau, Quantity::tau, "tau")) : std::string("—")});
    breaking += row({name, ve_html(m.jet_fraction_at_1), share(m.bending_share), share(m.compression_share),
                     fmt_num(num(m.capped), 4, Style::html)});
  }
  s += "<div class=\"tables single\">\n<div>\n" + transition + "</table>\n" + why.list() + "</div>\n<div>\n" +
       breaking + "</table>\n</div>\n</div>\n</section>\n";
  return s;
}

// ---------------------------------------------------------------- the refinement

std::string refinement_table(const Ctx& ctx) {
  if (!ctx.A.refinement || !*ctx.A.refinement) return {};
  const Refinement& ref = **ctx.A.refinement;
  std::string body;
  std::size_t n_points = 0;
  {
    for (const RefineRoundRow& r : ref.planned) {
      const std::string variant =
          num(r.variant) != 0.0 ? escape_markup(r.variant_name.empty() ? std::string("?") : r.variant_name) + ", " : "";
      const std::string where = variant + "R = " + fmt_num(r.R, 4, Style::html) + " cm";
      const std::string round = fmt_num(num(r.round), 2, Style::html);
      const std::string why = escape_markup(r.reason);
      // The reason is text: left-aligned, unlike the number cells of row().
      auto line = [&](const std::string& eta, const std::string& events) {
        std::string cells = row({where, eta, round, events});
        return cells.substr(0, cells.size() - 6) + "<td>" + why + "</td></tr>\n";
      };
      if (r.points.empty()) {
        body += line("—", "—");
        continue;
      }
      for (const RefinePointRow& p : r.points) {
        ++n_points;
        body += line(fmt_num(p.eta, 4, Style::html),
                     fmt_num(num(p.events_stored), 4, Style::html) + " / " + fmt_num(num(p.n_events), 4, Style::html));
      }
    }
  }
  std::string s =
      "<section id=\"refinement\" class=\"table\">\n<h2>Points added by the refinement</h2>\n<p class=\"sub\">"
      "[study.refine] (STUDY.md section 1): after the coarse grid, per R, eta points at spacing " +
      fmt_num(ref.spacing, 3, Style::html) +
      " across the window that holds both estimates of η<sub>c</sub> (the maxima of ⟨ε<sub>R</sub>⟩ and "
      "⟨M<sub>2</sub>/M<sub>1</sub>⟩, each ± its bootstrap error), widened by half_width " +
      fmt_num(ref.half_width, 3, Style::html) + " on each side, " + fmt_num(num(ref.n_events), 4, Style::html) +
      " events each, in up to " + fmt_num(num(ref.rounds), 2, Style::html) + " rounds; " + std::to_string(n_points) +
      " points added so far (<code>data/refinement.csv</code>). Points already in the grid are not added "
      "again.</p>\n";
  if (body.empty()) return s + "<p class=\"note\">No round planned yet: the coarse grid is not complete.</p>\n</section>\n";
  s += "<table>\n" + row({"R", "point η", "round", "events (stored / planned)", "reason"}, true) + body;
  return s + "</table>\n</section>\n";
}

// ---------------------------------------------------------------- the largest fragments

std::string largest_fragments_table(const Ctx& ctx) {
  if (!ctx.A.largest_fragments || ctx.A.largest_fragments->empty() || !std::isfinite(ctx.R_max)) return {};
  const std::vector<LargestFragmentRow>& rows = *ctx.A.largest_fragments;
  // The base configuration at the largest R: the largest and the second largest fragment of each eta.
  auto base_at_R_max = [&](const LargestFragmentRow& r, std::int64_t rank) {
    return r.variant == 0 && r.R == ctx.R_max && r.rank == rank;
  };
  std::string body;
  for (const LargestFragmentRow& r1 : rows) {
    if (!base_at_R_max(r1, 0)) continue;
    const LargestFragmentRow* r2 = nullptr;
    for (const LargestFragmentRow& r : rows) {
      if (base_at_R_max(r, 1) && r.eta_index == r1.eta_index) r2 = &r;
    }
    std::vector<std::string> c = {fmt_num(r1.eta, 3, Style::html), fmt_num(num(r1.events), 4, Style::html)};
    for (const LargestFragmentRow* r : {&r1, r2}) {
      for (const EstimateJson LargestFragmentRow::*k : {&LargestFragmentRow::mass_fraction, &LargestFragmentRow::speed,
                                                         &LargestFragmentRow::spin, &LargestFragmentRow::angle_deg})
        c.push_back(r ? ve_html(r->*k) : "—");
    }
    body += "<tr><th>" + c[0] + "</th>";
    for (std::size_t k = 1; k < c.size(); ++k) body += "<td class=\"num\">" + c[k] + "</td>";
    body += "</tr>\n";
  }
  if (body.empty()) return {};
  const double no_spin =
      ctx.A.largest_fragments_events_without_spin ? num(*ctx.A.largest_fragments_events_without_spin) : kNaN;
  std::string s =
      "<section id=\"largest-fragments\" class=\"table\">\n<h2>The largest fragments</h2>\n<p class=\"sub\">"
      "The largest (1) and second largest (2) fragment at " +
      ctx.largest_R_html() +
      ": mass fraction, speed and |spin| (rad/s), and the direction of motion in degrees from the collision axis, "
      "in the centre-of-mass frame, a fragment of disc B turned by 180° (0° = on along its disc's motion, "
      "±180° = back); means with standard errors (STUDY.md section 2; every variant and R in "
      "<code>data/largest_fragments.csv</code>)." +
      (no_spin > 0 ? " " + fmt_num(no_spin, 6, Style::html) +
                         " events stored before schema 4 have no spin and are left out of the spin columns."
                   : std::string()) +
      "</p>\n<table>\n";
  s += row({"η", "events", "M<sub>1</sub>/M<sub>tot</sub>", "|v<sub>1</sub>| (cm/s)", "|ω<sub>1</sub>| (rad/s)",
            "θ<sub>1</sub> (°)", "M<sub>2</sub>/M<sub>tot</sub>", "|v<sub>2</sub>| (cm/s)", "|ω<sub>2</sub>| (rad/s)",
            "θ<sub>2</sub> (°)"},
           true);
  return s + body + "</table>\n</section>\n";
}

}  // namespace fragsim::report_detail
