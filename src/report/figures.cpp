// The table of the report's figures: what write_report draws, in page order.
#include "report/figures.hpp"

#include <utility>

#include "report/data_files.hpp"

namespace fragsim::report_detail {
namespace {

constexpr const char* kEpsRMax = "maximum of ⟨ε<sub>R</sub>⟩";
constexpr const char* kM2M1Max = "maximum of ⟨M<sub>2</sub>/M<sub>1</sub>⟩";

std::string exponent_caption(const Ctx& ctx, const char* what) {
  return std::string(what) + ctx.largest_R_html() +
         ", log-log; filled points are in the fit window, open ones outside it.";
}

// The drawers that several figures share read these columns of each figure's file (a file
// that lost one does not build); the other drawers name their file's columns through it.
using namespace data_files;
static_assert(provides(kEpsR, {"eta", "mean", "se"}) && provides(kOrder, {"eta", "mean", "se"}), "draw_mean");
static_assert(provides(kEpsRByR, {"R", "eta", "mean", "se"}) && provides(kM2M1ByR, {"R", "eta", "mean", "se"}) &&
                  provides(kEsEta, {"R", "eta", "mean", "se"}) && provides(kJets, {"R", "eta", "mean", "se"}),
              "draw_mean_by_R");
static_assert(provides(kBeta, {"d", "y", "used"}) && provides(kGamma, {"d", "y", "used"}), "draw_exponent_fit");

const FigureEntry kFigures[] = {
    {1, "fig01_final", "Final states", draw_final_states, nullptr},
    {2, data_files::kEnergy.stem, "Released and remaining energy", draw_energies, nullptr},
    {3, data_files::kEpsR.stem, "Released fraction",
     [](const Ctx& ctx, Figure& f) {
       draw_mean(ctx, f, "Mean released fraction ⟨ε<sub>R</sub>⟩ = ⟨E<sub>R</sub>/E<sub>0</sub>⟩ against η", "fraction of E_0",
                 {data_files::kEpsR.column("one_minus_K_rigid"), "1 − K_{rigid}/E_0", "1 − K<sub>rigid</sub>/E<sub>0</sub>",
                  "<ε_R> (beam energy at breaking)",
                  "Beside it, dashed, 1 − K<sub>rigid</sub>/E<sub>0</sub>: the share of E<sub>0</sub> that the "
                  "fragments' rigid motion (translation and rotation) does not carry away, which the model of "
                  "breaking as the only sink equates with ε<sub>R</sub>; here relaxation and contacts also dissipate, "
                  "so it is ⟨ε<sub>R</sub>⟩ plus their shares (figure 18 shows the parts). ⟨ε<sub>R</sub>⟩ alone defines "
                  "η<sub>c</sub>.",
                  "<ε_R> and 1 − K_{rigid}/E_0"});
     },
     nullptr},
    {4, data_files::kOrder.stem, "Order parameter",
     [](const Ctx& ctx, Figure& f) {
       draw_mean(ctx, f,
                 "Order parameter ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ (largest fragment of each body, summed, over the "
                 "total mass) against η",
                 "<M_{max}/M_{tot}>");
     },
     nullptr},
    {5, data_files::kEpsRByR.stem, "Released fraction for every R",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f, "⟨ε<sub>R</sub>⟩ against η", "<ε_R>", ctx.etac_reading, kEpsRMax);
     },
     nullptr},
    {6, data_files::kFEta.stem, "Fragment mass distribution at several η", draw_F_eta, nullptr},
    {7, data_files::kFEtacByR.stem, "F(m; η<sub>c</sub>) for every R", draw_F_etac_by_R, nullptr},
    {8, data_files::kM2M1ByR.stem, "Mean fragment size for every R",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f,
                      "Mean fragment size ⟨M<sub>2</sub>/M<sub>1</sub>⟩ (largest fragment of each body excluded) "
                      "against η",
                      "<M_2/M_1>", ctx.etac_m2_reading, kM2M1Max);
     },
     nullptr},
    {9, data_files::kMoments.stem, "Moment scatter", draw_moments, nullptr},
    {10, data_files::kBeta.stem, "The β fit",
     [](const Ctx& ctx, Figure& f) {
       draw_exponent_fit(ctx, f, {&StudyAnalysis::beta, "beta"}, "β", "β", 1.0, "<M_{max}/M_{tot}>",
                         exponent_caption(ctx,
                                          "The β fit: ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ against |η − "
                                          "η<sub>c</sub>| for η &lt; η<sub>c</sub> at "));
     },
     nullptr},
    {11, data_files::kGamma.stem, "The γ fit",
     [](const Ctx& ctx, Figure& f) {
       draw_exponent_fit(ctx, f, {&StudyAnalysis::gamma, "gamma"}, "γ", "γ", -1.0, "<M_2/M_1>",
                         exponent_caption(ctx,
                                          "The γ fit: ⟨M<sub>2</sub>/M<sub>1</sub>⟩ against |η − η<sub>c</sub>| "
                                          "for η &gt; η<sub>c</sub> at "));
     },
     nullptr},
    {14, data_files::kEsEta.stem, "Energy per broken beam against η",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f,
                      "Mean energy per broken beam E<sub>R</sub>/N<sub>broken</sub> (the E<sub>s</sub> of each grid "
                      "point) against η; the study's E<sub>s</sub>, from its calibration, is " +
                          fmt_num(ctx.A.E_s_calibration, 4, Style::html) +
                          " erg and fixes the η axis whatever this curve does",
                      "E_R / N_{broken} (erg)", ctx.etac_reading, kEpsRMax);
     },
     nullptr},
    {15, data_files::kEnergySplit.stem, "Where the impact energy went", draw_energy_split, nullptr},
    {16, data_files::kJets.stem, "Jets",
     [](const Ctx& ctx, Figure& f) {
       draw_mean_by_R(ctx, f,
                      "Share of E<sub>0</sub> carried by jets, fragments faster than 2 v<sub>0</sub> in the "
                      "centre-of-mass frame (their whole kinetic energy over E<sub>0</sub>), against η",
                      "jet kinetic energy / E_0", ctx.etac_reading, kEpsRMax);
     },
     nullptr},
    {17, data_files::kVariantsEpsR.stem, "Released fraction for every variant", draw_variants, has_variants},
    {18, data_files::kEnergyStack.stem, "Where E<sub>0</sub> went, for every R", draw_energy_stack, nullptr},
    {19, data_files::kCollapse.stem, "The data collapse", draw_collapse, has_critical},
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
