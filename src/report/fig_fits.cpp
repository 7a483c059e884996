// The log-log figures and their fits: the mass distributions F(m) (6, 7, with the tau
// fit), the moment scatter (9), the exponent fits against |eta - eta_c| (10, 11) and the data
// collapse (19).
#include <cmath>
#include <utility>

#include "report/data_files.hpp"
#include "report/figure_parts.hpp"
#include "report/figures.hpp"

namespace fragsim::report_detail {

// ---- figures 6 and 7: F(m), log-log

static_assert(data_files::provides(data_files::kFEta, {"eta", "m", "F"}) &&
              data_files::provides(data_files::kFEtacByR, {"R", "m", "F"}));

namespace {

/// The groups (column `gname`) of an F(m) CSV that have a positive (m, F) pair; when
/// there are none, the figure's reason says so.
std::vector<double> positive_F_groups(const Csv& c, const char* gname, Figure& f) {
  const int g = c.col(gname), m = c.col("m"), F = c.col("F");
  auto gs = groups(c, g, [&](std::size_t r) { return finite_pos(c.at(r, m)) && finite_pos(c.at(r, F)); });
  if (gs.empty()) f.reason = "no positive (m, F) pairs to draw on log axes.";
  return gs;
}

void loglog_F_settings(Script& s) {
  s.settings << kLogLogAxes << "set xlabel \"fragment mass m (g)\"\nset ylabel \"F(m)\"\n";
}

/// The colour and key suffix of the i-th of the sorted `etas`, `n_below` of them at or
/// below eta_c: blues below eta_c, reds above, darker away from it; without eta_c the
/// sequential colours and no suffix.
std::pair<std::string, std::string> eta_side(const Ctx& ctx, const std::vector<double>& etas, std::size_t n_below,
                                             std::size_t i) {
  static constexpr double blue_far[3] = {8, 48, 107}, blue_near[3] = {107, 174, 214};
  static constexpr double red_near[3] = {244, 109, 67}, red_far[3] = {103, 0, 13};
  const std::size_t n_above = etas.size() - n_below;
  if (!ctx.etac) return {seq_color(i, etas.size()), ""};
  if (etas[i] <= ctx.etac->value) {
    const std::size_t j = i;
    return {mix(blue_far, blue_near, n_below <= 1 ? 1.0 : static_cast<double>(j) / static_cast<double>(n_below - 1)),
            " (< η_c)"};
  }
  const std::size_t j = i - n_below;
  return {mix(red_near, red_far, n_above <= 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(n_above - 1)),
          " (> η_c)"};
}

/// The tau fit line of figure 7 over its window, or a note and a label that there is none.
void tau_fit_line(const Ctx& ctx, Figure& f, Script& s) {
  const json* tau = present(ctx.A.tau);
  const Reading tr = reading(ctx.A.tau, Quantity::tau, "tau");
  const auto tv = measured(tr);
  const auto win = tau ? range_of(member(*tau, "window")) : std::nullopt;
  const double b0 = tau ? num(*tau, "intercept") : kNaN;
  if (tv && win && std::isfinite(b0)) {
    const double n = num(*tau, "n");
    s.settings << "tau = " << g17(tv->value) << "\nb_tau = " << g17(b0) << "\n"
               << power_law("ftau", win->first, win->second, "b_tau", "-tau");
    s.items.push_back("ftau(x) with lines lw 3 dt 1 lc rgb \"" + std::string(kFitColor) + "\" title " +
                      fit_key("fit: τ = ", *tv, n));
    f.caption += " Line: the fitted power law F = e<sup>b</sup> m<sup>−τ</sup> of " + ctx.largest_R_html() +
                 " over its window m = " + fmt_num(win->first, 3, Style::html) + " … " +
                 fmt_num(win->second, 3, Style::html) + " g, τ = " + fmt_pm(tv->value, tv->error, Style::html) + ".";
  } else {
    f.notes.push_back(fit_note_missing("τ", tr));
    label_no_fit(s, "τ not measured: no fit line");
  }
}

}  // namespace

void draw_F_eta(const Ctx& ctx, Figure& f) {
  f.caption = "Fragment mass distribution F(m; η) at " + ctx.largest_R_html() +
              " for several η below (blue) and above (red) η<sub>c</sub>: fragments of all events at one η pooled, "
              "counts in logarithmic bins divided by the bin width and the number of fragments; log-log.";
  plot_csv(ctx, f, {"eta", "m", "F"}, [&](Script& s, const Csv& c) {
    const auto etas = positive_F_groups(c, "eta", f);
    if (etas.empty()) return false;
    const int eta = c.col("eta"), m = c.col("m"), F = c.col("F");
    std::size_t n_below = 0;
    for (const double e : etas) n_below += (ctx.etac && e > ctx.etac->value) ? 0 : 1;
    for (std::size_t i = 0; i < etas.size(); ++i) {
      const auto [color, side] = eta_side(ctx, etas, n_below, i);
      const std::string b = s.block({m, F, eta}, eq_filter(eta, etas[i]));
      s.items.push_back(b + " using 1:2 with linespoints lw 1.6 " + point_style(i, "0.6", color) + " title " +
                        gp_quote("η = " + fmt_num(etas[i], 3, Style::gnuplot) + side));
    }
    if (!ctx.etac)
      f.notes.push_back("η<sub>c</sub> is " + not_measured_html(ctx.etac_reading) +
                        "; so the curves are not labelled below or above it.");
    loglog_F_settings(s);
    s.settings << "set key top right\nset title \"F(m; η)\"\n";
    return true;
  });
}

void draw_F_etac_by_R(const Ctx& ctx, Figure& f) {
  f.caption =
      "Fragment mass distribution at η<sub>c</sub> (the grid point nearest η<sub>c</sub>), one curve per R; "
      "log-log.";
  plot_csv(ctx, f, {"R", "m", "F"}, [&](Script& s, const Csv& c) {
    const auto Rs = positive_F_groups(c, "R", f);
    if (Rs.empty()) return false;
    const int R = c.col("R"), m = c.col("m"), F = c.col("F");
    for (std::size_t i = 0; i < Rs.size(); ++i) {
      const std::string b = s.block({m, F, R}, eq_filter(R, Rs[i]));
      s.items.push_back(b + " using 1:2 with linespoints lw 1.6 " + point_style(i, "0.6", seq_color(i, Rs.size())) +
                        " title " + gp_quote("R = " + fmt_num(Rs[i], 4, Style::gnuplot) + " cm"));
    }
    tau_fit_line(ctx, f, s);
    loglog_F_settings(s);
    s.settings << "set key top right\nset title \"F(m; η_c) for every R\"\n";
    return true;
  });
}

// ---- figure 9: moment scatter

namespace {

/// The fitted line of the moment k = kv (the i-th k, drawn in `color`) from its threshold to the
/// largest M2/M1 of its points, or a note that there is no fit.
void moment_fit_line(Figure& f, Script& s, const Csv& c, const std::optional<Moments>& moments, std::size_t i, double kv,
                     const std::string& color) {
  const std::string kname = fmt_num(kv, 3, Style::html);
  const EstimateJson* of_k = !moments ? nullptr : kv == 3.0 ? &moments->mu3 : kv == 5.0 ? &moments->mu5 : nullptr;
  const json* fit = of_k ? present(*of_k) : nullptr;
  const Reading slope_reading = fragsim::read_measurement(fit, Quantity::moment_ratio, "mu_" + kname + "/mu_2",
                                                          "no estimate could be made", "slope", "error");
  const auto slope = measured(slope_reading);
  const double b0 = fit ? num(*fit, "intercept") : kNaN;
  if (slope && std::isfinite(b0)) {
    double thr = num(*fit, "threshold");
    if (!std::isfinite(thr)) thr = 0.0;
    const int k = c.col("k"), x = c.col("x");
    const auto xs = span(c, x, [&](std::size_t r) { return c.at(r, k) == kv; });
    const std::string fn = "fm" + std::to_string(i);
    s.settings << power_law(fn, thr, xs.second, g17(b0), g17(slope->value));
    const double n = num(*fit, "n");
    s.items.push_back(fn + "(x) with lines lw 2.5 lc rgb \"" + color + "\" title " + fit_key("slope ", *slope, n));
    f.caption += " k = " + fmt_num(kv, 3, Style::html) + ": slope " + fmt_pm(slope->value, slope->error, Style::html) +
                 " for M<sub>2</sub>/M<sub>1</sub> ≥ " + fmt_num(thr, 3, Style::html) + ".";
  } else {
    f.notes.push_back("The slope for k = " + kname + " is " + not_measured_html(slope_reading) +
                      "; so no line is drawn for it.");
  }
}

}  // namespace

void draw_moments(const Ctx& ctx, Figure& f) {
  f.caption =
      "Single-event moments M<sub>k</sub>/M<sub>1</sub> against M<sub>2</sub>/M<sub>1</sub> for k = 3 and 5 "
      "(one point per event, largest fragment of each body excluded), log-log, with the least-squares lines "
      "fitted above the stated threshold of M<sub>2</sub>/M<sub>1</sub>; their slopes estimate "
      "μ<sub>k</sub>/μ<sub>2</sub>.";
  static constexpr const auto& D = data_files::kMoments;
  plot_csv(ctx, f, {D.column("k"), D.column("x"), D.column("y")}, [&](Script& s, const Csv& c) {
    const int k = c.col(D.column("k")), x = c.col(D.column("x")), y = c.col(D.column("y"));
    const auto ks = groups(c, k, [&](std::size_t r) { return finite_pos(c.at(r, x)) && finite_pos(c.at(r, y)); });
    if (ks.empty()) {
      f.reason = "no positive (x, y) pairs to draw on log axes.";
      return false;
    }
    const std::optional<Moments>& moments = ctx.A.moments;
    static const char* colors[] = {"#2166ac", "#1b7837", "#762a83", "#8c510a"};
    for (std::size_t i = 0; i < ks.size(); ++i) {
      const std::string color = colors[i % 4];
      const std::string b = s.block({x, y, k}, eq_filter(k, ks[i]));
      s.items.push_back(b + " using 1:2 with points " + point_style(i, "0.55", color) + " title " +
                        gp_quote("k = " + fmt_num(ks[i], 3, Style::gnuplot)));
      moment_fit_line(f, s, c, moments, i, ks[i], color);
    }
    s.settings << kLogLogAxes << "set xlabel \"M_2/M_1\"\nset ylabel \"M_k/M_1\"\nset key top left font \",13\"\n"
               << "set title \"Moment scatter\"\n";
    return true;
  });
}

// ---- figures 10 and 11: exponent fits against |eta - eta_c|

namespace {

/// The fit line of analysis.json member `key` over its window, or a note and a label that there is none.
void exponent_fit_line(const Ctx& ctx, Figure& f, Script& s, ExponentOf which, const std::string& sym_html,
                       const std::string& sym_gp, double sign) {
  const EstimateJson& e = ctx.A.*which.member;
  const json* fit = present(e);
  const Reading r = reading(e, Quantity::exponent, which.name);
  const auto v = measured(r);
  const auto win = fit ? range_of(member(*fit, "window")) : std::nullopt;
  const double b0 = fit ? num(*fit, "intercept") : kNaN;
  if (v && win && std::isfinite(b0)) {
    const double n = num(*fit, "n");
    s.settings << power_law("fexp", win->first, win->second, g17(b0), g17(sign * v->value));
    s.items.push_back("fexp(x) with lines lw 3 lc rgb \"" + std::string(kFitColor) + "\" title " +
                      fit_key("fit: " + sym_gp + " = ", *v, n));
    f.caption += " Line: the fit over |η − η<sub>c</sub>| = " + fmt_num(win->first, 3, Style::html) + " … " +
                 fmt_num(win->second, 3, Style::html) + ", " + sym_html + " = " +
                 fmt_pm(v->value, v->error, Style::html) +
                 (std::isfinite(n) ? " (" + fmt_num(n, 6, Style::html) + " points)" : "") + ".";
  } else {
    f.notes.push_back(fit_note_missing(sym_html.c_str(), r));
    label_no_fit(s, sym_gp + " not measured: no fit line");
  }
}

}  // namespace

void draw_exponent_fit(const Ctx& ctx, Figure& f, ExponentOf which, const std::string& sym_html,
                       const std::string& sym_gp, double sign, const std::string& ylabel, const std::string& caption) {
  f.caption = caption;
  plot_csv(ctx, f, {"d", "y", "used"}, [&](Script& s, const Csv& c) {
    const int d = c.col("d"), y = c.col("y"), used = c.col("used");
    auto ok = [&](std::size_t r) { return finite_pos(c.at(r, d)) && finite_pos(c.at(r, y)); };
    bool any_in = false, any_out = false;
    for (std::size_t r = 0; r < c.rows.size(); ++r) {
      if (!ok(r)) continue;
      (c.at(r, used) == 1.0 ? any_in : any_out) = true;
    }
    if (!any_in && !any_out) {
      f.reason = "no positive (d, y) pairs to draw on log axes.";
      return false;
    }
    if (any_in) {
      const std::string b = s.block({d, y, used}, eq_filter(used, 1.0));
      s.items.push_back(b + " using 1:2 with points pt 7 ps 1.1 lc rgb \"#2166ac\" title \"in the fit window\"");
    }
    if (any_out) {
      const std::string b = s.block({d, y, used}, "!(" + eq_filter(used, 1.0) + ")");
      s.items.push_back(b + " using 1:2 with points pt 6 ps 1.1 lc rgb \"#777777\" title \"outside the window\"");
    }
    exponent_fit_line(ctx, f, s, which, sym_html, sym_gp, sign);
    // Room below the points for the key (bottom left), above them for the note of a missing fit.
    s.settings << kLogLogAxes << log_axis("x", span(c, d, ok).first, span(c, d, ok).second, 1.3, 1.3)
               << log_axis("y", span(c, y, ok).first, span(c, y, ok).second, 1.8, 1.4) << "set xlabel \"|η − η_c|\"\nset ylabel "
               << gp_quote(ylabel) << "\nset key bottom left\n"
               << "set title " << gp_quote("The " + sym_gp + " fit") << "\n";
    return true;
  });
}

}  // namespace fragsim::report_detail

namespace fragsim::report_detail {

// ---- figure 19: the data collapse of <M_2/M_1>(eta, R)

bool has_critical(const Ctx& ctx) {
  return ctx.A.critical.has_value();
}

void draw_collapse(const Ctx& ctx, Figure& f) {
  const Collapse none;
  const Collapse& col = ctx.A.critical ? ctx.A.critical->collapse : none;
  const Reading g = reading(col.gamma_over_nu, Quantity::exponent, "gamma/nu");
  const Reading b = reading(col.inv_nu, Quantity::exponent, "1/nu");
  const Reading e = reading(col.eta_c, Quantity::eta_c, "eta_c");
  f.caption =
      "Data collapse of the mean fragment size: ⟨M<sub>2</sub>/M<sub>1</sub>⟩ R<sup>−γ/ν</sup> against "
      "(η − η<sub>c</sub>) R<sup>1/ν</sup>, one curve per R, over the points with |η − η<sub>c</sub>(R)| ≤ 0.4 "
      "η<sub>c</sub>(R), at the parameters that minimise the Houdayer–Hartmann quality S (about 1 when the "
      "curves fall onto one within their errors; STUDY.md section 5).";
  if (!measured(g) || !measured(b) || !measured(e)) {
    const auto& [name, r] = !measured(g) ? std::pair{"γ/ν", &g} : !measured(b) ? std::pair{"1/ν", &b}
                                                                                : std::pair{"η<sub>c</sub>", &e};
    f.reason = !col.reason.empty() ? "the collapse is not measured: " + escape_markup(col.reason) + "."
                                   : std::string(name) + " is " + not_measured_html(*r) + ".";
    return;
  }
  f.caption += " Here γ/ν = " + fmt_pm(g.value, g.error, Style::html) + ", 1/ν = " +
               fmt_pm(b.value, b.error, Style::html) + ", η<sub>c</sub> = " + fmt_pm(e.value, e.error, Style::html) +
               ", S = " + fmt_num(col.quality_S, 3, Style::html) + " over " + fmt_num(num(col.points), 4, Style::html) +
               " points; the errors are where S rises by max(1, S<sub>min</sub>)/n with the other two held.";
  static constexpr const auto& D = data_files::kCollapse;
  plot_csv(ctx, f, {D.column("R"), D.column("x_scaled"), D.column("y_scaled")}, [&](Script& s, const Csv& c) {
    const int R = c.col(D.column("R")), x = c.col(D.column("x_scaled")), y = c.col(D.column("y_scaled")),
              se = c.col(D.column("se_scaled"));
    const auto Rs = groups(c, R, [&](std::size_t r) { return std::isfinite(c.at(r, x)) && std::isfinite(c.at(r, y)); });
    if (Rs.empty()) {
      f.reason = "no scaled point is finite.";
      return false;
    }
    for (std::size_t i = 0; i < Rs.size(); ++i) {
      const std::string style = "lw 1.5 " + point_style(i, "0.9", seq_color(i, Rs.size()));
      s.items.push_back(mean_item(s, x, y, se, eq_filter(R, Rs[i]), R, style,
                                  "R = " + fmt_num(Rs[i], 4, Style::gnuplot) + " cm"));
    }
    s.settings << "set xlabel \"(η − η_c) R^{1/ν}\"\nset ylabel \"<M_2/M_1> R^{−γ/ν}\"\n"
               << "set key top right\nset offsets graph 0.03, graph 0.03, graph 0.15, 0\n"
               << "set arrow 1 from 0, graph 0 to 0, graph 1 nohead dt 2 lw 1.2 lc rgb \"" << kMarkColor << "\"\n"
               << "set title \"The data collapse of <M_2/M_1>\"\n";
    return true;
  });
}

}  // namespace fragsim::report_detail
