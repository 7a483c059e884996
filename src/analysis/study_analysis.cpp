// analysis.json from and into StudyAnalysis (fragsim/analysis/study_analysis.hpp): one table
// of fields per record, read by the writer and the reader alike.
#include "fragsim/analysis/study_analysis.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <variant>

#include "base/member.hpp"

namespace fragsim {

namespace {

using json = nlohmann::json;

/// One member of a record of analysis.json: its key and where it lives in the record.
template <class Record>
struct Field {
  const char* key;
  std::variant<Member<Record, double>, Member<Record, Count>, Member<Record, std::string>,
               Member<Record, std::vector<double>>, Member<Record, EstimateJson>>
      where;
};

template <class Record, auto M>
constexpr Field<Record> field(const char* key) {
  return {key, member<Record, M>};
}

constexpr Field<ThresholdRow> kThresholdFields[] = {
    field<ThresholdRow, &ThresholdRow::R>("R"),
    field<ThresholdRow, &ThresholdRow::E_d>("E_d"),
    field<ThresholdRow, &ThresholdRow::E_d_error>("E_d_error"),
    field<ThresholdRow, &ThresholdRow::N_c>("N_c"),
    field<ThresholdRow, &ThresholdRow::eta_0>("eta_0"),
    field<ThresholdRow, &ThresholdRow::eta_0_error>("eta_0_error"),
    field<ThresholdRow, &ThresholdRow::n>("n"),
};

constexpr Field<RadiusRow> kRadiusFields[] = {
    field<RadiusRow, &RadiusRow::R>("R"),
    field<RadiusRow, &RadiusRow::eta_c_epsR>("eta_c_epsR"),
    field<RadiusRow, &RadiusRow::eta_c_M2M1>("eta_c_M2M1"),
    field<RadiusRow, &RadiusRow::epsR_max>("epsR_max"),
    field<RadiusRow, &RadiusRow::M2M1_peak_height>("M2M1_peak_height"),
    field<RadiusRow, &RadiusRow::M2M1_peak_width>("M2M1_peak_width"),
    field<RadiusRow, &RadiusRow::tau>("tau"),
    field<RadiusRow, &RadiusRow::tau_eta>("tau_eta"),
    field<RadiusRow, &RadiusRow::order_at_eta_c>("order_at_eta_c"),
    field<RadiusRow, &RadiusRow::unit_mass>("unit_mass"),
    field<RadiusRow, &RadiusRow::tau_cutoff_mass>("tau_cutoff_mass"),
    field<RadiusRow, &RadiusRow::scatter_threshold>("scatter_threshold"),
};

constexpr Field<GridPointRow> kGridPointFields[] = {
    field<GridPointRow, &GridPointRow::R>("R"),
    field<GridPointRow, &GridPointRow::eta_index>("eta_index"),
    field<GridPointRow, &GridPointRow::eta>("eta"),
    field<GridPointRow, &GridPointRow::events>("events"),
    field<GridPointRow, &GridPointRow::capped>("capped"),
    field<GridPointRow, &GridPointRow::max_rel_error>("max_rel_error"),
};

constexpr Field<RunLengthRow> kRunLengthFields[] = {
    field<RunLengthRow, &RunLengthRow::R>("R"),
    field<RunLengthRow, &RunLengthRow::events>("events"),
    field<RunLengthRow, &RunLengthRow::capped>("capped"),
    field<RunLengthRow, &RunLengthRow::median_wave_crossings>("median_wave_crossings"),
    field<RunLengthRow, &RunLengthRow::median_steps>("median_steps"),
};

constexpr Field<StudyAnalysis> kStudyFields[] = {
    field<StudyAnalysis, &StudyAnalysis::study>("study"),
    field<StudyAnalysis, &StudyAnalysis::code_version>("code_version"),
    field<StudyAnalysis, &StudyAnalysis::configuration>("configuration"),
    field<StudyAnalysis, &StudyAnalysis::events>("events"),
    field<StudyAnalysis, &StudyAnalysis::grid_events>("grid_events"),
    field<StudyAnalysis, &StudyAnalysis::cpu_seconds>("cpu_seconds"),
    field<StudyAnalysis, &StudyAnalysis::radii>("radii"),
    field<StudyAnalysis, &StudyAnalysis::E_s_calibration>("E_s_calibration"),
    field<StudyAnalysis, &StudyAnalysis::calibration_eta>("calibration_eta"),
    field<StudyAnalysis, &StudyAnalysis::calibration_R>("calibration_R"),
    field<StudyAnalysis, &StudyAnalysis::E_s_pooled>("E_s_pooled"),
    field<StudyAnalysis, &StudyAnalysis::E_s_pooled_relative_change>("E_s_pooled_relative_change"),
    field<StudyAnalysis, &StudyAnalysis::v0_range>("v0_range"),
    field<StudyAnalysis, &StudyAnalysis::capped_events>("capped_events"),
    field<StudyAnalysis, &StudyAnalysis::eta_c_epsR>("eta_c_epsR"),
    field<StudyAnalysis, &StudyAnalysis::eta_c_M2M1>("eta_c_M2M1"),
    field<StudyAnalysis, &StudyAnalysis::eta_c_used>("eta_c_used"),
    field<StudyAnalysis, &StudyAnalysis::beta>("beta"),
    field<StudyAnalysis, &StudyAnalysis::gamma>("gamma"),
    field<StudyAnalysis, &StudyAnalysis::tau>("tau"),
    field<StudyAnalysis, &StudyAnalysis::tau_eta>("tau_eta"),
    field<StudyAnalysis, &StudyAnalysis::tau_cutoff_mass>("tau_cutoff_mass"),
    field<StudyAnalysis, &StudyAnalysis::unit_mass>("unit_mass"),
    field<StudyAnalysis, &StudyAnalysis::capped_calibration_events>("capped_calibration_events"),
};

// The writer: NaN, an empty count and an empty text are null.
json value_json(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json value_json(const Count& n) { return n ? json(*n) : json(nullptr); }
json value_json(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }
json value_json(const EstimateJson& e) { return e; }
json value_json(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(value_json(x));
  return a;
}

template <class Record, std::size_t N>
json record_json(const Record& r, const Field<Record> (&fields)[N]) {
  json j = json::object();
  for (const Field<Record>& f : fields) std::visit([&](const auto& m) { j[f.key] = value_json(m(r)); }, f.where);
  return j;
}

template <class Row, std::size_t N>
json rows_json(const std::vector<Row>& rows, const Field<Row> (&fields)[N]) {
  json a = json::array();
  for (const Row& r : rows) a.push_back(record_json(r, fields));
  return a;
}

// The reader: absent and null are NaN (an empty count, an empty text or list); a value of
// another JSON type is an error that names the key.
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
void read_value(const char* key, const json& v, EstimateJson& e) {
  if (!(v.is_null() || v.is_object() || v.is_array() || v.is_number()))
    wrong_type(key, "an estimate (an object, a [value, error] pair or a number)", v);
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

/// Reads the fields of the table from j (an object) and erases their keys from it.
template <class Record, std::size_t N>
void read_record(json& j, Record& r, const Field<Record> (&fields)[N]) {
  for (const Field<Record>& f : fields) {
    const auto it = j.find(f.key);
    if (it == j.end()) continue;
    std::visit([&](const auto& m) { read_value(f.key, *it, m(r)); }, f.where);
    j.erase(it);
  }
}

template <class Row, std::size_t N>
void read_rows(json& j, const char* key, std::vector<Row>& rows, const Field<Row> (&fields)[N]) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if (!it->is_null()) {
    if (!it->is_array()) wrong_type(key, "a list of objects", *it);
    for (json row : *it) {
      if (!row.is_object()) wrong_type(key, "a list of objects", *it);
      read_record(row, rows.emplace_back(), fields);
    }
  }
  j.erase(it);
}

}  // namespace

json analysis_json(const StudyAnalysis& a) {
  json j = a.rest;
  j.update(record_json(a, kStudyFields));
  j["threshold"] = rows_json(a.threshold, kThresholdFields);
  j["eta_c_by_R"] = rows_json(a.eta_c_by_R, kRadiusFields);
  j["grid_points"] = rows_json(a.grid_points, kGridPointFields);
  j["run_length"] = rows_json(a.run_length, kRunLengthFields);
  return j;
}

StudyAnalysis study_analysis_from_json(const json& in) {
  if (!in.is_object()) throw std::runtime_error("analysis.json: not a JSON object (run fragsim analyze again)");
  StudyAnalysis a;
  a.rest = in;
  read_record(a.rest, a, kStudyFields);
  read_rows(a.rest, "threshold", a.threshold, kThresholdFields);
  read_rows(a.rest, "eta_c_by_R", a.eta_c_by_R, kRadiusFields);
  read_rows(a.rest, "grid_points", a.grid_points, kGridPointFields);
  read_rows(a.rest, "run_length", a.run_length, kRunLengthFields);
  return a;
}

}  // namespace fragsim
