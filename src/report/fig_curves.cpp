// The figures of means against eta: energies (2), one mean at the largest R (3, 4), one
// mean per R (5, 8, 14, 16), the split of E_0 (15, and stacked for every R, 18) and the variants (17).
#include <algorithm>
#include <cmath>
#include <iterator>

#include "report/data_files.hpp"
#include "report/figure_parts.hpp"
#include "report/figures.hpp"

namespace fragsim::report_detail {

// ---- figure 2: energies

namespace {

/// The horizontal lines of E_s and E_b, or a note for each one that is not given.
void energy_lines(const Ctx& ctx, Figure& f, Script& s) {
  const double Es = ctx.A.E_s;
  double Eb = ctx.A.E_b;
  if (!std::isfinite(Eb)) Eb = num_or_nan(member(ctx.A.material, "E_b"));  // where an older analysis put it
  if (finite_pos(Es)) {
    s.items.push_back(g17(Es) + " with lines dt 2 lw 2 lc rgb \"" + std::string(kMarkColor) + "\" title " +
                      gp_quote("E_s = " + fmt_num(Es, 3, Style::gnuplot) + " erg"));
  } else {
    f.notes.push_back("E<sub>s</sub> is not given (or not positive) in analysis.json: no E<sub>s</sub> line.");
  }
  if (finite_pos(Eb)) {
    s.items.push_back(g17(Eb) + " with lines dt 3 lw 2 lc rgb \"#762a83\" title " +
                      gp_quote("E_b = N_c E_s = " + fmt_num(Eb, 3, Style::gnuplot) + " erg"));
  } else {
    f.notes.push_back("E<sub>b</sub> is not given (or not positive) in analysis.json: no E<sub>b</sub> line.");
  }
}

}  // namespace

void draw_energies(const Ctx& ctx, Figure& f) {
  f.caption =
      "Energy released by breaking, E<sub>R</sub>, and the rest E<sub>0</sub> − E<sub>R</sub>, against η at " +
      ctx.largest_R_html() +
      " (mean over events ± standard error), with the impact energy E<sub>0</sub> (solid line) and the "
      "energies E<sub>s</sub> (the calibrated energy per broken beam, dashed) and E<sub>b</sub> = ⟨N<sub>c</sub>⟩ "
      "E<sub>s</sub> (the binding energy of the pair: every beam of both bodies broken, dotted) for comparison; "
      "log energy axis, erg.";
  static constexpr const auto& D = data_files::kEnergy;
  plot_csv(ctx, f, {D.column("eta"), D.column("E_R_mean")}, [&](Script& s, const Csv& c) {
    const int eta = c.col(D.column("eta")), er = c.col(D.column("E_R_mean")), ers = c.col(D.column("E_R_se")),
              rest = c.col(D.column("E0_minus_ER_mean")), rests = c.col(D.column("E0_minus_ER_se")),
              e0 = c.col(D.column("E_0_mean"));
    auto any_pos = [&](int col) {
      if (!col) return false;
      for (std::size_t r = 0; r < c.rows.size(); ++r) {
        if (std::isfinite(c.at(r, eta)) && finite_pos(c.at(r, col))) return true;
      }
      return false;
    };
    if (any_pos(er)) s.items.push_back(mean_item(s, eta, er, ers, "", 0, "lw 2 pt 7 ps 0.9 lc rgb \"#2166ac\"", "E_R"));
    if (any_pos(rest))
      s.items.push_back(mean_item(s, eta, rest, rests, "", 0, "lw 2 pt 5 ps 0.9 lc rgb \"#1b7837\"", "E_0 − E_R"));
    if (any_pos(e0)) {
      const std::string b = s.block({eta, e0});
      s.items.push_back(b + " using 1:2 with lines lw 2 lc rgb \"#222222\" title \"E_0\"");
    }
    if (s.items.empty()) {
      f.reason = "no positive energies to draw on a log axis.";
      return false;
    }
    energy_lines(ctx, f, s);
    s.settings << "set logscale y\nset format y \"10^{%L}\"\n"
               << "set xlabel \"η\"\nset ylabel \"energy (erg)\"\n"
               << "set key outside right top\n"
               << "set title \"Energies against η\"\n";
    return true;
  });
}

// ---- figures 3 and 4: one mean against eta, eta_c marked

void draw_mean(const Ctx& ctx, Figure& f, const std::string& caption, const std::string& ylabel,
               const Beside& beside) {
  f.caption = caption + " at " + ctx.largest_R_html() + ", mean over events ± standard error." +
              (beside.column ? std::string(" ") + beside.caption : std::string()) +
              etac_caption(ctx.etac_reading, "maximum of ⟨ε<sub>R</sub>⟩");
  plot_csv(ctx, f, {"eta", "mean"}, [&](Script& s, const Csv& c) {
    const std::string where =
        std::isfinite(ctx.R_max) ? "R = " + fmt_num(ctx.R_max, 4, Style::gnuplot) + " cm" : "largest R";
    s.items.push_back(mean_item(s, c.col("eta"), c.col("mean"), c.col("se"), "", 0,
                                "lw 2 pt 7 ps 0.9 lc rgb \"#2166ac\"", beside.column ? beside.mean_title : where));
    // The second curve, where the file has its column (files of older studies do not).
    if (beside.column) {
      const int col = c.col(beside.column);
      bool any = false;
      for (std::size_t r = 0; col && r < c.rows.size(); ++r) any = any || std::isfinite(c.at(r, col));
      if (any) {
        s.items.push_back(mean_item(s, c.col("eta"), col, c.col(std::string(beside.column) + "_se"), "", 0,
                                    "lw 2 dt 4 pt 5 ps 0.8 lc rgb \"#1b7837\"", beside.title));
      } else {
        f.notes.push_back(std::string("No ") + beside.title_html + " in this study's data (a study analysed before it "
                          "was written, or no event at this R): only ⟨ε<sub>R</sub>⟩ is drawn.");
      }
    }
    mark_etac(s, ctx.etac, "η_c", 1);
    eta_axes(s, ylabel, "0.25", (beside.column ? beside.plot_title : ylabel) + std::string(" against η"));
    return true;
  });
}

// ---- figures 5, 8, 14 and 16: one mean against eta per R

void draw_mean_by_R(const Ctx& ctx, Figure& f, const std::string& caption, const std::string& ylabel,
                    const Reading& etac_reading, const char* etac_how) {
  const std::optional<ValErr> etac = measured(etac_reading);
  f.caption = caption + ", one curve per R (mean over events ± standard error)." +
              (etac ? " Dashed line and band: η<sub>c</sub> = " + fmt_pm(etac->value, etac->error, Style::html) + " (" +
                          etac_how + ") of " + ctx.largest_R_html() + "."
                    : " η<sub>c</sub> (" + std::string(etac_how) + ") of " + ctx.largest_R_html() + " is " +
                          not_measured_html(etac_reading) + "; so it is not marked.");
  plot_csv(ctx, f, {"R", "eta", "mean"}, [&](Script& s, const Csv& c) {
    const int R = c.col("R"), eta = c.col("eta"), mean = c.col("mean"), se = c.col("se");
    const auto Rs =
        groups(c, R, [&](std::size_t r) { return std::isfinite(c.at(r, eta)) && std::isfinite(c.at(r, mean)); });
    if (Rs.empty()) {
      f.reason = "no finite values to plot.";
      return false;
    }
    for (std::size_t i = 0; i < Rs.size(); ++i) {
      const std::string style = "lw 2 " + point_style(i, "0.8", seq_color(i, Rs.size()));
      s.items.push_back(mean_item(s, eta, mean, se, eq_filter(R, Rs[i]), R, style,
                                  "R = " + fmt_num(Rs[i], 4, Style::gnuplot) + " cm"));
    }
    mark_etac(s, etac, "η_c", 1);
    eta_axes(s, ylabel, "0.3", ylabel + " against η for every R");
    return true;
  });
}

// ---- figure 15: where E_0 went, at the largest R

void draw_energy_split(const Ctx& ctx, Figure& f) {
  f.caption = "The split of E<sub>0</sub> at the end of the run at " + ctx.largest_R_html() +
              ", mean over events ± standard error: released by breaking (E<sub>R</sub>), translation and rigid "
              "rotation of the fragments, their internal vibration, elastic energy still stored in beams and "
              "contacts, and dissipation (contact damping, friction, relaxation damping). The parts sum to 1 "
              "up to the ledger error.";
  static constexpr const auto& D = data_files::kEnergySplit;
  // Each part has its column and the column of its standard error, <part>_se.
  static_assert(
      data_files::provides(D, {"E_R_se", "K_trans_se", "K_rot_se", "K_internal_se", "U_stored_se", "E_diss_se"}));
  plot_csv(ctx, f,
           {D.column("R"), D.column("eta"), D.column("E_R"), D.column("K_trans"), D.column("K_rot"),
            D.column("K_internal"), D.column("U_stored"), D.column("E_diss")},
           [&](Script& s, const Csv& c) {
             const int R = c.col(D.column("R")), eta = c.col(D.column("eta"));
             const std::string filter = eq_filter(R, ctx.R_max);
             const char* parts[][2] = {{D.column("E_R"), "E_R (breaking)"},
                                       {D.column("K_trans"), "fragment translation"},
                                       {D.column("K_rot"), "fragment rotation"},
                                       {D.column("K_internal"), "internal vibration"},
                                       {D.column("U_stored"), "stored elastic"},
                                       {D.column("E_diss"), "dissipated"}};
             for (std::size_t i = 0; i < std::size(parts); ++i) {
               const std::string col = parts[i][0];
               const std::string style = "lw 2 " + point_style(i, "0.8", seq_color(i, std::size(parts)));
               // The filtered column must be among the columns read (gnuplot evaluates only those).
               s.items.push_back(mean_item(s, eta, c.col(col), c.col(col + "_se"), filter, R, style, parts[i][1]));
             }
             mark_etac(s, ctx.etac, "η_c", 1);
             s.settings << "set xlabel \"η\"\nset ylabel \"fraction of E_0\"\n"
                        << "set key outside bottom center horizontal maxcols 3\n"
                        << "set autoscale xfix\nset offsets graph 0.03, graph 0.03, graph 0.3, 0\nset yrange [0:*]\n"
                        << "set title \"Where E_0 went\"\n";
             return true;
           });
}

// ---- figure 18: the split of E_0 in four parts, stacked, every R

void draw_energy_stack(const Ctx& ctx, Figure& f) {
  f.caption =
      "Where E<sub>0</sub> went at the end of the run, for every R (a group of bars per R, one bar per η, means "
      "over events): released by breaking (E<sub>R</sub>, the beam energy at breaking), carried away by the "
      "fragments' rigid motion (K<sub>rigid</sub>: translation and rotation), dissipated (contact damping, "
      "friction, relaxation damping) and left in the bodies (internal vibration and elastic energy still stored). "
      "A bar's height is 1 up to the run's ledger error. A model in which breaking is the only sink would have "
      "only the first two.";
  static constexpr const auto& D = data_files::kEnergyStack;
  plot_csv(ctx, f, {D.column("R"), D.column("eta"), D.column("E_R"), D.column("K_rigid"), D.column("E_diss"), D.column("left")},
           [&](Script& s, const Csv& c) {
             const int R = c.col(D.column("R")), eta = c.col(D.column("eta"));
             const int parts[] = {c.col(D.column("E_R")), c.col(D.column("K_rigid")), c.col(D.column("E_diss")),
                                  c.col(D.column("left"))};
             const char* names[] = {"E_R (breaking)", "K_{rigid} (fragments' motion)", "dissipated", "left in the bodies"};
             const char* colors[] = {"#2166ac", "#1b7837", "#b2182b", "#bababa"};
             const auto Rs = groups(c, R, [&](std::size_t r) {
               bool ok = std::isfinite(c.at(r, eta));
               for (int p : parts) ok = ok && std::isfinite(c.at(r, p));
               return ok;
             });
             if (Rs.empty()) {
               f.reason = "no grid point with all four parts finite.";
               return false;
             }
             std::size_t bars = 0;
             for (double Rk : Rs) {
               for (std::size_t r = 0; r < c.rows.size(); ++r) bars += std::fabs(c.at(r, R) - Rk) <= 1e-9 * std::fabs(Rk);
             }
             // Label every k-th bar so that the labels do not overlap (about 36 fit).
             const std::size_t k = std::max<std::size_t>(1, (bars + 35) / 36);
             const std::string label = "xtic(int($0) % " + std::to_string(k) + " == 0 ? sprintf(\"%.3g\", $1) : \"\")";
             for (std::size_t g = 0; g < Rs.size(); ++g) {
               const std::string b = s.block({eta, parts[0], parts[1], parts[2], parts[3], R}, eq_filter(R, Rs[g]));
               std::string item = "newhistogram " + gp_quote("η at R = " + fmt_num(Rs[g], 4, Style::gnuplot) + " cm") +
                                  ", " + b + " using 2:" + label;
               for (int p = 0; p < 4; ++p) {
                 if (p > 0) item += ", '' using " + std::to_string(p + 2);
                 item += std::string(" lc rgb \"") + colors[p] + "\" " +
                         (g == 0 ? "title " + gp_quote(names[p]) : std::string("notitle"));
               }
               s.items.push_back(item);
             }
             s.settings << "set style data histograms\nset style histogram rowstacked title offset 0, -0.8\n"
                        << "set style fill solid 0.85 border rgb \"#555555\"\nset boxwidth 0.85 relative\n"
                        << "set xtics rotate by -90 font \",9\" nomirror\nunset mxtics\nset grid noxtics ytics\n"
                        << "set bmargin 6\nunset xlabel   # each group names its R and eta\nset ylabel \"fraction of E_0\"\n"
                        << "set yrange [0:1.02]\nset ytics 0, 0.2, 1\n"
                        << "set key outside top center horizontal maxcols 4 font \",12\"\n"
                        << "set title \"Where E_0 went, every R\"\n";
             return true;
           });
}

// ---- figure 17: <eps_R> of every variant

bool has_variants(const Ctx& ctx) {
  return ctx.A.variants.size() > 1;
}

void draw_variants(const Ctx& ctx, Figure& f) {
  f.caption = "⟨ε<sub>R</sub>⟩ against η at " + ctx.largest_R_html() +
              " for every variant of [study.vary], each on the η axis of its own calibrated E<sub>s</sub> "
              "(mean over events ± standard error).";
  if (!has_variants(ctx)) {
    f.reason = "the study has no variants.";
    return;
  }
  const std::vector<VariantRow>& names = ctx.A.variants;
  static constexpr const auto& D = data_files::kVariantsEpsR;
  plot_csv(ctx, f, {D.column("variant"), D.column("eta"), D.column("mean")}, [&](Script& s, const Csv& c) {
    const int v = c.col(D.column("variant")), eta = c.col(D.column("eta")), mean = c.col(D.column("mean")),
              se = c.col(D.column("se"));
    const auto vs = groups(c, v, [&](std::size_t r) { return std::isfinite(c.at(r, mean)); });
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const auto k = static_cast<std::size_t>(vs[i]);
      const std::string name = k < names.size() && !names[k].name.empty() ? names[k].name : std::string("?");
      const std::string style = std::string(k == 0 ? "lw 3 dt 1" : "lw 1.5") + " " +
                                point_style(i, "0.7", k == 0 ? std::string("#000000") : seq_color(i, vs.size()));
      // Key names hold underscores: no enhanced-text subscripts in them.
      s.items.push_back(mean_item(s, eta, mean, se, eq_filter(v, vs[i]), v, style, name) + " noenhanced");
    }
    s.settings
        << "set xlabel \"η\"\nset ylabel \"<ε_R>\"\nset key outside bottom center horizontal maxcols 3 font \",11\"\n"
        << "set bmargin " << 4 + 1.2 * static_cast<double>((vs.size() + 2) / 3) << "   # room for the key\n"
        << "set autoscale xfix\n"
        << "set offsets graph 0.03, graph 0.03, graph 0.1, 0\nset yrange [0:*]\n"
        << "set title \"<ε_R> against η for every variant\"\n";
    return true;
  });
}

}  // namespace fragsim::report_detail
