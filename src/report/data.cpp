#include "report/data.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace fragsim::report_detail {

// ---------------------------------------------------------------- JSON access

const json* member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return nullptr;
  return &*it;
}

double num_or_nan(const json* j) { return (j != nullptr && j->is_number()) ? j->get<double>() : kNaN; }
double num(const json& j, const char* key) { return num_or_nan(member(j, key)); }

std::optional<ValErr> val_err(double v) {
  if (std::isnan(v)) return std::nullopt;
  ValErr r;
  r.value = v;
  return r;
}

std::optional<ValErr> val_err(const json* j) {
  if (j == nullptr) return std::nullopt;
  ValErr r;
  if (j->is_number()) {
    r.value = j->get<double>();
  } else if (j->is_object()) {
    r.value = num(*j, "value");
    r.error = num(*j, "error");
    if (std::isnan(r.error)) r.error = num(*j, "se");
  } else if (j->is_array() && !j->empty()) {
    r.value = num_or_nan(&(*j)[0]);
    if (j->size() > 1) r.error = num_or_nan(&(*j)[1]);
  } else {
    return std::nullopt;
  }
  if (!std::isfinite(r.value)) return std::nullopt;
  return r;
}

std::string fmt_ve(const std::optional<ValErr>& v, Style st) {
  return v ? fmt_pm(v->value, v->error, st) : missing_text(st);
}

std::string ve_html(const json& j, const char* key) { return fmt_ve(val_err(member(j, key)), Style::html); }
std::string ve_html(const EstimateJson& e) { return fmt_ve(val_err(present(e)), Style::html); }

// ---------------------------------------------------------------- measured or not

Reading reading(const json& j, const char* key, Quantity q, const char* name, const char* value_key,
                const char* error_key) {
  const json* m = j.is_object() ? member(j, key) : nullptr;
  return fragsim::read_measurement(m, q, name, "no estimate could be made", value_key, error_key);
}

Reading reading(const EstimateJson& e, Quantity q, const char* name, const char* value_key, const char* error_key) {
  return fragsim::read_measurement(present(e), q, name, "no estimate could be made", value_key, error_key);
}

Reading bias_reading(const EstimateJson& b, const char* name) {
  const double v = num(b, "value");
  if (std::isfinite(v)) return Reading{.measured = true, .value = v, .error = num(b, "error"), .reason = {}};
  return fragsim::read_measurement(present(b), Quantity::any_sign, name);
}

std::optional<ValErr> measured(const Reading& r) {
  if (!r.measured) return std::nullopt;
  return ValErr{r.value, r.error};
}

std::string not_measured_html(const Reading& r) {
  return "<span class=\"nm\">not measured</span>: " + escape_markup(r.reason);
}

std::string Reasons::cell(const Reading& r) {
  if (r.measured) return fmt_pm(r.value, r.error, Style::html);
  std::size_t k = 0;
  while (k < reasons_.size() && reasons_[k] != r.reason) ++k;
  if (k == reasons_.size()) reasons_.push_back(r.reason);
  return "<span class=\"nm\" title=\"" + escape_markup(r.reason) + "\">not measured</span><sup>" +
         std::to_string(k + 1) + "</sup>";
}

std::string Reasons::list() const {
  if (reasons_.empty()) return {};
  std::string s = "<ol class=\"reasons\">\n";
  for (const std::string& r : reasons_) s += "<li>Not measured: " + escape_markup(r) + ".</li>\n";
  return s + "</ol>\n";
}

std::optional<std::pair<double, double>> range_of(const json* j) {
  if (j == nullptr || !j->is_array() || j->size() < 2) return std::nullopt;
  const double lo = num_or_nan(&(*j)[0]);
  const double hi = num_or_nan(&(*j)[1]);
  if (!std::isfinite(lo) || !std::isfinite(hi)) return std::nullopt;
  return std::pair{lo, hi};
}

std::optional<std::pair<double, double>> range_of(const std::vector<double>& v) {
  if (v.size() < 2 || !std::isfinite(v[0]) || !std::isfinite(v[1])) return std::nullopt;
  return std::pair{v[0], v[1]};
}

std::string json_html(const json& j) {
  if (j.is_null()) return "—";
  if (j.is_string()) return escape_markup(j.get<std::string>());
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number_integer() || j.is_number_unsigned()) return escape_markup(j.dump());
  if (j.is_number()) return fmt_num(j.get<double>(), 6, Style::html);
  if (j.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + json_html(j[i]);
    return s + "]";
  }
  return escape_markup(j.dump());
}

// ---------------------------------------------------------------- CSV

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n\"");
  const auto e = s.find_last_not_of(" \t\r\n\"");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

Csv read_csv(const fs::path& path) {
  Csv c;
  std::ifstream in(path);
  if (!in) return c;
  c.exists = true;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (trim(line).empty()) continue;
    const auto fields = split_commas(line);
    if (header) {
      c.columns = fields;
      header = false;
      continue;
    }
    std::vector<double> row;
    row.reserve(fields.size());
    for (const auto& f : fields) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      row.push_back((end != f.c_str() && *end == '\0') ? v : kNaN);
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

// ---------------------------------------------------------------- context

std::string Ctx::largest_R_html() const {
  return std::isfinite(R_max) ? "R = " + fmt_num(R_max, 4, Style::html) + " cm (the largest R)" : "the largest R";
}

Ctx read_context(const fs::path& report_dir, const fs::path& pictures_dir) {
  Ctx ctx;
  ctx.dir = report_dir;
  ctx.pictures_dir = pictures_dir;
  const fs::path json_path = report_dir / "data" / "analysis.json";
  {
    std::ifstream in(json_path);
    if (!in) throw std::runtime_error("report: cannot read " + json_path.string() + " (run the analysis first)");
    json j;
    try {
      j = json::parse(in);
    } catch (const json::exception& e) {
      throw std::runtime_error("report: " + json_path.string() + " is not valid JSON: " + e.what());
    }
    if (!j.is_object()) throw std::runtime_error("report: " + json_path.string() + " is not a JSON object");
    try {
      ctx.A = study_analysis_from_json(j);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("report: " + json_path.string() + ": " + e.what());
    }
    ctx.a = std::move(ctx.A.rest);
    ctx.A.rest = json::object();
  }
  for (double r : ctx.A.radii) {
    if (std::isfinite(r) && !(r <= ctx.R_max)) ctx.R_max = r;
  }
  ctx.etac_reading = reading(ctx.A.eta_c_epsR, Quantity::eta_c, "eta_c");
  ctx.etac_m2_reading = reading(ctx.A.eta_c_M2M1, Quantity::eta_c, "eta_c");
  ctx.etac = measured(ctx.etac_reading);
  ctx.etac_m2 = measured(ctx.etac_m2_reading);
  return ctx;
}

void write_text(const fs::path& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("report: ") + e.what());
  }
}

}  // namespace fragsim::report_detail
