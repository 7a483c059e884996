#pragma once
// The figures of the report, driven by one table (figures.cpp): each entry gives a
// figure's number, file stem and title and the function that draws it, in page order.
// The drawing functions, by kind: the pictures of figure 1 (fig_pictures.cpp), means
// against eta (fig_curves.cpp), mass distributions and fits (fig_fits.cpp).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "report/data.hpp"
#include "report/figure.hpp"

namespace fragsim::report_detail {

struct FigureEntry {
  int number;
  const char* name;                   ///< file stem: data/<name>.csv, <name>.gp, .svg, .png
  const char* title;                  ///< short heading (HTML)
  void (*draw)(const Ctx&, Figure&);  ///< sets the caption, notes, status and files
  bool (*wanted)(const Ctx&);         ///< whether the figure is on the page; nullptr: always
};

/// The figures in page order.
std::span<const FigureEntry> figure_table();

/// Draws every wanted figure of the table, in its order.
std::vector<Figure> draw_figures(const Ctx& ctx);

// ---- fig_pictures.cpp

/// Figure 1: the final-state pictures of one R copied into the report.
void draw_final_states(const Ctx& ctx, Figure& f);

// ---- fig_curves.cpp

/// Figure 2: E_R, E_0 - E_R and E_0 against eta, with the E_s and E_b lines; log energy axis.
void draw_energies(const Ctx& ctx, Figure& f);

/// A second mean drawn beside the first on the same axes: its column (and column_se) in the figure's file.
struct Beside {
  const char* column = nullptr;      ///< nullptr: none
  const char* title = "";            ///< its key (gnuplot)
  const char* title_html = "";       ///< its name in a note
  const char* mean_title = "";       ///< the key of the first curve when there are two
  const char* caption = "";          ///< the caption's sentence on it
  const char* plot_title = "";       ///< the plot's title (gnuplot) before " against η"
};

/// One mean against eta at the largest R, eta_c marked (figures 3 and 4), with `beside` drawn next to it.
void draw_mean(const Ctx& ctx, Figure& f, const std::string& caption, const std::string& ylabel,
               const Beside& beside = {});

/// Figure 18: the split of E_0 in four parts, stacked, a group of bars per R.
void draw_energy_stack(const Ctx& ctx, Figure& f);

/// One mean against eta, a curve per R, `etac` (estimated by `etac_how`) marked when it is measured (figures 5,
/// 8, 14, 16).
void draw_mean_by_R(const Ctx& ctx, Figure& f, const std::string& caption, const std::string& ylabel,
                    const Reading& etac, const char* etac_how);

/// Figure 15: where E_0 went, at the largest R.
void draw_energy_split(const Ctx& ctx, Figure& f);

/// Figure 17: <eps_R> of every variant of [study.vary].
void draw_variants(const Ctx& ctx, Figure& f);

/// Whether the study has variants (at least two).
bool has_variants(const Ctx& ctx);

// ---- fig_fits.cpp

/// Whether the analysis has the member "critical" (the critical point across sizes).
bool has_critical(const Ctx& ctx);

/// Figure 19: the data collapse of <M_2/M_1>(eta, R) at its best exponents.
void draw_collapse(const Ctx& ctx, Figure& f);

/// Figure 6: F(m; eta) at the largest R, below and above eta_c; log-log.
void draw_F_eta(const Ctx& ctx, Figure& f);

/// Figure 7: F(m; eta_c) for every R, with the tau fit; log-log.
void draw_F_etac_by_R(const Ctx& ctx, Figure& f);

/// Figure 9: the moment scatter with its fitted lines; log-log.
void draw_moments(const Ctx& ctx, Figure& f);

/// An exponent fit against |eta - eta_c| (figures 10 and 11): the fit of analysis.json
/// member `which`, drawn as exp(b) x^(sign * value); log-log.
/// An exponent fit of the analysis: its member and its name in messages.
struct ExponentOf {
  EstimateJson StudyAnalysis::*member;
  const char* name;
};
void draw_exponent_fit(const Ctx& ctx, Figure& f, ExponentOf which, const std::string& sym_html,
                       const std::string& sym_gp, double sign, const std::string& ylabel, const std::string& caption);

}  // namespace fragsim::report_detail
