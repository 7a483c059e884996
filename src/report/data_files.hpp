#pragma once
// The report's data files (report/data/<stem>.csv), each named once with its columns in the
// order they are written: the analysis writes them through these (src/study/analyze.cpp: a
// row of another width does not compile) and the report's figures take their stems from them
// (src/report/figures.cpp) and ask them for the columns they read (a column a file does
// not have does not compile). The names and columns are those of every study folder written
// so far: they are a file format (docs/STUDY.md), read by the report, Python and users.
#include <array>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

namespace fragsim::data_files {

template <std::size_t N>
struct DataFile {
  const char* stem;  ///< data/<stem>.csv; a figure drawn from it shares the stem (.gp, .svg, .png)
  std::array<const char*, N> columns;

  static constexpr std::size_t width = N;
  /// data/<stem>.csv's file name.
  [[nodiscard]] std::string file() const { return std::string(stem) + ".csv"; }
  /// The header line: the columns, comma separated.
  [[nodiscard]] std::string header() const {
    std::string h;
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) h += ',';
      h += columns[i];
    }
    return h;
  }
  /// `name`, checked at compile time to be one of the columns (a figure that reads a column its
  /// file lacks does not build).
  consteval const char* column(std::string_view name) const {
    for (const char* c : columns)
      if (std::string_view(c) == name) return c;
    throw "not a column of this data file";  // not a constant expression: the build fails
  }
};

/// Whether `f` has every column of `names` (for the drawers that several files share).
template <std::size_t N>
consteval bool provides(const DataFile<N>& f, std::initializer_list<std::string_view> names) {
  for (std::string_view n : names) {
    bool found = false;
    for (const char* c : f.columns) found = found || std::string_view(c) == n;
    if (!found) return false;
  }
  return true;
}

template <class... C>
consteval DataFile<sizeof...(C)> data_file(const char* stem, C... columns) {
  return {stem, {columns...}};
}

// The figures' data (figure NN reads figNN_*.csv).
inline constexpr auto kEnergy =
    data_file("fig02_energy", "eta", "E_R_mean", "E_R_se", "E0_minus_ER_mean", "E0_minus_ER_se", "E_0_mean");
/// <eps_R> and, beside it, the share of E_0 not carried away by the fragments' rigid motion,
/// 1 - (K_trans + K_rot)/E_0 (breaking, dissipation and what is left in the bodies).
inline constexpr auto kEpsR =
    data_file("fig03_epsR", "eta", "mean", "se", "one_minus_K_rigid", "one_minus_K_rigid_se");
inline constexpr auto kOrder = data_file("fig04_order", "eta", "mean", "se");
inline constexpr auto kEpsRByR = data_file("fig05_epsR_by_R", "R", "eta", "mean", "se");
inline constexpr auto kFEta = data_file("fig06_F_eta", "eta", "m", "F", "count");
inline constexpr auto kFEtacByR = data_file("fig07_F_etac_by_R", "R", "m", "F", "count");
/// The mean fragment size <M_2/M_1> (M2M1 in the code and the files) against eta, every R.
inline constexpr auto kM2M1ByR = data_file("fig08_M2M1_by_R", "R", "eta", "mean", "se");
inline constexpr auto kMoments = data_file("fig09_moments", "k", "x", "y", "used");
inline constexpr auto kBeta = data_file("fig10_beta", "d", "y", "used");
inline constexpr auto kGamma = data_file("fig11_gamma", "d", "y", "used");
inline constexpr auto kEsEta = data_file("fig14_Es_eta", "R", "eta", "E_per_break", "mean", "se", "E_s_calibration");
inline constexpr auto kEnergySplit =
    data_file("fig15_energy_split", "R", "eta", "E_R", "E_R_se", "K_trans", "K_trans_se", "K_rot", "K_rot_se",
              "K_internal", "K_internal_se", "U_stored", "U_stored_se", "E_diss", "E_diss_se", "ledger_error");
inline constexpr auto kJets =
    data_file("fig16_jets", "R", "eta", "mean", "se", "jet_mass", "jet_mass_se", "jet_fragments");
/// The split of E_0 in four parts that sum to 1 up to the ledger error (means over events):
/// breaking, the fragments' rigid motion, dissipation, and what is left in the bodies
/// (internal vibration and stored elastic energy).
inline constexpr auto kEnergyStack =
    data_file("fig18_energy_stack", "R", "eta", "E_R", "K_rigid", "E_diss", "left", "ledger_error");
inline constexpr auto kVariantsEpsR = data_file("variants_epsR", "variant", "eta", "mean", "se");

/// The data collapse of <M_2/M_1>(eta, R) at its best exponents (the analysis's "critical.collapse"):
/// x = (eta - eta_c) R^(1/nu), y = <M_2/M_1> R^(-gamma/nu), and y's standard error; the points
/// within the collapse's window of each R.
inline constexpr auto kCollapse = data_file("fig19_collapse", "R", "eta", "x_scaled", "y_scaled", "se_scaled");

// The tables' data and the checks.
inline constexpr auto kGridPoints =
    data_file("grid_points", "R", "eta_index", "eta", "events", "capped", "max_rel_error");
inline constexpr auto kTauWindows =
    data_file("tau_windows", "R", "lo_polygons", "hi_cutoff", "m_xi", "m_lo", "m_hi", "tau", "se", "n");
inline constexpr auto kScatterThresholds =
    data_file("scatter_thresholds", "R", "fraction", "threshold", "k", "slope", "se", "n");
inline constexpr auto kLargestFragments =
    data_file("largest_fragments", "variant", "R", "eta_index", "eta", "rank", "events", "mass_fraction",
              "mass_fraction_se", "speed", "speed_se", "spin", "spin_se", "spin_events", "spin_missing", "angle_deg",
              "angle_deg_se");
/// tau from F(m) pooled over the points within half_width of eta_c, every R and width.
inline constexpr auto kTauPooled =
    data_file("tau_pooled", "R", "half_width", "points", "events", "lo_units", "hi_cutoff", "tau", "se", "n");
/// <M_2/M_1> of the percolation twin of each R (an L x L lattice) against the bond-breaking fraction x
/// (its column "mean_size" is the file format of earlier versions, kept as it is).
inline constexpr auto kTwin = data_file("twin", "L", "x", "mean_size", "se", "events");
inline constexpr auto kRefinement =
    data_file("refinement", "variant", "R", "round", "eta_index", "eta", "n_events", "events_stored", "eta_c_epsR",
              "eta_c_epsR_error", "eta_c_M2M1", "eta_c_M2M1_error", "window_lo", "window_hi");

}  // namespace fragsim::data_files
