// analysis.json from and into StudyAnalysis (fragsim/analysis/study_analysis.hpp): one table
// of fields per record, read by the writer and the reader alike.
#include "fragsim/analysis/study_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <type_traits>

namespace fragsim {

namespace {

using json = nlohmann::json;

/// One member of a record of analysis.json: its key (none for a record whose members are written
/// into its parent's object) and how it is written into, and read and erased from, the record's object.
template <class Record>
struct Field {
  const char* key;
  void (*write)(const char* key, const Record& r, json& obj);
  void (*read)(const char* key, json& obj, Record& r);
};

template <class Record>
using Table = std::span<const Field<Record>>;

template <class T>
struct Tag {};

// The table of every record that nests in another (defined below, after the tables).
#define FRAGSIM_RECORD(R) Table<R> table(Tag<R>);
FRAGSIM_RECORD(ThresholdRow)
FRAGSIM_RECORD(RadiusRow)
FRAGSIM_RECORD(GridPointRow)
FRAGSIM_RECORD(RunLengthRow)
FRAGSIM_RECORD(PeakScaling)
FRAGSIM_RECORD(Extrapolation)
FRAGSIM_RECORD(EtaCExtrapolation)
FRAGSIM_RECORD(Moments)
FRAGSIM_RECORD(MomentThresholdRow)
FRAGSIM_RECORD(ScalingRow)
FRAGSIM_RECORD(VariantAtLargestR)
FRAGSIM_RECORD(VariantRow)
FRAGSIM_RECORD(LargestFragmentRow)
FRAGSIM_RECORD(RefinePointRow)
FRAGSIM_RECORD(RefineRoundRow)
FRAGSIM_RECORD(Refinement)
FRAGSIM_RECORD(CollapseExact)
FRAGSIM_RECORD(Collapse)
FRAGSIM_RECORD(TauScanRow)
FRAGSIM_RECORD(PooledTauRow)
FRAGSIM_RECORD(AtShiftedEtaC)
FRAGSIM_RECORD(CriticalRadiusRow)
FRAGSIM_RECORD(TwinEstimates)
FRAGSIM_RECORD(TwinExact)
FRAGSIM_RECORD(TwinRoundRow)
FRAGSIM_RECORD(TwinMeasured)
FRAGSIM_RECORD(TwinRow)
FRAGSIM_RECORD(Critical)
#undef FRAGSIM_RECORD

// ---- the writer: NaN, an empty count and an empty text are null; an empty Absent is left out.

json value_json(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json value_json(const Count& n) { return n ? json(*n) : json(nullptr); }
json value_json(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }
json value_json(const json& e) { return e; }  // an estimate or an echoed section, as it is
json value_json(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(value_json(x));
  return a;
}
template <class T>
json value_json(const std::vector<T>& rows);
template <class T>
json value_json(const std::optional<T>& o);

template <class Record>
void write_fields(const Record& r, Table<Record> fields, json& obj) {
  for (const Field<Record>& f : fields) f.write(f.key, r, obj);
}
/// A record: an object of its table's members.
template <class Record>
json value_json(const Record& r) {
  json j = json::object();
  write_fields(r, table(Tag<Record>{}), j);
  return j;
}
template <class T>
json value_json(const std::vector<T>& rows) {
  json a = json::array();
  for (const T& r : rows) a.push_back(value_json(r));
  return a;
}
template <class T>
json value_json(const std::optional<T>& o) {
  return o ? value_json(*o) : json(nullptr);
}

template <class T>
void put(const char* key, const T& v, json& obj) {
  obj[key] = value_json(v);
}
template <class T>
void put(const char* key, const Absent<T>& v, json& obj) {
  if (v) obj[key] = value_json(*v);
}

// ---- the reader: absent and null are NaN (an empty count, text or list, an empty optional); a
// value of another JSON type is an error that names the key.

[[noreturn]] void wrong_type(const char* key, const char* want, const json& v) {
  throw std::runtime_error("analysis.json: \"" + std::string(key) + "\" is " + v.dump() + ", not " + want +
                           " (the file is damaged or of another program: run fragsim analyze again)");
}

void read_value(const char* key, const json& v, double& x) {
  if (v.is_null()) return;
  if (!v.is_number()) wrong_type(key, "a number", v);
  x = v.get<double>();
}
void read_value(const char* key, const json& v, Count& n) {
  if (v.is_null()) return;
  if (v.is_number_integer()) {
    n = v.get<std::int64_t>();
    return;
  }
  // a count written as a whole float (3.0) by another writer is still that count
  const double d = v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  if (!(std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15)) wrong_type(key, "a whole number", v);
  n = static_cast<std::int64_t>(d);
}
void read_value(const char* key, const json& v, std::string& s) {
  if (v.is_null()) return;
  if (!v.is_string()) wrong_type(key, "a text", v);
  s = v.get<std::string>();
}
void read_value(const char* key, const json& v, json& e) {
  if (!(v.is_null() || v.is_object() || v.is_array() || v.is_number()))
    wrong_type(key, "an estimate or a section (an object, a [value, error] pair or a number)", v);
  e = v;
}
void read_value(const char* key, const json& v, std::vector<double>& out) {
  if (v.is_null()) return;
  if (!v.is_array()) wrong_type(key, "a list of numbers", v);
  for (const json& x : v) {
    double d = std::numeric_limits<double>::quiet_NaN();
    read_value(key, x, d);
    out.push_back(d);
  }
}
template <class T>
void read_value(const char* key, const json& v, std::vector<T>& rows);
template <class T>
void read_value(const char* key, const json& v, std::optional<T>& o);

/// Reads the fields of the table from obj and erases their keys from it.
template <class Record>
void read_fields(json& obj, Record& r, Table<Record> fields) {
  for (const Field<Record>& f : fields) f.read(f.key, obj, r);
}
/// A record: the members its table names (others are dropped).
template <class Record>
void read_value(const char* key, const json& v, Record& r) {
  if (v.is_null()) return;
  if (!v.is_object()) wrong_type(key, "an object", v);
  json obj = v;
  read_fields(obj, r, table(Tag<Record>{}));
}
template <class T>
void read_value(const char* key, const json& v, std::vector<T>& rows) {
  if (v.is_null()) return;
  if (!v.is_array()) wrong_type(key, "a list", v);
  for (const json& x : v) read_value(key, x, rows.emplace_back());
}
template <class T>
void read_value(const char* key, const json& v, std::optional<T>& o) {
  o.reset();
  if (!v.is_null()) read_value(key, v, o.emplace());
}

template <class T>
void take(const char* key, json& obj, T& out) {
  const auto it = obj.find(key);
  if (it == obj.end()) return;
  read_value(key, *it, out);
  obj.erase(it);
}
template <class T>
void take(const char* key, json& obj, Absent<T>& out) {
  const auto it = obj.find(key);
  if (it == obj.end()) return;
  read_value(key, *it, out.emplace());
  obj.erase(it);
}

// ---- the fields

template <class Record, auto M>
void write_member(const char* key, const Record& r, json& obj) {
  put(key, r.*M, obj);
}
template <class Record, auto M>
void read_member(const char* key, json& obj, Record& r) {
  take(key, obj, r.*M);
}
template <class Record, auto M>
constexpr Field<Record> field(const char* key) {
  return {key, &write_member<Record, M>, &read_member<Record, M>};
}

/// An optional record whose members are written into its parent's object (a variant's members at its
/// largest R, a twin's measurements): present when any of them is.
template <class Record, auto M>
void write_flat(const char*, const Record& r, json& obj) {
  if (const auto& o = r.*M) write_fields(*o, table(Tag<std::remove_cvref_t<decltype(*o)>>{}), obj);
}
template <class Record, auto M>
void read_flat(const char*, json& obj, Record& r) {
  auto& o = r.*M;
  using Sub = typename std::remove_cvref_t<decltype(o)>::value_type;
  const Table<Sub> fields = table(Tag<Sub>{});
  if (std::none_of(fields.begin(), fields.end(), [&](const Field<Sub>& f) { return obj.contains(f.key); })) return;
  read_fields(obj, o.emplace(), fields);
}
template <class Record, auto M>
constexpr Field<Record> flat() {
  return {nullptr, &write_flat<Record, M>, &read_flat<Record, M>};
}

#define F(R, m) field<R, &R::m>(#m)
#define FK(R, m, key) field<R, &R::m>(key)

constexpr Field<ThresholdRow> kThresholdFields[] = {
    F(ThresholdRow, R), F(ThresholdRow, E_d), F(ThresholdRow, E_d_error), F(ThresholdRow, N_c),
    F(ThresholdRow, eta_0), F(ThresholdRow, eta_0_error), F(ThresholdRow, n),
};

constexpr Field<RadiusRow> kRadiusFields[] = {
    F(RadiusRow, R),
    F(RadiusRow, eta_c_epsR),
    F(RadiusRow, eta_c_M2M1),
    F(RadiusRow, epsR_max),
    F(RadiusRow, M2M1_peak_height),
    F(RadiusRow, M2M1_peak_width),
    F(RadiusRow, tau),
    F(RadiusRow, tau_eta),
    F(RadiusRow, order_at_eta_c),
    F(RadiusRow, unit_mass),
    F(RadiusRow, tau_cutoff_mass),
    F(RadiusRow, scatter_threshold),
};

constexpr Field<GridPointRow> kGridPointFields[] = {
    F(GridPointRow, R),      F(GridPointRow, eta_index), F(GridPointRow, eta),
    F(GridPointRow, events), F(GridPointRow, capped),    F(GridPointRow, max_rel_error),
};

constexpr Field<RunLengthRow> kRunLengthFields[] = {
    F(RunLengthRow, R),      F(RunLengthRow, events),
    F(RunLengthRow, capped), F(RunLengthRow, median_wave_crossings),
    F(RunLengthRow, median_steps),
};

constexpr Field<PeakScaling> kPeakScalingFields[] = {
    FK(PeakScaling, height, "log_height_vs_log_R"),
    FK(PeakScaling, width, "log_width_vs_log_R"),
};

constexpr Field<Extrapolation> kExtrapolationFields[] = {
    FK(Extrapolation, inv_R, "1/R"),
    FK(Extrapolation, inv_R34, "R^-3/4"),
};

constexpr Field<EtaCExtrapolation> kEtaCExtrapolationFields[] = {
    F(EtaCExtrapolation, epsR),
    F(EtaCExtrapolation, M2M1),
};

constexpr Field<Moments> kMomentsFields[] = {FK(Moments, mu3, "3"), FK(Moments, mu5, "5")};

constexpr Field<MomentThresholdRow> kMomentThresholdFields[] = {
    F(MomentThresholdRow, fraction), F(MomentThresholdRow, threshold), F(MomentThresholdRow, mu3_mu2),
    F(MomentThresholdRow, mu5_mu2),  F(MomentThresholdRow, n),
};

constexpr Field<ScalingRow> kScalingFields[] = {
    F(ScalingRow, from), F(ScalingRow, derived), F(ScalingRow, sigma), F(ScalingRow, tau),
    F(ScalingRow, beta), F(ScalingRow, gamma),   F(ScalingRow, alpha), F(ScalingRow, deviation),
};

constexpr Field<VariantAtLargestR> kVariantAtLargestRFields[] = {
    F(VariantAtLargestR, R),
    F(VariantAtLargestR, eta_0),
    F(VariantAtLargestR, eta_c_epsR),
    F(VariantAtLargestR, eta_c_M2M1),
    F(VariantAtLargestR, epsR_max),
    F(VariantAtLargestR, order_at_eta_c),
    FK(VariantAtLargestR, order_at_1_5, "order_at_1.5"),
    F(VariantAtLargestR, tau),
    F(VariantAtLargestR, jet_fraction_at_1),
    F(VariantAtLargestR, bending_share),
    F(VariantAtLargestR, compression_share),
    F(VariantAtLargestR, capped),
};

constexpr Field<VariantRow> kVariantFields[] = {
    F(VariantRow, index), F(VariantRow, name), F(VariantRow, events), F(VariantRow, E_s),
    flat<VariantRow, &VariantRow::at_largest_R>(),
};

constexpr Field<LargestFragmentRow> kLargestFragmentFields[] = {
    F(LargestFragmentRow, variant),     F(LargestFragmentRow, R),
    F(LargestFragmentRow, eta_index),   F(LargestFragmentRow, eta),
    F(LargestFragmentRow, rank),        F(LargestFragmentRow, events),
    F(LargestFragmentRow, mass_fraction), F(LargestFragmentRow, speed),
    F(LargestFragmentRow, spin),        F(LargestFragmentRow, spin_events),
    F(LargestFragmentRow, spin_missing), F(LargestFragmentRow, angle_deg),
};

constexpr Field<RefinePointRow> kRefinePointFields[] = {
    F(RefinePointRow, eta_index), F(RefinePointRow, eta), F(RefinePointRow, n_events), F(RefinePointRow, events_stored),
};

constexpr Field<RefineRoundRow> kRefineRoundFields[] = {
    F(RefineRoundRow, variant),    F(RefineRoundRow, variant_name), F(RefineRoundRow, R),
    F(RefineRoundRow, round),      F(RefineRoundRow, eta_c_epsR),   F(RefineRoundRow, eta_c_M2M1),
    F(RefineRoundRow, window),     F(RefineRoundRow, points),       F(RefineRoundRow, present),
    F(RefineRoundRow, reason),
};

constexpr Field<Refinement> kRefinementFields[] = {
    F(Refinement, spacing), F(Refinement, half_width), F(Refinement, n_events),
    F(Refinement, rounds),  F(Refinement, max_points), F(Refinement, planned),
};

constexpr Field<CollapseExact> kCollapseExactFields[] = {
    F(CollapseExact, inv_nu), F(CollapseExact, gamma_over_nu), F(CollapseExact, x_c),
};

constexpr Field<Collapse> kCollapseFields[] = {
    F(Collapse, quality_S),     F(Collapse, points), F(Collapse, rule),   F(Collapse, eta_c),
    F(Collapse, gamma_over_nu), F(Collapse, inv_nu), F(Collapse, reason), F(Collapse, exact),
};

constexpr Field<TauScanRow> kTauScanFields[] = {F(TauScanRow, lo_units), F(TauScanRow, hi_cutoff), F(TauScanRow, tau)};

constexpr Field<PooledTauRow> kPooledTauFields[] = {
    F(PooledTauRow, half_width),  F(PooledTauRow, points), F(PooledTauRow, events),
    F(PooledTauRow, cutoff_mass), F(PooledTauRow, tau),    F(PooledTauRow, window_scan),
};

constexpr Field<AtShiftedEtaC> kAtShiftedEtaCFields[] = {
    F(AtShiftedEtaC, eta_c_minus), F(AtShiftedEtaC, eta_c), F(AtShiftedEtaC, eta_c_plus),
};

constexpr Field<CriticalRadiusRow> kCriticalRadiusFields[] = {
    F(CriticalRadiusRow, R),           F(CriticalRadiusRow, eta_c), F(CriticalRadiusRow, tau_pooled),
    F(CriticalRadiusRow, eta_c_shift), F(CriticalRadiusRow, beta),  F(CriticalRadiusRow, gamma),
};

constexpr Field<TwinEstimates> kTwinEstimatesFields[] = {
    F(TwinEstimates, x_c),   F(TwinEstimates, tau),     F(TwinEstimates, beta),
    F(TwinEstimates, gamma), F(TwinEstimates, mu3_mu2), F(TwinEstimates, mu5_mu2),
};

constexpr Field<TwinExact> kTwinExactFields[] = {
    F(TwinExact, x_c), F(TwinExact, tau), F(TwinExact, beta), F(TwinExact, gamma), F(TwinExact, mu3_mu2),
    F(TwinExact, mu5_mu2),
};

constexpr Field<TwinRoundRow> kTwinRoundFields[] = {
    F(TwinRoundRow, round), F(TwinRoundRow, x_c), F(TwinRoundRow, x_c_error), F(TwinRoundRow, window),
    F(TwinRoundRow, added),
};

constexpr Field<TwinMeasured> kTwinMeasuredFields[] = {
    F(TwinMeasured, L),     F(TwinMeasured, sites),   F(TwinMeasured, polygons_per_disc),
    F(TwinMeasured, points), F(TwinMeasured, rounds), F(TwinMeasured, x_c),
    F(TwinMeasured, tau),   F(TwinMeasured, beta),    F(TwinMeasured, gamma),
    F(TwinMeasured, mu3_mu2), F(TwinMeasured, mu5_mu2), F(TwinMeasured, bias),
    F(TwinMeasured, exact),
};

constexpr Field<TwinRow> kTwinFields[] = {
    F(TwinRow, R),
    F(TwinRow, reason),
    flat<TwinRow, &TwinRow::measured>(),
};

constexpr Field<Critical> kCriticalFields[] = {
    F(Critical, spacing), F(Critical, collapse), F(Critical, eta_c_inf),
    F(Critical, by_R),    F(Critical, twin),     F(Critical, twin_collapse),
};

constexpr Field<StudyAnalysis> kStudyFields[] = {
    F(StudyAnalysis, study),
    F(StudyAnalysis, code_version),
    F(StudyAnalysis, configuration),
    F(StudyAnalysis, events),
    F(StudyAnalysis, grid_events),
    F(StudyAnalysis, cpu_seconds),
    F(StudyAnalysis, radii),
    F(StudyAnalysis, material),
    F(StudyAnalysis, lattice),
    F(StudyAnalysis, windows),
    F(StudyAnalysis, E_s_calibration),
    F(StudyAnalysis, calibration_eta),
    F(StudyAnalysis, calibration_R),
    F(StudyAnalysis, E_s),
    F(StudyAnalysis, E_s_pooled),
    F(StudyAnalysis, E_s_pooled_relative_change),
    F(StudyAnalysis, E_b),
    F(StudyAnalysis, v0_range),
    F(StudyAnalysis, threshold),
    F(StudyAnalysis, eta_c_by_R),
    F(StudyAnalysis, eta_c_epsR),
    F(StudyAnalysis, eta_c_M2M1),
    F(StudyAnalysis, eta_c_used),
    F(StudyAnalysis, beta),
    F(StudyAnalysis, gamma),
    F(StudyAnalysis, tau),
    F(StudyAnalysis, tau_eta),
    F(StudyAnalysis, tau_cutoff_mass),
    F(StudyAnalysis, unit_mass),
    F(StudyAnalysis, tau_windows),
    F(StudyAnalysis, moments),
    F(StudyAnalysis, moment_thresholds),
    F(StudyAnalysis, scaling),
    F(StudyAnalysis, eta_c_extrapolation),
    F(StudyAnalysis, M2M1_peak_scaling),
    F(StudyAnalysis, critical),
    F(StudyAnalysis, variants),
    F(StudyAnalysis, largest_fragments),
    F(StudyAnalysis, largest_fragments_events_without_spin),
    F(StudyAnalysis, refinement),
    F(StudyAnalysis, grid_points),
    F(StudyAnalysis, run_length),
    F(StudyAnalysis, capped_events),
    F(StudyAnalysis, capped_calibration_events),
};

#undef F
#undef FK

#define FRAGSIM_TABLE(R, fields) \
  Table<R> table(Tag<R>) { return fields; }
FRAGSIM_TABLE(ThresholdRow, kThresholdFields)
FRAGSIM_TABLE(RadiusRow, kRadiusFields)
FRAGSIM_TABLE(GridPointRow, kGridPointFields)
FRAGSIM_TABLE(RunLengthRow, kRunLengthFields)
FRAGSIM_TABLE(PeakScaling, kPeakScalingFields)
FRAGSIM_TABLE(Extrapolation, kExtrapolationFields)
FRAGSIM_TABLE(EtaCExtrapolation, kEtaCExtrapolationFields)
FRAGSIM_TABLE(Moments, kMomentsFields)
FRAGSIM_TABLE(MomentThresholdRow, kMomentThresholdFields)
FRAGSIM_TABLE(ScalingRow, kScalingFields)
FRAGSIM_TABLE(VariantAtLargestR, kVariantAtLargestRFields)
FRAGSIM_TABLE(VariantRow, kVariantFields)
FRAGSIM_TABLE(LargestFragmentRow, kLargestFragmentFields)
FRAGSIM_TABLE(RefinePointRow, kRefinePointFields)
FRAGSIM_TABLE(RefineRoundRow, kRefineRoundFields)
FRAGSIM_TABLE(Refinement, kRefinementFields)
FRAGSIM_TABLE(CollapseExact, kCollapseExactFields)
FRAGSIM_TABLE(Collapse, kCollapseFields)
FRAGSIM_TABLE(TauScanRow, kTauScanFields)
FRAGSIM_TABLE(PooledTauRow, kPooledTauFields)
FRAGSIM_TABLE(AtShiftedEtaC, kAtShiftedEtaCFields)
FRAGSIM_TABLE(CriticalRadiusRow, kCriticalRadiusFields)
FRAGSIM_TABLE(TwinEstimates, kTwinEstimatesFields)
FRAGSIM_TABLE(TwinExact, kTwinExactFields)
FRAGSIM_TABLE(TwinRoundRow, kTwinRoundFields)
FRAGSIM_TABLE(TwinMeasured, kTwinMeasuredFields)
FRAGSIM_TABLE(TwinRow, kTwinFields)
FRAGSIM_TABLE(Critical, kCriticalFields)
#undef FRAGSIM_TABLE

}  // namespace

json analysis_json(const StudyAnalysis& a) {
  json j = a.rest;
  write_fields(a, Table<StudyAnalysis>(kStudyFields), j);
  return j;
}

StudyAnalysis study_analysis_from_json(const json& in) {
  if (!in.is_object()) throw std::runtime_error("analysis.json: not a JSON object (run fragsim analyze again)");
  StudyAnalysis a;
  a.rest = in;
  read_fields(a.rest, a, Table<StudyAnalysis>(kStudyFields));
  return a;
}

}  // namespace fragsim
