#pragma once
// The report's inputs, written by the analysis step: data/analysis.json, read through
// accessors that take absent and null members alike, and the figures' CSV files. Ctx
// holds what every part of the report reads: the folders, the analysis, the largest R
// and eta_c.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/analysis/study_analysis.hpp"
#include "fragsim/base/measurement.hpp"
#include "report/format.hpp"

namespace fragsim::report_detail {

namespace fs = std::filesystem;
using nlohmann::json;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- JSON access

/// The member `key` of an object, nullptr when absent or null.
const json* member(const json& j, const char* key);

double num_or_nan(const json* j);
double num(const json& j, const char* key);

struct ValErr {
  double value = kNaN;
  double error = kNaN;
};

/// {"value","error"}, [value, error] or a bare number; nullopt when absent or null.
std::optional<ValErr> val_err(const json* j);
/// A typed number of the analysis as a value without error; empty when it is NaN (absent).
std::optional<ValErr> val_err(double v);
/// A typed count of the analysis as a number; NaN when it is absent.
inline double num(const Count& n) { return n ? static_cast<double>(*n) : std::numeric_limits<double>::quiet_NaN(); }

std::string fmt_ve(const std::optional<ValErr>& v, Style st);

/// "v ± e" of a {"value", "error"} member.
std::string ve_html(const json& j, const char* key);
/// The same of a typed estimate of the analysis.
std::string ve_html(const EstimateJson& e);
/// A typed estimate of the analysis, null when absent, as a member pointer (nullptr when null).
inline const json* present(const EstimateJson& e) { return e.is_null() ? nullptr : &e; }

// ---------------------------------------------------------------- measured or not

using fragsim::Quantity;
using fragsim::Reading;

/// The member `key` of `j` read by the rule of fragsim/base/measurement.hpp: a measurement, or not
/// measured with the reason that analysis.json gives (or that the rule finds).
Reading reading(const json& j, const char* key, Quantity q, const char* name, const char* value_key = "value",
                const char* error_key = "error");
/// A typed estimate of the analysis read by the same rule (a moment's slope: value_key "slope").
Reading reading(const EstimateJson& e, Quantity q, const char* name, const char* value_key = "value",
                const char* error_key = "error");

/// A bias of the percolation twin (measured - exact), as analysis.json gives it: its value and
/// error as they are, since a bias consistent with zero is a result and not a failed
/// measurement (error NaN when none is given); else not measured, with the reason.
Reading bias_reading(const EstimateJson& b, const char* name);

/// The value and error of a measurement; nullopt when it is not one.
std::optional<ValErr> measured(const Reading& r);

/// "not measured: why" for prose (captions, notes, two-column rows), HTML-escaped.
std::string not_measured_html(const Reading& r);

/// The reasons of one table's cells that are not measured: each such cell says "not measured" with the
/// number of its reason, and the numbered list goes under the table (a reason given twice has one number).
class Reasons {
 public:
  /// "v ± e" of a measurement; else "not measured" and the number of the reason.
  std::string cell(const Reading& r);
  /// The numbered reasons, to put under the table; empty when every cell was measured.
  std::string list() const;

 private:
  std::vector<std::string> reasons_;
};

/// [lo, hi] from a two-number array.
std::optional<std::pair<double, double>> range_of(const json* j);
/// The same of a typed [lo, hi] of the analysis.
std::optional<std::pair<double, double>> range_of(const std::vector<double>& v);

/// Any JSON value as page text: numbers to six digits, strings as they are.
std::string json_html(const json& j);

// ---------------------------------------------------------------- CSV

struct Csv {
  bool exists = false;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// 1-based column index (gnuplot's numbering), 0 when absent.
  int col(std::string_view name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return static_cast<int>(i) + 1;
    }
    return 0;
  }
  double at(std::size_t row, int c) const {
    const auto& r = rows[row];
    return (c >= 1 && static_cast<std::size_t>(c) <= r.size()) ? r[static_cast<std::size_t>(c) - 1] : kNaN;
  }
};

/// The header line and the rows of a CSV file; a field that is not a number reads as NaN.
/// A missing file gives exists = false.
Csv read_csv(const fs::path& path);

inline bool finite_pos(double v) { return std::isfinite(v) && v > 0.0; }

/// Sorted distinct finite values of column `gcol` over the rows where `ok(row)`.
template <class Ok>
std::vector<double> groups(const Csv& c, int gcol, Ok ok) {
  std::vector<double> g;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const double v = c.at(r, gcol);
    if (std::isfinite(v) && ok(r)) g.push_back(v);
  }
  std::sort(g.begin(), g.end());
  g.erase(std::unique(g.begin(), g.end()), g.end());
  return g;
}

/// The minimum and maximum of column c over the rows where ok(row).
template <class Ok>
std::pair<double, double> span(const Csv& c, int col, Ok ok) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const double v = c.at(r, col);
    if (std::isfinite(v) && ok(r)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return {lo, hi};
}

// ---------------------------------------------------------------- context

/// What the figures, tables and page read.
struct Ctx {
  fs::path dir;           ///< the report folder
  fs::path pictures_dir;  ///< the final-state pictures of figure 1
  StudyAnalysis A;        ///< data/analysis.json, its typed members (rest moved into `a`)
  json a;                 ///< another producer's members of data/analysis.json (StudyAnalysis::rest)
  double R_max = kNaN;
  Reading etac_reading;           ///< eta_c from the maximum of <eps_R>, measured or not
  Reading etac_m2_reading;        ///< eta_c from the maximum of <M2/M1>, measured or not
  std::optional<ValErr> etac;     ///< from the maximum of <eps_R>, when it is measured
  std::optional<ValErr> etac_m2;  ///< from the maximum of <M2/M1>, when it is measured

  std::string largest_R_html() const;
};

/// Reads report_dir/data/analysis.json; throws std::runtime_error when it is missing,
/// not valid JSON or not an object.
Ctx read_context(const fs::path& report_dir, const fs::path& pictures_dir);

/// Writes a whole file atomically; a failure throws std::runtime_error("report: ...").
void write_text(const fs::path& path, const std::string& text);

}  // namespace fragsim::report_detail
