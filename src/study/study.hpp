#pragma once
// A study (STUDY.md section 1): a grid of radii x control values x events with one
// material and lattice, plus the E_s calibration and the damage-threshold search.
// A study file is a run configuration (sections [lattice], [material], [run] and the
// keys b and gap_rel of [collision]) plus a [study] section.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fragsim/base/params.hpp"
#include "fragsim/study/study.hpp"

namespace fragsim {

/// One configuration of a study's [study.vary] axis: the base configuration with some
/// keys changed. Variant 0 of every study is the base itself.
struct Variant {
  std::string name = "base";               ///< "base", or "section.key = value"
  std::vector<std::string> overrides;      ///< "section.key=value" in TOML syntax (apply_overrides)
};

/// The material's calibration point (STUDY.md section 1, revision 2): E_s is measured at
/// this eta, for every study of the material, and then fixes the eta axis.
inline constexpr double kCalibrationEta = 1.0;

/// [study.refine] (STUDY.md section 1, revision 3): after the coarse grid is stored, per
/// variant and R, eta points at `spacing` across the window that holds both estimates of
/// eta_c (the maxima of <eps_R> and <M_2/M_1>, each +- its bootstrap error), widened by
/// half_width on each side and clipped to the coarse grid's range; n_events events each.
/// Round 2 repeats it with the estimates of the coarse and round-1 points.
struct RefineDef {
  double spacing = 0.02;     ///< distance of the added points; they lie on k * spacing (unit: -, 0 < spacing < 1)
  double half_width = 0.02;  ///< margin added on each side of the window (unit: -, 0 <= half_width < 1)
  int n_events = 10;         ///< events per added point (unit: -, >= 1)
  int rounds = 1;            ///< refinement rounds (unit: -, 1 or 2)
  int max_points = 25;       ///< most points added per R and round, those nearest the window's centre (unit: -, 1 to 1000)
};

/// The eta_index of the added point eta = k * spacing: kRefineIndexBase + k (so that an index
/// names its point at every R, and never meets a coarse grid index, which is below it).
inline constexpr int kRefineIndexBase = 100000;

struct StudyDef {
  std::string name = "study";          ///< used for the default output folder
  std::vector<double> radii{10.0};     ///< disc radii, both discs equal (unit: cm, each > 0)
  std::vector<double> eta;             ///< control values, strictly increasing (unit: -, > 0)
  std::vector<double> v0;              ///< or impact speeds instead of eta, strictly increasing (unit: cm/s, > 0)
  int n_events = 3;                    ///< events per (R, eta) (unit: -, >= 1)
  /// Or events per grid value, parallel to eta (or v0): n_events = [3, 8, 8, 3] in the file,
  /// for more events near the transition. Empty: n_events at every value.
  std::vector<int> n_events_at;
  std::uint64_t seed = 1;              ///< event j of every grid point has seed + j (unit: -, >= 0)
  int calibration_events = 3;          ///< events of the E_s calibration at calibration_radius() (unit: -, >= 1)
  double calibration_eta = kCalibrationEta;  ///< eta of the calibration, at the prior E_s (unit: -, > 0)
  /// Radius of the calibration events (unit: cm, > 0); 0, the default, means the largest of radii.
  double calibration_R = 0.0;
  [[nodiscard]] double calibration_radius() const { return calibration_R > 0.0 ? calibration_R : radii.back(); }
  int threshold_events = 3;            ///< events per R of the damage-threshold search (unit: -, >= 0; 0 means skip)
  double threshold_tol = 0.02;         ///< relative tolerance on v0 of the bisection (unit: -, 0 < tol < 1)
  std::vector<double> picture_eta{0.09, 0.2, 0.3, 0.5};  ///< final-state pictures at R = picture_R (unit: -)
  double picture_R = 20.0;             ///< radius of the pictures; the nearest study radius is used (unit: cm)
  RunConfig base;                      ///< material, lattice, run settings; collision R, v0, seed set per event
  /// [study.vary]: variant 0 is the base; then one variant per value of each varied key,
  /// one key at a time, keys in alphabetical order. Each has its own calibration and eta axis.
  std::vector<Variant> variants{Variant{}};
  /// [study.refine]; empty: the study runs its coarse grid only.
  std::optional<RefineDef> refine;

  /// The run configuration of a variant (the base with its overrides applied).
  [[nodiscard]] RunConfig variant_config(int variant) const;

  [[nodiscard]] bool in_v0() const { return !v0.empty(); }
  [[nodiscard]] std::size_t n_values() const { return in_v0() ? v0.size() : eta.size(); }
  /// Events at grid value i.
  [[nodiscard]] int events_at(std::size_t i) const { return n_events_at.empty() ? n_events : n_events_at.at(i); }
  [[nodiscard]] std::size_t n_grid_events() const {
    std::size_t per_R = 0;
    for (std::size_t i = 0; i < n_values(); ++i) per_R += static_cast<std::size_t>(events_at(i));
    return variants.size() * radii.size() * per_R;
  }
};

/// Parses a study file; errors are ConfigError naming the key, value and range.
StudyDef parse_study(const std::string& toml_text, const std::string& origin);
StudyDef load_study(const std::filesystem::path& path);
/// The built-in presets: "quick", "sizes", "critical", "paper", "sensitivity", "offcentre" and
/// "unequal" (STUDY.md section 8).
/// Unknown: ConfigError.
StudyDef study_preset(const std::string& name);
// study_preset_names() is declared in fragsim/study/study.hpp.
/// The study as TOML text (every key, after defaults); parse_study reads it back.
std::string study_to_toml(const StudyDef& s);
/// Hash of the canonical TOML text without its comments and blank lines (64-bit FNV-1a,
/// hex): identifies the study in its store. Values change it; key descriptions do not.
std::string study_hash(const StudyDef& s);
/// The hash of TOML text as study_hash takes it: without comments and blank lines.
std::string values_hash(const std::string& toml_text);

/// The prior guess of E_s (unit: erg) that sets the calibration speeds: 1.4e6 erg, the
/// measured value of the default material at a = 1 cm, h = 1 cm, scaled with Y_b h a^2.
double prior_E_s(const RunConfig& cfg);

}  // namespace fragsim
