// The table of the report's figures: what write_report draws, in page order.
#include "io/report/figures.hpp"

#include <utility>

namespace fragsim::report_detail {
namespace {

constexpr const char* kEpsRMax = "maximum of ⟨ε<sub>R</sub>⟩";
constexpr const char* kM2M1Max = "maximum of ⟨M<sub>2</sub>/M<sub>1</sub>⟩";

std::string exponent_caption(const Ctx& ctx, const char* what) {
  return std::string(what) + ctx.largest_R_html() +
         ", log-log; filled points are in the fit window, open ones outside it.";
}

const FigureEntry kFigures[] = {
    {1, "fig01_final", "Final states", draw_final_states, nullptr},
    {2, "fig02_energy", "Released and remaining energy", draw_energies, nullptr},
    {3, "fig03_epsR", "Released fraction",
     [](const Ctx& ctx, Figure& f) {
       draw_mean(ctx, f, "Mean released fraction ⟨ε<sub>R</sub>⟩ = ⟨E<sub>R</sub>/E<sub>0</sub>⟩ against η", "<ε_R>");
     },
     nullptr},
    {4, "fig04_order", "Order parameter",
     [](const Ctx& ctx, Figure& f) {
       draw_mean(ctx, f,
                 "Order parameter ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ (largest fragment of each body, summed, over the "
                 "total mass) against η",
                 "<M_{max}/M_{tot}>");
     },
     nullptr},
    {5, "fig05_epsR_by_R", "Released fraction for every R",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f, "⟨ε<sub>R</sub>⟩ against η", "<ε_R>", ctx.etac_reading, kEpsRMax);
     },
     nullptr},
    {6, "fig06_F_eta", "Fragment mass distribution at several η", draw_F_eta, nullptr},
    {7, "fig07_F_etac_by_R", "F(m; η<sub>c</sub>) for every R", draw_F_etac_by_R, nullptr},
    {8, "fig08_M2M1_by_R", "Mean fragment size for every R",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f,
                      "Mean fragment size ⟨M<sub>2</sub>/M<sub>1</sub>⟩ (largest fragment of each body excluded) "
                      "against η",
                      "<M_2/M_1>", ctx.etac_m2_reading, kM2M1Max);
     },
     nullptr},
    {9, "fig09_moments", "Moment scatter", draw_moments, nullptr},
    {10, "fig10_beta", "The β fit",
     [](const Ctx& ctx, Figure& f) {
       draw_exponent_fit(ctx, f, "beta", "β", "β", 1.0, "<M_{max}/M_{tot}>",
                         exponent_caption(ctx,
                                          "The β fit: ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ against |η − "
                                          "η<sub>c</sub>| for η &lt; η<sub>c</sub> at "));
     },
     nullptr},
    {11, "fig11_gamma", "The γ fit",
     [](const Ctx& ctx, Figure& f) {
       draw_exponent_fit(ctx, f, "gamma", "γ", "γ", -1.0, "<M_2/M_1>",
                         exponent_caption(ctx,
                                          "The γ fit: ⟨M<sub>2</sub>/M<sub>1</sub>⟩ against |η − η<sub>c</sub>| "
                                          "for η &gt; η<sub>c</sub> at "));
     },
     nullptr},
    {14, "fig14_Es_eta", "Energy per broken beam against η",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f,
                      "Mean energy per broken beam E<sub>R</sub>/N<sub>broken</sub> (the E<sub>s</sub> of each grid "
                      "point) against η; the study's E<sub>s</sub>, from its calibration, is " +
                          fmt_num(num(ctx.a, "E_s_calibration"), 4, Style::html) +
                          " erg and fixes the η axis whatever this curve does",
                      "E_R / N_{broken} (erg)", ctx.etac_reading, kEpsRMax);
     },
     nullptr},
    {15, "fig15_energy_split", "Where the impact energy went", draw_energy_split, nullptr},
    {16, "fig16_jets", "Jets",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f,
                      "Share of E<sub>0</sub> carried by jets, fragments faster than 2 v<sub>0</sub> in the "
                      "centre-of-mass frame (their whole kinetic energy over E<sub>0</sub>), against η",
                      "jet kinetic energy / E_0", ctx.etac_reading, kEpsRMax);
     },
     nullptr},
    {17, "variants_epsR", "Released fraction for every variant", draw_variants, has_variants},
};

}  // namespace

std::span<const FigureEntry> figure_table() { return kFigures; }

std::vector<Figure> draw_figures(const Ctx& ctx) {
  std::vector<Figure> figs;
  for (const FigureEntry& e : figure_table()) {
    if (e.wanted != nullptr && !e.wanted(ctx)) continue;
    Figure f;
    f.number = e.number;
    f.name = e.name;
    f.title = e.title;
    e.draw(ctx, f);
    figs.push_back(std::move(f));
  }
  return figs;
}

}  // namespace fragsim::report_detail
