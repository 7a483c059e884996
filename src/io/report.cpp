// The study report: one gnuplot script per figure (kept beside its SVG and PNG so a
// user can re-plot), the pictures of figure 1 copied in, tables 12 and 13 and the
// page, from the analysis step's data/ folder.
//
// Each script reads its CSV itself: rows are picked into datablocks with
// `plot ... with table if (...)` (gnuplot 5.4), one datablock per curve, so the
// CSV may list the curves' rows in any interleaving. The C++ side reads the CSV
// too, only to know which curves exist and whether anything is plottable; it
// never alters the numbers.
#include "io/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kWidthPx = 900;   // PNG and SVG size (unit: px)
constexpr int kHeightPx = 600;

// ---------------------------------------------------------------- text and numbers

enum class Style { html, gnuplot };

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

/// A double-quoted gnuplot string literal.
std::string gp_quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// A single-quoted POSIX shell word.
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// Full precision, for numbers written into scripts.
std::string g17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string strip_zeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string times_pow10(int p, Style st) {
  return st == Style::html ? " × 10<sup>" + std::to_string(p) + "</sup>" : "×10^{" + std::to_string(p) + "}";
}

std::string missing_text(Style st) { return st == Style::html ? "—" : "n/a"; }

/// `sig` significant digits; plain decimals for 1e-3 <= |v| < 1e5, else a power of ten.
std::string fmt_num(double v, int sig, Style st) {
  if (!std::isfinite(v)) return missing_text(st);
  if (v == 0.0) return "0";
  const double av = std::fabs(v);
  if (av < 1e5 && v == std::round(v)) return fixed(v, 0);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", sig - 1, v);
  const std::string s(buf);
  const auto pos = s.find('e');
  const int ex = std::stoi(s.substr(pos + 1));
  if (ex >= -3 && ex < 5) return strip_zeros(fixed(v, std::max(0, sig - 1 - ex)));
  return strip_zeros(s.substr(0, pos)) + times_pow10(ex, st);
}

/// "value ± error", the error to two significant digits and the value to the same
/// decimal place; a common power of ten outside 1e-3 .. 1e5. Without a usable
/// error, the value alone to four digits.
std::string fmt_pm(double v, double err, Style st) {
  if (!std::isfinite(v)) return missing_text(st);
  if (!std::isfinite(err) || err <= 0.0) return fmt_num(v, 4, st);
  const int last = static_cast<int>(std::floor(std::log10(err))) - 1;  // position of the last digit shown
  const int mag = static_cast<int>(std::floor(std::log10(std::max(std::fabs(v), err))));
  if (mag >= -3 && mag < 5) {
    const int d = std::clamp(-last, 0, 12);
    return fixed(v, d) + " ± " + fixed(err, d);
  }
  const int d = std::clamp(mag - last, 0, 12);
  const double scale = std::pow(10.0, mag);
  return "(" + fixed(v / scale, d) + " ± " + fixed(err / scale, d) + ")" + times_pow10(mag, st);
}

// ---------------------------------------------------------------- JSON access

/// The member `key` of an object, nullptr when absent or null.
const json* member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return nullptr;
  return &*it;
}

double num_or_nan(const json* j) { return (j != nullptr && j->is_number()) ? j->get<double>() : kNaN; }
double num(const json& j, const char* key) { return num_or_nan(member(j, key)); }

struct ValErr {
  double value = kNaN;
  double error = kNaN;
};

/// {"value","error"}, [value, error] or a bare number; nullopt when absent or null.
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

/// A moment fit's slope: {"slope", "error", ...}.
std::optional<ValErr> slope_of(const json* fit) {
  if (fit == nullptr) return std::nullopt;
  auto v = val_err(member(*fit, "slope"));
  if (v && std::isnan(v->error)) v->error = num(*fit, "error");
  return v;
}

std::string fmt_ve(const std::optional<ValErr>& v, Style st) {
  return v ? fmt_pm(v->value, v->error, st) : missing_text(st);
}

/// [lo, hi] from a two-number array.
std::optional<std::pair<double, double>> range_of(const json* j) {
  if (j == nullptr || !j->is_array() || j->size() < 2) return std::nullopt;
  const double lo = num_or_nan(&(*j)[0]);
  const double hi = num_or_nan(&(*j)[1]);
  if (!std::isfinite(lo) || !std::isfinite(hi)) return std::nullopt;
  return std::pair{lo, hi};
}

/// Any JSON value as page text: numbers to six digits, strings as they are.
std::string json_html(const json& j) {
  if (j.is_null()) return "—";
  if (j.is_string()) return html_escape(j.get<std::string>());
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number_integer() || j.is_number_unsigned()) return html_escape(j.dump());
  if (j.is_number()) return fmt_num(j.get<double>(), 6, Style::html);
  if (j.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + json_html(j[i]);
    return s + "]";
  }
  return html_escape(j.dump());
}

/// A scalar given either as a number or per R ([{"R":..,"value"|key:..}] or {"<R>": ..}):
/// the value of the largest R.
double scalar_for_largest_R(const json* j, const char* key) {
  if (j == nullptr) return kNaN;
  if (j->is_number()) return j->get<double>();
  if (j->is_object() && member(*j, "value") != nullptr) return num(*j, "value");
  double best_R = -std::numeric_limits<double>::infinity();
  double best = kNaN;
  if (j->is_array()) {
    for (const auto& e : *j) {
      const double R = num(e, "R");
      double v = num(e, "value");
      if (std::isnan(v)) v = num(e, key);
      if (std::isfinite(R) && R > best_R && std::isfinite(v)) best_R = R, best = v;
    }
  } else if (j->is_object()) {
    for (const auto& [k, e] : j->items()) {
      char* end = nullptr;
      const double R = std::strtod(k.c_str(), &end);
      if (end != k.c_str() && e.is_number() && R > best_R) best_R = R, best = e.get<double>();
    }
  }
  return best;
}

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

// ---------------------------------------------------------------- figures

struct Figure {
  int number = 0;
  std::string name;          ///< file stem, e.g. fig05_epsR_by_R
  std::string title;         ///< short heading (HTML)
  std::string caption;       ///< what is plotted (HTML)
  std::vector<std::string> notes;   ///< HTML remarks: missing fits, ...
  enum class Status { drawn, skipped, failed } status = Status::skipped;
  std::string reason;        ///< why skipped or failed (HTML)
  bool has_csv = true;       ///< figure 1 has pictures instead
  std::string image;         ///< PNG shown on the page
  std::string vector;        ///< SVG linked from the page
  struct Picture {
    std::string label, image, link;   ///< figure 1: caption, PNG (or SVG) shown, file linked
  };
  std::vector<Picture> pictures;
};

std::string num_str(int n) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02d", n);
  return buf;
}

/// Curve colours: viridis from dark violet to green (the bright yellow end is
/// hard to see on white), for curves ordered by R or eta.
std::string seq_color(std::size_t i, std::size_t n) {
  static constexpr double stops[][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {170, 220, 50}};
  const double t = n <= 1 ? 0.0 : 0.85 * static_cast<double>(i) / static_cast<double>(n - 1);
  const double x = t * 4.0;
  const auto k = std::min<std::size_t>(3, static_cast<std::size_t>(x));
  const double f = x - static_cast<double>(k);
  char buf[16];
  int c[3];
  for (int j = 0; j < 3; ++j) c[j] = static_cast<int>(std::lround(stops[k][j] + f * (stops[k + 1][j] - stops[k][j])));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string mix(const double a[3], const double b[3], double t) {
  char buf[16];
  int c[3];
  for (int j = 0; j < 3; ++j) c[j] = static_cast<int>(std::lround(a[j] + t * (b[j] - a[j])));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

/// Filled point types (square, circle, triangle, inverted triangle, diamond).
int point_type(std::size_t i) {
  static constexpr int pts[] = {7, 5, 9, 11, 13};
  return pts[i % 5];
}

const char* kMarkColor = "#b2182b";   // eta_c and fit lines
const char* kFitColor = "#d6604d";

/// A gnuplot script under construction.
class Script {
 public:
  explicit Script(std::string csv) : csv_(std::move(csv)) {}

  /// A datablock of the CSV's columns `cols` (1-based), of the rows where `filter`
  /// (a gnuplot expression; empty: all rows) holds. The filter's columns must be
  /// among `cols`: gnuplot evaluates `if` only on the columns the `using` reads.
  std::string block(const std::vector<int>& cols, const std::string& filter = {}) {
    const std::string name = "$d" + std::to_string(++blocks_);
    tables_ += "set table " + name + "\nplot " + gp_quote(csv_) + " using ";
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i) tables_ += ':';
      tables_ += std::to_string(cols[i]);
    }
    tables_ += " with table";
    if (!filter.empty()) tables_ += " if (" + filter + ")";
    tables_ += "\n";
    return name;
  }

  std::ostringstream settings;
  std::vector<std::string> items;

  std::string text(const Figure& f, const Csv& csv) const {
    std::ostringstream s;
    s << "# Figure " << f.number << " of the fragsim study report: " << f.name << "\n"
      << "# Written by fragsim's report generator. Re-plot with: gnuplot " << f.name << ".gp\n"
      << "# (run in this folder; writes " << f.name << ".svg and " << f.name << ".png)\n"
      << "# Data: " << csv_ << " (columns:";
    for (std::size_t i = 0; i < csv.columns.size(); ++i) s << " " << i + 1 << "=" << csv.columns[i];
    s << ")\n"
      << "set encoding utf8\n"
      << "set datafile separator comma\n"
      << "set datafile columnheaders\n"
      << "# one datablock per curve, picked from the CSV\n"
      << tables_ << "unset table\n"
      << "set datafile separator whitespace\n"
      << "set datafile nocolumnheaders\n"
      << "set grid lc rgb \"#dddddd\" lw 1\n"
      << "set border lc rgb \"#333333\"\n"
      << "set key box lc rgb \"#bbbbbb\" opaque samplen 2.5 spacing 1.1\n"
      << "set samples 500\n"
      << "set mxtics\nset mytics\n"
      << settings.str()
      << "set terminal svg size " << kWidthPx << "," << kHeightPx
      << " font \"sans,16\" enhanced background \"#ffffff\"\n"
      << "set output " << gp_quote(f.name + ".svg") << "\n"
      << "plot \\\n";
    for (std::size_t i = 0; i < items.size(); ++i) s << "  " << items[i] << (i + 1 < items.size() ? ", \\\n" : "\n");
    s << "set terminal pngcairo size " << kWidthPx << "," << kHeightPx
      << " font \"sans,15\" enhanced background \"#ffffff\"\n"
      << "set output " << gp_quote(f.name + ".png") << "\n"
      << "replot\n"
      << "set output\n";
    return s.str();
  }

 private:
  std::string csv_;
  std::string tables_;
  int blocks_ = 0;
};

std::string eq_filter(int c, double v) {
  return "abs($" + std::to_string(c) + " - (" + g17(v) + ")) <= 1e-9 * abs(" + g17(v) + ") + 1e-300";
}

struct Ctx {
  fs::path dir;
  json a;
  double R_max = kNaN;
  std::optional<ValErr> etac;       ///< from the maximum of <eps_R>
  std::optional<ValErr> etac_m2;    ///< from the maximum of <M2/M1>

  std::string largest_R_html() const {
    return std::isfinite(R_max) ? "R = " + fmt_num(R_max, 4, Style::html) + " cm (the largest R)" : "the largest R";
  }
};

void write_text(const fs::path& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("report: ") + e.what());
  }
}

std::string read_head(const fs::path& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.size() > max_chars) s = s.substr(0, max_chars) + "\n...";
  return s;
}

/// Writes the script, runs gnuplot in the report folder and checks its exit status
/// and both outputs.
void run_gnuplot(const Ctx& ctx, Figure& f, const Script& script, const Csv& csv) {
  const fs::path gp = ctx.dir / (f.name + ".gp");
  const fs::path svg = ctx.dir / (f.name + ".svg");
  const fs::path png = ctx.dir / (f.name + ".png");
  const fs::path log = ctx.dir / (f.name + ".log");
  write_text(gp, script.text(f, csv));
  std::error_code ec;
  fs::remove(svg, ec);
  fs::remove(png, ec);
  const std::string cmd = "cd " + sh_quote(ctx.dir.string()) + " && gnuplot " + sh_quote(f.name + ".gp") + " > " +
                          sh_quote(f.name + ".log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  const bool outputs = fs::exists(svg) && fs::file_size(svg) > 0 && fs::exists(png) && fs::file_size(png) > 0;
  if (status != 0 || !outputs) {
    f.status = Figure::Status::failed;
    const std::string msg = read_head(log, 2000);
    std::string why = "exit status " + std::to_string(status);
    if (status == 0) why += ", but " + f.name + ".svg or " + f.name + ".png is missing or empty";
    const auto space = fs::space(ctx.dir, ec);
    if (!ec && space.available < (std::uintmax_t{1} << 20))
      why += "; the disk has " + std::to_string(space.available / 1024) +
             " KiB free: free space and run `fragsim report` again";
    f.reason = "gnuplot failed (" + html_escape(why) + ") on <a href=\"" + f.name + ".gp\">" + f.name +
               ".gp</a>; its output, kept in <a href=\"" + f.name + ".log\">" + f.name + ".log</a>:<pre>" +
               html_escape(msg) + "</pre>";
    std::cerr << "fragsim report: gnuplot failed on " << gp.string() << " (" << why << "):\n" << msg << "\n";
    return;
  }
  fs::remove(log, ec);
  f.status = Figure::Status::drawn;
  f.image = f.name + ".png";
  f.vector = f.name + ".svg";
}

/// Loads data/<name>.csv and checks it has rows and the columns; otherwise marks
/// the figure skipped and returns nullopt.
std::optional<Csv> load(const Ctx& ctx, Figure& f, const std::vector<std::string>& needed) {
  const std::string rel = "data/" + f.name + ".csv";
  Csv c = read_csv(ctx.dir / rel);
  if (!c.exists) {
    f.reason = "<code>" + rel + "</code> is missing.";
    return std::nullopt;
  }
  if (c.rows.empty()) {
    f.reason = "<code>" + rel + "</code> has no rows.";
    return std::nullopt;
  }
  for (const auto& n : needed) {
    if (c.col(n) == 0) {
      f.reason = "<code>" + rel + "</code> has no column <code>" + html_escape(n) + "</code>.";
      return std::nullopt;
    }
  }
  return c;
}

std::string csv_rel(const Figure& f) { return "data/" + f.name + ".csv"; }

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

bool finite_pos(double v) { return std::isfinite(v) && v > 0.0; }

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

/// Labelled tics at 1, 2, 5 x 10^k (more for narrower spans) for a log axis spanning less than two decades
/// (gnuplot labels only the powers of ten, which may leave one or two labels).
std::string log_tics(const char* axis, double lo, double hi) {
  if (!(lo > 0.0) || !(hi > lo) || std::log10(hi / lo) >= 2.0) return {};
  std::string s = std::string("set ") + axis + "tics (";
  bool first = true;
  for (int k = static_cast<int>(std::floor(std::log10(lo))) - 1; k <= static_cast<int>(std::ceil(std::log10(hi))); ++k) {
    const double decades = std::log10(hi / lo);
    const std::vector<double> ms = decades < 0.6   ? std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}
                                   : decades < 1.2 ? std::vector<double>{1, 2, 3, 5, 7}
                                                   : std::vector<double>{1, 2, 5};
    for (const double m : ms) {
      const double v = m * std::pow(10.0, k);
      if (v < lo / 1.5 || v > hi * 1.5) continue;
      s += (first ? "" : ", ") + gp_quote(fmt_num(v, 3, Style::gnuplot)) + " " + g17(v);
      first = false;
    }
  }
  return s + ")\n";
}

/// The vertical line and error band of eta_c, named in the key (call after the data items).
void mark_etac(Script& s, const std::optional<ValErr>& etac, const std::string& label, int id) {
  if (!etac) return;
  const double v = etac->value;
  const double e = etac->error;
  if (std::isfinite(e) && e > 0.0) {
    s.settings << "set object " << id << " rect from " << g17(v - e) << ", graph 0 to " << g17(v + e)
               << ", graph 1 behind fillcolor rgb \"#f4a582\" fillstyle solid 0.30 noborder\n";
  }
  s.settings << "set arrow " << id << " from " << g17(v) << ", graph 0 to " << g17(v)
             << ", graph 1 nohead dt 2 lw 1.5 lc rgb \"" << kMarkColor << "\" front\n";
  // Named in the key, not by a label beside the line: a label would cross the curves near their peak.
  s.items.push_back("NaN with lines dt 2 lw 1.5 lc rgb \"" + std::string(kMarkColor) + "\" title " +
                    gp_quote(label + " = " + fmt_pm(v, e, Style::gnuplot) +
                             (std::isfinite(e) && e > 0.0 ? " (band: ± error)" : "")));
}

std::string etac_caption(const std::optional<ValErr>& etac, const char* how) {
  if (!etac) return " η<sub>c</sub> (" + std::string(how) + ") is not available, so it is not marked.";
  return " Dashed line and shaded band: η<sub>c</sub> = " + fmt_pm(etac->value, etac->error, Style::html) + " (" +
         how + ", bootstrap error).";
}

/// "mean ± se against eta" for one curve: yerrorlines when there is an se column.
std::string mean_item(Script& s, int x, int y, int se, const std::string& filter, int extra,
                      const std::string& style, const std::string& title) {
  std::vector<int> cols{x, y};
  if (se) cols.push_back(se);
  if (extra) cols.push_back(extra);
  const std::string b = s.block(cols, filter);
  return b + (se ? " using 1:2:3 with yerrorlines " : " using 1:2 with linespoints ") + style +
         " title " + gp_quote(title);
}

std::string fit_note_missing(const char* what) {
  return "No " + std::string(what) + " fit could be made for this study (analysis.json gives null), so no fit line is drawn.";
}

void label_no_fit(Script& s, const std::string& text) {
  s.settings << "set label 20 " << gp_quote(text) << " at graph 0.5, graph 0.92 center front textcolor rgb \"#8a4b00\"\n";
}

// ---- figure 1: final states

Figure fig01(const Ctx& ctx, const fs::path& pictures_dir) {
  Figure f;
  f.number = 1;
  f.name = "fig01_final";
  f.title = "Final states";
  f.has_csv = false;
  f.caption =
      "Final states of collisions at several η: polygons coloured by fragment, intact beams drawn as lines between "
      "centroids, broken beams absent. Each picture links to its SVG when there is one.";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(ctx.dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fig01_final_", 0) == 0) fs::remove(e.path(), ec);
  }
  if (pictures_dir.empty() || !fs::is_directory(pictures_dir)) {
    f.reason = "no pictures folder (<code>" + html_escape(pictures_dir.string()) + "</code>).";
    return f;
  }
  struct Pic {
    double eta;
    std::string R_text, eta_text;   // as in the file name
    bool png = false, svg = false;
  };
  std::map<double, std::map<double, Pic>> by_R;   // R -> eta -> files
  const std::regex re(R"(final_R([0-9.eE+-]+)_eta([0-9.eE+-]+)\.(png|svg))");
  for (const auto& e : fs::directory_iterator(pictures_dir, ec)) {
    const std::string n = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(n, m, re)) continue;
    char* end1 = nullptr;
    char* end2 = nullptr;
    const std::string rs = m[1].str(), es = m[2].str();
    const double R = std::strtod(rs.c_str(), &end1);
    const double eta = std::strtod(es.c_str(), &end2);
    if (*end1 != '\0' || *end2 != '\0' || !std::isfinite(R) || !std::isfinite(eta)) continue;
    Pic& p = by_R[R][eta];
    p.eta = eta;
    p.eta_text = es;
    p.R_text = rs;
    (m[3].str() == "png" ? p.png : p.svg) = true;
  }
  if (by_R.empty()) {
    f.reason = "no pictures <code>final_R&lt;R&gt;_eta&lt;eta&gt;.png</code> in <code>" +
               html_escape(pictures_dir.string()) + "</code>.";
    return f;
  }
  // The R with the most pictures; of equal counts the largest.
  auto best = by_R.begin();
  for (auto it = by_R.begin(); it != by_R.end(); ++it) {
    if (it->second.size() >= best->second.size()) best = it;
  }
  const double R = best->first;
  std::string etas;
  for (const auto& [eta, p] : best->second) {
    const std::string stem = "fig01_final_eta" + p.eta_text;
    const std::string src = "final_R" + p.R_text + "_eta" + p.eta_text;
    if (p.png) fs::copy_file(pictures_dir / (src + ".png"), ctx.dir / (stem + ".png"), fs::copy_options::overwrite_existing);
    if (p.svg) fs::copy_file(pictures_dir / (src + ".svg"), ctx.dir / (stem + ".svg"), fs::copy_options::overwrite_existing);
    f.pictures.push_back({"η = " + html_escape(p.eta_text), stem + (p.png ? ".png" : ".svg"),
                          stem + (p.svg ? ".svg" : ".png")});
    etas += (etas.empty() ? "" : ", ") + html_escape(p.eta_text);
  }
  f.caption = "Final states of " + std::to_string(best->second.size()) + " collisions at R = " +
              fmt_num(R, 4, Style::html) + " cm for η = " + etas +
              ": polygons coloured by fragment, intact beams drawn as lines between centroids, broken beams absent. "
              "Each picture links to its SVG when there is one.";
  f.status = Figure::Status::drawn;
  return f;
}

// ---- figure 2: energies

Figure fig02(const Ctx& ctx) {
  Figure f;
  f.number = 2;
  f.name = "fig02_energy";
  f.title = "Released and remaining energy";
  f.caption = "Energy released by breaking, E<sub>R</sub>, and the rest E<sub>0</sub> − E<sub>R</sub>, against η at " +
              ctx.largest_R_html() +
              " (mean over events ± standard error), with the impact energy E<sub>0</sub> (solid line) and the "
              "energies E<sub>s</sub> (calibrated, dashed) and E<sub>b</sub> (dotted) for comparison; log energy axis, erg.";
  const auto c = load(ctx, f, {"eta", "E_R_mean"});
  if (!c) return f;
  const int eta = c->col("eta"), er = c->col("E_R_mean"), ers = c->col("E_R_se"), rest = c->col("E0_minus_ER_mean"),
            rests = c->col("E0_minus_ER_se"), e0 = c->col("E_0_mean");
  Script s(csv_rel(f));
  auto any_pos = [&](int col) {
    if (!col) return false;
    for (std::size_t r = 0; r < c->rows.size(); ++r) {
      if (std::isfinite(c->at(r, eta)) && finite_pos(c->at(r, col))) return true;
    }
    return false;
  };
  if (any_pos(er))
    s.items.push_back(mean_item(s, eta, er, ers, "", 0, "lw 2 pt 7 ps 0.9 lc rgb \"#2166ac\"", "E_R"));
  if (any_pos(rest))
    s.items.push_back(mean_item(s, eta, rest, rests, "", 0, "lw 2 pt 5 ps 0.9 lc rgb \"#1b7837\"", "E_0 − E_R"));
  if (any_pos(e0)) {
    const std::string b = s.block({eta, e0});
    s.items.push_back(b + " using 1:2 with lines lw 2 lc rgb \"#222222\" title \"E_0\"");
  }
  if (s.items.empty()) {
    f.reason = "no positive energies to draw on a log axis.";
    return f;
  }
  const double Es = scalar_for_largest_R(member(ctx.a, "E_s"), "E_s");
  double Eb = scalar_for_largest_R(member(ctx.a, "E_b"), "E_b");
  if (!std::isfinite(Eb)) {
    if (const json* m = member(ctx.a, "material")) Eb = scalar_for_largest_R(member(*m, "E_b"), "E_b");
  }
  if (finite_pos(Es)) {
    s.items.push_back(g17(Es) + " with lines dt 2 lw 2 lc rgb \"" + std::string(kMarkColor) + "\" title " +
                      gp_quote("E_s = " + fmt_num(Es, 3, Style::gnuplot) + " erg"));
  } else {
    f.notes.push_back("E<sub>s</sub> is not given (or not positive) in analysis.json: no E<sub>s</sub> line.");
  }
  if (finite_pos(Eb)) {
    s.items.push_back(g17(Eb) + " with lines dt 3 lw 2 lc rgb \"#762a83\" title " +
                      gp_quote("E_b = " + fmt_num(Eb, 3, Style::gnuplot) + " erg"));
  } else {
    f.notes.push_back("E<sub>b</sub> is not given (or not positive) in analysis.json: no E<sub>b</sub> line.");
  }
  s.settings << "set logscale y\nset format y \"10^{%L}\"\n"
             << "set xlabel \"η\"\nset ylabel \"energy (erg)\"\n"
             << "set key outside right top\n"
             << "set title \"Energies against η\"\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figures 3 and 4: one mean against eta, eta_c marked

Figure mean_vs_eta(const Ctx& ctx, int number, const std::string& name, const std::string& title,
                   const std::string& caption, const std::string& ylabel) {
  Figure f;
  f.number = number;
  f.name = name;
  f.title = title;
  f.caption = caption + " at " + ctx.largest_R_html() + ", mean over events ± standard error." +
              etac_caption(ctx.etac, "maximum of ⟨ε<sub>R</sub>⟩");
  const auto c = load(ctx, f, {"eta", "mean"});
  if (!c) return f;
  Script s(csv_rel(f));
  s.items.push_back(mean_item(s, c->col("eta"), c->col("mean"), c->col("se"), "", 0,
                              "lw 2 pt 7 ps 0.9 lc rgb \"#2166ac\"",
                              std::isfinite(ctx.R_max) ? "R = " + fmt_num(ctx.R_max, 4, Style::gnuplot) + " cm" : "largest R"));
  mark_etac(s, ctx.etac, "η_c", 1);
  s.settings << "set xlabel \"η\"\nset ylabel " << gp_quote(ylabel) << "\nset key top right\n"
             << "set autoscale xfix\nset offsets graph 0.03, graph 0.03, graph 0.25, 0   # margins; headroom for the key\n"
             << "set yrange [0:*]   # a non-negative quantity\n"
             << "set title " << gp_quote(ylabel + " against η") << "\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figures 5 and 8: one mean against eta per R

Figure mean_vs_eta_by_R(const Ctx& ctx, int number, const std::string& name, const std::string& title,
                        const std::string& caption, const std::string& ylabel, const std::optional<ValErr>& etac,
                        const char* etac_how) {
  Figure f;
  f.number = number;
  f.name = name;
  f.title = title;
  f.caption = caption + ", one curve per R (mean over events ± standard error)." +
              (etac ? " Dashed line and band: η<sub>c</sub> = " + fmt_pm(etac->value, etac->error, Style::html) + " (" +
                          etac_how + ") of " + ctx.largest_R_html() + "."
                    : std::string());
  const auto c = load(ctx, f, {"R", "eta", "mean"});
  if (!c) return f;
  const int R = c->col("R"), eta = c->col("eta"), mean = c->col("mean"), se = c->col("se");
  const auto Rs = groups(*c, R, [&](std::size_t r) { return std::isfinite(c->at(r, eta)) && std::isfinite(c->at(r, mean)); });
  if (Rs.empty()) {
    f.reason = "no finite values to plot.";
    return f;
  }
  Script s(csv_rel(f));
  for (std::size_t i = 0; i < Rs.size(); ++i) {
    const std::string style = "lw 2 pt " + std::to_string(point_type(i)) + " ps 0.8 lc rgb \"" + seq_color(i, Rs.size()) + "\"";
    s.items.push_back(mean_item(s, eta, mean, se, eq_filter(R, Rs[i]), R, style,
                                "R = " + fmt_num(Rs[i], 4, Style::gnuplot) + " cm"));
  }
  mark_etac(s, etac, "η_c", 1);
  s.settings << "set xlabel \"η\"\nset ylabel " << gp_quote(ylabel) << "\nset key top right\n"
             << "set autoscale xfix\nset offsets graph 0.03, graph 0.03, graph 0.3, 0   # margins; headroom for the key\n"
             << "set yrange [0:*]   # a non-negative quantity\n"
             << "set title " << gp_quote(ylabel + " against η for every R") << "\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figures 6 and 7: F(m), log-log

std::optional<Csv> load_F(const Ctx& ctx, Figure& f, const char* gname, std::vector<double>& gs) {
  auto c = load(ctx, f, {gname, "m", "F"});
  if (!c) return c;
  const int g = c->col(gname), m = c->col("m"), F = c->col("F");
  gs = groups(*c, g, [&](std::size_t r) { return finite_pos(c->at(r, m)) && finite_pos(c->at(r, F)); });
  if (gs.empty()) {
    f.reason = "no positive (m, F) pairs to draw on log axes.";
    return std::nullopt;
  }
  return c;
}

void loglog_F_settings(Script& s) {
  s.settings << "set logscale xy\nset format x \"10^{%L}\"\nset format y \"10^{%L}\"\n"
             << "set xlabel \"fragment mass m (g)\"\nset ylabel \"F(m)\"\n";
}

Figure fig06(const Ctx& ctx) {
  Figure f;
  f.number = 6;
  f.name = "fig06_F_eta";
  f.title = "Fragment mass distribution at several η";
  f.caption = "Fragment mass distribution F(m; η) at " + ctx.largest_R_html() +
              " for several η below (blue) and above (red) η<sub>c</sub>: fragments of all events at one η pooled, "
              "counts in logarithmic bins divided by the bin width and the number of fragments; log-log.";
  std::vector<double> etas;
  const auto c = load_F(ctx, f, "eta", etas);
  if (!c) return f;
  const int eta = c->col("eta"), m = c->col("m"), F = c->col("F");
  Script s(csv_rel(f));
  std::vector<double> below, above;
  for (const double e : etas) (ctx.etac && e > ctx.etac->value ? above : below).push_back(e);
  static constexpr double blue_far[3] = {8, 48, 107}, blue_near[3] = {107, 174, 214};
  static constexpr double red_near[3] = {244, 109, 67}, red_far[3] = {103, 0, 13};
  std::size_t k = 0;
  for (std::size_t i = 0; i < etas.size(); ++i) {
    const double e = etas[i];
    std::string color, side;
    if (!ctx.etac) {
      color = seq_color(i, etas.size());
    } else if (e <= ctx.etac->value) {
      const std::size_t j = i;
      color = mix(blue_far, blue_near, below.size() <= 1 ? 1.0 : static_cast<double>(j) / static_cast<double>(below.size() - 1));
      side = " (< η_c)";
    } else {
      const std::size_t j = i - below.size();
      color = mix(red_near, red_far, above.size() <= 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(above.size() - 1));
      side = " (> η_c)";
    }
    const std::string b = s.block({m, F, eta}, eq_filter(eta, e));
    s.items.push_back(b + " using 1:2 with linespoints lw 1.6 pt " + std::to_string(point_type(k++)) +
                      " ps 0.6 lc rgb \"" + color + "\" title " +
                      gp_quote("η = " + fmt_num(e, 3, Style::gnuplot) + side));
  }
  if (!ctx.etac) f.notes.push_back("η<sub>c</sub> is not available: the curves are not labelled below or above it.");
  loglog_F_settings(s);
  s.settings << "set key top right\nset title \"F(m; η)\"\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

Figure fig07(const Ctx& ctx) {
  Figure f;
  f.number = 7;
  f.name = "fig07_F_etac_by_R";
  f.title = "F(m; η<sub>c</sub>) for every R";
  f.caption = "Fragment mass distribution at η<sub>c</sub> (the grid point nearest η<sub>c</sub>), one curve per R; "
              "log-log.";
  std::vector<double> Rs;
  const auto c = load_F(ctx, f, "R", Rs);
  if (!c) return f;
  const int R = c->col("R"), m = c->col("m"), F = c->col("F");
  Script s(csv_rel(f));
  for (std::size_t i = 0; i < Rs.size(); ++i) {
    const std::string b = s.block({m, F, R}, eq_filter(R, Rs[i]));
    s.items.push_back(b + " using 1:2 with linespoints lw 1.6 pt " + std::to_string(point_type(i)) + " ps 0.6 lc rgb \"" +
                      seq_color(i, Rs.size()) + "\" title " + gp_quote("R = " + fmt_num(Rs[i], 4, Style::gnuplot) + " cm"));
  }
  const json* tau = member(ctx.a, "tau");
  const auto tv = val_err(tau);
  const auto win = tau ? range_of(member(*tau, "window")) : std::nullopt;
  const double b0 = tau ? num(*tau, "intercept") : kNaN;
  if (tv && win && std::isfinite(b0)) {
    const double n = num(*tau, "n");
    s.settings << "tau = " << g17(tv->value) << "\nb_tau = " << g17(b0) << "\n"
               << "ftau(x) = (x >= " << g17(win->first) << " && x <= " << g17(win->second)
               << ") ? exp(b_tau) * x**(-tau) : NaN\n";
    s.items.push_back("ftau(x) with lines lw 3 dt 1 lc rgb \"" + std::string(kFitColor) + "\" title " +
                      gp_quote("fit: τ = " + fmt_pm(tv->value, tv->error, Style::gnuplot) +
                               (std::isfinite(n) ? " (n = " + fmt_num(n, 6, Style::gnuplot) + ")" : "")));
    f.caption += " Line: the fitted power law F = e<sup>b</sup> m<sup>−τ</sup> of " + ctx.largest_R_html() +
                 " over its window m = " + fmt_num(win->first, 3, Style::html) + " … " +
                 fmt_num(win->second, 3, Style::html) + " g, τ = " + fmt_pm(tv->value, tv->error, Style::html) + ".";
  } else {
    f.notes.push_back(fit_note_missing("τ"));
    label_no_fit(s, "no τ fit could be made");
  }
  loglog_F_settings(s);
  s.settings << "set key top right\nset title \"F(m; η_c) for every R\"\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figure 9: moment scatter

Figure fig09(const Ctx& ctx) {
  Figure f;
  f.number = 9;
  f.name = "fig09_moments";
  f.title = "Moment scatter";
  f.caption = "Single-event moments M<sub>k</sub>/M<sub>1</sub> against M<sub>2</sub>/M<sub>1</sub> for k = 3 and 5 "
              "(one point per event, largest fragment of each body excluded), log-log, with the least-squares lines "
              "fitted above the stated threshold of M<sub>2</sub>/M<sub>1</sub>; their slopes estimate "
              "μ<sub>k</sub>/μ<sub>2</sub>.";
  const auto c = load(ctx, f, {"k", "x", "y"});
  if (!c) return f;
  const int k = c->col("k"), x = c->col("x"), y = c->col("y");
  const auto ks = groups(*c, k, [&](std::size_t r) { return finite_pos(c->at(r, x)) && finite_pos(c->at(r, y)); });
  if (ks.empty()) {
    f.reason = "no positive (x, y) pairs to draw on log axes.";
    return f;
  }
  Script s(csv_rel(f));
  const json* moments = member(ctx.a, "moments");
  static const char* colors[] = {"#2166ac", "#1b7837", "#762a83", "#8c510a"};
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const std::string ktext = fmt_num(ks[i], 3, Style::gnuplot);
    const std::string color = colors[i % 4];
    const std::string b = s.block({x, y, k}, eq_filter(k, ks[i]));
    s.items.push_back(b + " using 1:2 with points pt " + std::to_string(point_type(i)) + " ps 0.55 lc rgb \"" + color +
                      "\" title " + gp_quote("k = " + ktext));
    const json* fit = moments ? member(*moments, fmt_num(ks[i], 3, Style::html).c_str()) : nullptr;
    const auto slope = slope_of(fit);
    const double b0 = fit ? num(*fit, "intercept") : kNaN;
    if (slope && std::isfinite(b0)) {
      double thr = num(*fit, "threshold");
      if (!std::isfinite(thr)) thr = 0.0;
      const auto xs = span(*c, x, [&](std::size_t r) { return c->at(r, k) == ks[i]; });
      const std::string fn = "fm" + std::to_string(i);
      s.settings << fn << "(x) = (x >= " << g17(thr) << " && x <= " << g17(xs.second) << ") ? exp(" << g17(b0)
                 << ") * x**(" << g17(slope->value) << ") : NaN\n";
      const double n = num(*fit, "n");
      s.items.push_back(fn + "(x) with lines lw 2.5 lc rgb \"" + color + "\" title " +
                        gp_quote("slope " + fmt_pm(slope->value, slope->error, Style::gnuplot) +
                                 (std::isfinite(n) ? " (n = " + fmt_num(n, 6, Style::gnuplot) + ")" : "")));
      f.caption += " k = " + fmt_num(ks[i], 3, Style::html) + ": slope " + fmt_pm(slope->value, slope->error, Style::html) +
                   " for M<sub>2</sub>/M<sub>1</sub> ≥ " + fmt_num(thr, 3, Style::html) + ".";
    } else {
      f.notes.push_back("No moment fit for k = " + fmt_num(ks[i], 3, Style::html) +
                        " could be made (analysis.json gives none), so no line is drawn for it.");
    }
  }
  s.settings << "set logscale xy\nset format x \"10^{%L}\"\nset format y \"10^{%L}\"\n"
             << "set xlabel \"M_2/M_1\"\nset ylabel \"M_k/M_1\"\nset key top left font \",13\"\n"
             << "set title \"Moment scatter\"\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figure 15: where E_0 went, at the largest R

Figure fig15(const Ctx& ctx) {
  Figure f;
  f.number = 15;
  f.name = "fig15_energy_split";
  f.title = "Where the impact energy went";
  f.caption = "The split of E<sub>0</sub> at the end of the run at " + ctx.largest_R_html() +
              ", mean over events ± standard error: released by breaking (E<sub>R</sub>), translation and rigid "
              "rotation of the fragments, their internal vibration, elastic energy still stored in beams and "
              "contacts, and dissipation (contact damping, friction, relaxation damping). The parts sum to 1 "
              "up to the ledger error.";
  const auto c = load(ctx, f, {"R", "eta", "E_R", "K_trans", "K_rot", "K_internal", "U_stored", "E_diss"});
  if (!c) return f;
  Script s(csv_rel(f));
  const int R = c->col("R"), eta = c->col("eta");
  const std::string filter = eq_filter(R, ctx.R_max);
  const char* parts[][2] = {{"E_R", "E_R (breaking)"},         {"K_trans", "fragment translation"},
                            {"K_rot", "fragment rotation"},     {"K_internal", "internal vibration"},
                            {"U_stored", "stored elastic"},     {"E_diss", "dissipated"}};
  for (std::size_t i = 0; i < std::size(parts); ++i) {
    const std::string col = parts[i][0];
    const std::string style = "lw 2 pt " + std::to_string(point_type(i)) + " ps 0.8 lc rgb \"" + seq_color(i, std::size(parts)) + "\"";
    // The filtered column must be among the columns read (gnuplot evaluates only those).
    s.items.push_back(mean_item(s, eta, c->col(col), c->col(col + "_se"), filter, R, style, parts[i][1]));
  }
  mark_etac(s, ctx.etac, "η_c", 1);
  s.settings << "set xlabel \"η\"\nset ylabel \"fraction of E_0\"\nset key outside bottom center horizontal maxcols 3\n"
             << "set autoscale xfix\nset offsets graph 0.03, graph 0.03, graph 0.3, 0\nset yrange [0:*]\n"
             << "set title \"Where E_0 went\"\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figure 17: <eps_R> of every variant

Figure fig17(const Ctx& ctx) {
  Figure f;
  f.number = 17;
  f.name = "variants_epsR";
  f.title = "Released fraction for every variant";
  f.caption = "⟨ε<sub>R</sub>⟩ against η at " + ctx.largest_R_html() +
              " for every variant of [study.vary], each on the η axis of its own calibrated E<sub>s</sub> "
              "(mean over events ± standard error).";
  const json* names = member(ctx.a, "variants");
  if (!names || !names->is_array() || names->size() < 2) {
    f.reason = "the study has no variants.";
    return f;
  }
  const auto c = load(ctx, f, {"variant", "eta", "mean"});
  if (!c) return f;
  const int v = c->col("variant"), eta = c->col("eta"), mean = c->col("mean"), se = c->col("se");
  const auto vs = groups(*c, v, [&](std::size_t r) { return std::isfinite(c->at(r, mean)); });
  Script s(csv_rel(f));
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const auto k = static_cast<std::size_t>(vs[i]);
    const std::string name = k < names->size() ? (*names)[k].value("name", std::string("?")) : std::string("?");
    const std::string style = std::string(k == 0 ? "lw 3 dt 1" : "lw 1.5") + " pt " + std::to_string(point_type(i)) +
                              " ps 0.7 lc rgb \"" + (k == 0 ? std::string("#000000") : seq_color(i, vs.size())) + "\"";
    // Key names hold underscores: no enhanced-text subscripts in them.
    s.items.push_back(mean_item(s, eta, mean, se, eq_filter(v, vs[i]), v, style, name) + " noenhanced");
  }
  s.settings << "set xlabel \"η\"\nset ylabel \"<ε_R>\"\nset key outside bottom center horizontal maxcols 3 font \",11\"\n"
             << "set bmargin " << 4 + 1.2 * static_cast<double>((vs.size() + 2) / 3) << "   # room for the key\n"
             << "set autoscale xfix\n"
             << "set offsets graph 0.03, graph 0.03, graph 0.1, 0\nset yrange [0:*]\n"
             << "set title \"<ε_R> against η for every variant\"\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---- figures 10 and 11: exponent fits against |eta - eta_c|

Figure exponent_fit(const Ctx& ctx, int number, const std::string& name, const char* key, const std::string& sym_html,
                    const std::string& sym_gp, double sign, const std::string& ylabel, const std::string& caption) {
  Figure f;
  f.number = number;
  f.name = name;
  f.title = "The " + sym_html + " fit";
  f.caption = caption;
  const auto c = load(ctx, f, {"d", "y", "used"});
  if (!c) return f;
  const int d = c->col("d"), y = c->col("y"), used = c->col("used");
  auto ok = [&](std::size_t r) { return finite_pos(c->at(r, d)) && finite_pos(c->at(r, y)); };
  bool any_in = false, any_out = false;
  for (std::size_t r = 0; r < c->rows.size(); ++r) {
    if (!ok(r)) continue;
    (c->at(r, used) == 1.0 ? any_in : any_out) = true;
  }
  if (!any_in && !any_out) {
    f.reason = "no positive (d, y) pairs to draw on log axes.";
    return f;
  }
  Script s(csv_rel(f));
  if (any_in) {
    const std::string b = s.block({d, y, used}, eq_filter(used, 1.0));
    s.items.push_back(b + " using 1:2 with points pt 7 ps 1.1 lc rgb \"#2166ac\" title \"in the fit window\"");
  }
  if (any_out) {
    const std::string b = s.block({d, y, used}, "!(" + eq_filter(used, 1.0) + ")");
    s.items.push_back(b + " using 1:2 with points pt 6 ps 1.1 lc rgb \"#777777\" title \"outside the window\"");
  }
  const json* fit = member(ctx.a, key);
  const auto v = val_err(fit);
  const auto win = fit ? range_of(member(*fit, "window")) : std::nullopt;
  const double b0 = fit ? num(*fit, "intercept") : kNaN;
  if (v && win && std::isfinite(b0)) {
    const double n = num(*fit, "n");
    s.settings << "fexp(x) = (x >= " << g17(win->first) << " && x <= " << g17(win->second) << ") ? exp(" << g17(b0)
               << ") * x**(" << g17(sign * v->value) << ") : NaN\n";
    s.items.push_back("fexp(x) with lines lw 3 lc rgb \"" + std::string(kFitColor) + "\" title " +
                      gp_quote("fit: " + sym_gp + " = " + fmt_pm(v->value, v->error, Style::gnuplot) +
                               (std::isfinite(n) ? " (n = " + fmt_num(n, 6, Style::gnuplot) + ")" : "")));
    f.caption += " Line: the fit over |η − η<sub>c</sub>| = " + fmt_num(win->first, 3, Style::html) + " … " +
                 fmt_num(win->second, 3, Style::html) + ", " + sym_html + " = " + fmt_pm(v->value, v->error, Style::html) +
                 (std::isfinite(n) ? " (" + fmt_num(n, 6, Style::html) + " points)" : "") + ".";
  } else {
    f.notes.push_back(fit_note_missing(sym_html.c_str()));
    label_no_fit(s, "no " + sym_gp + " fit could be made");
  }
  s.settings << "set logscale xy\nset format x \"10^{%L}\"\nset format y \"10^{%L}\"\n"
             << log_tics("x", span(*c, d, ok).first, span(*c, d, ok).second)
             << log_tics("y", span(*c, y, ok).first, span(*c, y, ok).second)
             << "set xlabel \"|η − η_c|\"\nset ylabel " << gp_quote(ylabel) << "\nset key bottom left\n"
             << "set title " << gp_quote("The " + sym_gp + " fit") << "\n";
  run_gnuplot(ctx, f, s, *c);
  return f;
}

// ---------------------------------------------------------------- tables

std::string row(std::initializer_list<std::string> cells, bool header = false) {
  std::string s = "<tr>";
  bool first = true;
  for (const auto& c : cells) {
    const char* tag = header ? "th" : (first ? "th" : "td");
    s += std::string("<") + tag + (header || first ? "" : " class=\"num\"") + ">" + c + "</" + tag + ">";
    first = false;
  }
  return s + "</tr>\n";
}

/// ", R = 20 cm" when the analysis names the radius of the calibration (older analyses do not).
std::string calibration_radius_text(const json& a) {
  const double R = num(a, "calibration_R");
  return std::isfinite(R) ? ", R = " + fmt_num(R, 4, Style::html) + " cm" : "";
}

std::string kv_table(const json* obj) {
  if (obj == nullptr || !obj->is_object() || obj->empty()) return "<p class=\"note\">Not given in analysis.json.</p>\n";
  std::string s = "<table>\n";
  for (const auto& [k, v] : obj->items()) s += row({html_escape(k), json_html(v)});
  return s + "</table>\n";
}

std::string table12(const Ctx& ctx) {
  const json& a = ctx.a;
  std::string s = "<section id=\"table12\" class=\"table\">\n<h2>Table 12. Material, lattice and measured energies</h2>\n"
                  "<div class=\"tables\">\n";
  s += "<div><h3>Material</h3>\n" + kv_table(member(a, "material")) + "</div>\n";
  s += "<div><h3>Lattice</h3>\n" + kv_table(member(a, "lattice")) + "</div>\n";

  s += "<div><h3>Energy per broken beam E<sub>s</sub></h3>\n<table>\n";
  const auto cal = val_err(member(a, "E_s_calibration"));
  const auto pooled = val_err(member(a, "E_s_pooled"));
  s += row({"E<sub>s</sub> from the calibration at η = " + fmt_num(num(a, "calibration_eta"), 3, Style::html) +
                calibration_radius_text(a) + " (erg): fixes the η axis",
            fmt_ve(cal, Style::html)});
  s += row({"mean energy per break of all grid events, pooled (erg): a diagnostic, see Figure 14",
            fmt_ve(pooled, Style::html)});
  const double rel = num(a, "E_s_pooled_relative_change");
  s += row({"relative difference (pooled − calibration) / calibration",
            std::isfinite(rel) ? fmt_num(100.0 * rel, 3, Style::html) + " %" : "—"});
  double Eb = scalar_for_largest_R(member(a, "E_b"), "E_b");
  if (std::isfinite(Eb)) s += row({"E<sub>b</sub>, breaking energy of one beam (erg)", fmt_num(Eb, 4, Style::html)});
  s += "</table>\n</div>\n";

  s += "<div><h3>Damage threshold</h3>\n";
  const json* thr = member(a, "threshold");
  if (thr != nullptr && thr->is_array() && !thr->empty()) {
    s += "<table>\n" + row({"R (cm)", "E<sub>d</sub> (erg)", "η<sub>0</sub> = (E<sub>d</sub>/E<sub>b</sub>)<sup>1/2</sup>", "events"}, true);
    for (const auto& t : *thr) {
      const double Ed = num(t, "E_d"), Ede = num(t, "E_d_error"), eta0 = num(t, "eta_0");
      double eta0e = num(t, "eta_0_error");
      // eta_0 = sqrt(E_d / E_b): its relative error is half that of E_d.
      if (!std::isfinite(eta0e) && std::isfinite(Ede) && finite_pos(Ed)) eta0e = 0.5 * eta0 * Ede / Ed;
      s += row({fmt_num(num(t, "R"), 4, Style::html), fmt_pm(Ed, Ede, Style::html), fmt_pm(eta0, eta0e, Style::html),
                fmt_num(num(t, "n"), 6, Style::html)});
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"note\">Not given in analysis.json.</p>\n";
  }
  s += "</div>\n";

  s += "<div><h3>Impact velocities</h3>\n<table>\n";
  const auto v0 = range_of(member(a, "v0_range"));
  s += row({"v<sub>0</sub> range (cm/s)",
            v0 ? fmt_num(v0->first, 4, Style::html) + " … " + fmt_num(v0->second, 4, Style::html) : "—"});
  if (const json* radii = member(a, "radii")) s += row({"radii R (cm)", json_html(*radii)});
  if (const json* ev = member(a, "events")) s += row({"events", json_html(*ev)});
  s += "</table>\n</div>\n</div>\n</section>\n";
  return s;
}

std::string window_text(const json* fit, const char* unit) {
  if (fit == nullptr) return "—";
  const auto w = range_of(member(*fit, "window"));
  if (!w) return "—";
  return fmt_num(w->first, 3, Style::html) + " … " + fmt_num(w->second, 3, Style::html) + unit;
}

std::string table13(const Ctx& ctx) {
  const json& a = ctx.a;
  std::string s = "<section id=\"table13\" class=\"table\">\n<h2>Table 13. Exponents and scaling relations</h2>\n"
                  "<div class=\"tables single\">\n<div><h3>Measured</h3>\n<table>\n" +
                  row({"quantity", "value ± error", "fit window", "points"}, true);
  struct Exp {
    const char* key;
    const char* label;
    const char* unit;
  };
  static const Exp exps[] = {
      {"tau", "τ: −slope of log F(m; η<sub>c</sub>) against log m (largest R)", " g"},
      {"beta", "β: slope of log ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ against log |η − η<sub>c</sub>|, η &lt; η<sub>c</sub>", ""},
      {"gamma", "γ: −slope of log ⟨M<sub>2</sub>/M<sub>1</sub>⟩ against log |η − η<sub>c</sub>|, η &gt; η<sub>c</sub>", ""},
  };
  for (const auto& e : exps) {
    const json* fit = member(a, e.key);
    const auto v = val_err(fit);
    s += row({e.label, v ? fmt_ve(v, Style::html) : "— (the fit could not be made)", window_text(fit, e.unit),
              fit ? fmt_num(num(*fit, "n"), 6, Style::html) : "—"});
  }
  s += row({"η<sub>c</sub> from the maximum of ⟨ε<sub>R</sub>⟩", fmt_ve(ctx.etac, Style::html), "", ""});
  s += row({"η<sub>c</sub> from the maximum of ⟨M<sub>2</sub>/M<sub>1</sub>⟩", fmt_ve(ctx.etac_m2, Style::html), "", ""});
  const auto tau = val_err(member(a, "tau"));
  if (const json* moments = member(a, "moments"); moments && moments->is_object()) {
    for (const auto& [k, fit] : moments->items()) {
      const auto slope = slope_of(&fit);
      const double kk = std::strtod(k.c_str(), nullptr);
      std::string label = "μ<sub>" + html_escape(k) + "</sub>/μ<sub>2</sub>: slope of the k = " + html_escape(k) +
                          " moment scatter";
      std::string value = slope ? fmt_ve(slope, Style::html) : "— (the fit could not be made)";
      // Gap scaling: mu_k / mu_2 = (1 + k - tau) / (3 - tau); d/dtau = (k - 2) / (3 - tau)^2.
      if (tau && tau->value != 3.0) {
        const double q = 3.0 - tau->value;
        const double pred = (1.0 + kk - tau->value) / q;
        const double pe = std::fabs(kk - 2.0) / (q * q) * tau->error;
        value += "<br><span class=\"sub\">from τ: (1 + k − τ)/(3 − τ) = " + fmt_pm(pred, pe, Style::html) + "</span>";
      }
      const double thr = num(fit, "threshold");
      s += row({label, value,
                std::isfinite(thr) ? "M<sub>2</sub>/M<sub>1</sub> ≥ " + fmt_num(thr, 3, Style::html) : "—",
                fmt_num(num(fit, "n"), 6, Style::html)});
    }
  }
  s += "</table>\n</div>\n";

  s += "<div><h3>Scaling relations</h3>\n<p class=\"sub\">Each row derives the other exponents from the pair it "
       "names (STUDY.md section 4), with propagated errors.</p>\n";
  const json* sc = member(a, "scaling");
  const json* exact = member(a, "exact_percolation");
  const bool rows = sc && sc->is_array() && !sc->empty();
  if (rows || exact) {
    bool with_dev = false;
    if (rows) {
      for (const auto& r : *sc) with_dev = with_dev || member(r, "deviation") != nullptr;
    }
    s += "<table>\n<tr><th>from</th><th>σ</th><th>τ</th><th>β</th><th>γ</th><th>α</th>" +
         std::string(with_dev ? "<th>deviation (σ units)</th>" : "") + "</tr>\n";
    auto cells = [&](const json& r) {
      std::string t;
      for (const char* k : {"sigma", "tau", "beta", "gamma", "alpha"})
        t += "<td class=\"num\">" + fmt_ve(val_err(member(r, k)), Style::html) + "</td>";
      return t;
    };
    if (rows) {
      for (const auto& r : *sc) {
        const json* from = member(r, "from");
        s += "<tr><th>" + (from ? json_html(*from) : std::string("—")) + "</th>" + cells(r);
        if (with_dev) s += "<td class=\"num\">" + fmt_num(num(r, "deviation"), 3, Style::html) + "</td>";
        s += "</tr>\n";
      }
    }
    if (exact) {
      s += "<tr class=\"exact\"><th>exact, 2D percolation</th>" + cells(*exact) + (with_dev ? "<td></td>" : "") + "</tr>\n";
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"note\">No scaling relations in analysis.json.</p>\n";
  }
  s += "</div>\n</div>\n";
  if (const json* perc = member(a, "percolation")) {
    s += "<details><summary>Reference: bond percolation on square lattices (analysis.json <code>percolation</code>)"
         "</summary>\n<pre>" + html_escape(perc->dump(2)) + "</pre>\n</details>\n";
  }
  s += "</section>\n";
  return s;
}

// ---------------------------------------------------------------- run checks

/// A count as a plain integer (rounded), "—" when not finite.
std::string whole(double v) { return std::isfinite(v) ? fixed(std::round(v), 0) : missing_text(Style::html); }

/// "R = 10 cm, η = 0.3" of one entry of analysis.json grid_points.
std::string point_label(const json& g) {
  return "R = " + fmt_num(num(g, "R"), 4, Style::html) + " cm, η = " + fmt_num(num(g, "eta"), 3, Style::html);
}

/// The grid points with capped events, from analysis.json grid_points.
std::vector<const json*> capped_points(const json& a) {
  std::vector<const json*> out;
  if (const json* gp = member(a, "grid_points"); gp && gp->is_array()) {
    for (const auto& g : *gp) {
      if (num(g, "capped") > 0) out.push_back(&g);
    }
  }
  return out;
}

/// The warning at the top of the page when any event reached the time cap; empty otherwise.
std::string capped_warning(const json& a) {
  const auto points = capped_points(a);
  const double calibration = num(a, "capped_calibration_events");
  const bool cal = std::isfinite(calibration) && calibration > 0;
  if (points.empty() && !cal) return "";
  double total = 0.0;
  std::string where;
  for (const json* g : points) {
    total += num(*g, "capped");
    where += std::string(where.empty() ? "" : "; ") + point_label(*g) + " (" + whole(num(*g, "capped")) +
             " of " + whole(num(*g, "events")) + ")";
  }
  std::string s = "<div class=\"warning\" id=\"capped-warning\"><b>Warning:</b> ";
  if (!points.empty()) {
    s += whole(total) + (total == 1 ? " event" : " events") +
         " reached the time cap before relaxing, and " + (total == 1 ? "is" : "are") +
         " kept in the averages: " + where + ".";
  }
  if (cal) {
    s += std::string(points.empty() ? "" : " ") + whole(calibration) +
         " calibration event" + (calibration == 1 ? "" : "s") + " reached the time cap (E<sub>s</sub> from the "
         "calibration includes " + (calibration == 1 ? "it" : "them") + ").";
  }
  return s + " See <a href=\"#run-checks\">Run checks</a>.</div>\n";
}

std::string run_checks(const Ctx& ctx) {
  const json& a = ctx.a;
  std::string s = "<section id=\"run-checks\" class=\"table\">\n<h2>Run checks</h2>\n"
                  "<p class=\"sub\">Per grid point: the events, how many of them reached the time cap (MODEL.md "
                  "section 7; they are kept in every average and flagged here), and the largest ledger error, "
                  "max |E<sub>0</sub> − ledger terms| / E<sub>0</sub> over each run.</p>\n";
  const json* gp = member(a, "grid_points");
  if (gp == nullptr || !gp->is_array() || gp->empty()) {
    return s + "<p class=\"note\">Not given in analysis.json (an analysis of an older fragsim): run fragsim analyze "
               "again.</p>\n</section>\n";
  }
  const double total = num(a, "capped_events");
  if (capped_points(a).empty()) s += "<p>No grid event reached the time cap.</p>\n";
  else s += "<p class=\"note\">" + whole(total) + (total == 1 ? " grid event" : " grid events") +
            " reached the time cap (rows marked).</p>\n";
  s += "<div class=\"tables\">\n<div><h3>Events per grid point</h3>\n<table>\n" +
       row({"R (cm)", "η", "events", "capped", "largest ledger error"}, true);
  for (const auto& g : *gp) {
    std::string r = row({fmt_num(num(g, "R"), 4, Style::html), fmt_num(num(g, "eta"), 3, Style::html),
                         whole(num(g, "events")), whole(num(g, "capped")),
                         fmt_num(num(g, "max_rel_error"), 2, Style::html)});
    if (num(g, "capped") > 0) r.insert(3, " class=\"capped\"");
    s += r;
  }
  s += "</table>\n</div>\n<div><h3>Run length per R</h3>\n";
  const json* rl = member(a, "run_length");
  if (rl != nullptr && rl->is_array() && !rl->empty()) {
    s += "<table>\n" + row({"R (cm)", "events", "capped", "median run length (wave crossings, t<sub>sim</sub> c / 2R)", "median steps"}, true);
    for (const auto& r : *rl) {
      s += row({fmt_num(num(r, "R"), 4, Style::html), whole(num(r, "events")),
                whole(num(r, "capped")), fmt_num(num(r, "median_wave_crossings"), 3, Style::html),
                whole(num(r, "median_steps"))});
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"note\">Not given in analysis.json.</p>\n";
  }
  return s + "</div>\n</div>\n</section>\n";
}

// ---------------------------------------------------------------- the page

const char* kCss = R"(
:root { color-scheme: light; }
* { box-sizing: border-box; }
body { margin: 0; background: #f4f4f0; color: #1d1d1d;
  font-family: system-ui, -apple-system, "Segoe UI", "DejaVu Sans", "Liberation Sans", Helvetica, Arial, sans-serif;
  font-size: 16px; line-height: 1.5; }
main { max-width: 1560px; margin: 0 auto; padding: 1.2rem 2rem 3rem; }
header h1 { font-size: 1.9rem; margin: 0.3rem 0 0.1rem; }
header p { margin: 0; color: #555; }
h2 { font-size: 1.35rem; margin: 2.2rem 0 0.8rem; padding-bottom: 0.2rem; border-bottom: 2px solid #d5d5cc; }
h3 { font-size: 1.05rem; margin: 0.2rem 0 0.5rem; }
a { color: #1f5fa8; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; }
pre { background: #fff; border: 1px solid #ddd; border-radius: 4px; padding: 0.7rem 0.9rem; overflow: auto;
  font-size: 0.85rem; line-height: 1.35; max-height: 32rem; }
dl.kv { display: grid; grid-template-columns: max-content 1fr; gap: 0.25rem 1.2rem; margin: 0 0 1rem; }
dl.kv dt { font-weight: 600; } dl.kv dd { margin: 0; }
details summary { cursor: pointer; font-weight: 600; margin: 0.4rem 0; }
.grid { display: grid; grid-template-columns: minmax(0, 1fr); gap: 1.3rem; }
.tables { display: grid; grid-template-columns: minmax(0, 1fr); gap: 1.3rem; align-items: start; }
@media (min-width: 1100px) {
  .grid, .tables { grid-template-columns: repeat(2, minmax(0, 1fr)); }
  .tables.single { grid-template-columns: minmax(0, 1fr); }
}
figure.fig { margin: 0; background: #fff; border: 1px solid #dcdcd4; border-radius: 6px; padding: 0.8rem;
  display: flex; flex-direction: column; }
figure.fig img { display: block; max-width: 100%; height: auto; margin: 0 auto; }
figure.wide { grid-column: 1 / -1; }
figure.skipped:not(.wide) { align-self: start; }
.pics { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 0.8rem; }
.pics figure { margin: 0; text-align: center; }
.pics img { max-height: 34rem; width: auto; }
.pics figcaption { font-weight: 600; margin-top: 0.2rem; }
figcaption { font-size: 0.95rem; margin-top: 0.6rem; }
.links { display: block; margin-top: 0.35rem; font-size: 0.9rem; }
.links a { margin-right: 1em; }
.note { color: #8a4b00; }
.sub { color: #555; font-size: 0.9rem; }
.placeholder { flex: 1; min-height: 12rem; display: flex; flex-direction: column; justify-content: center;
  padding: 1.5rem; border: 2px dashed #d9b26a; border-radius: 6px; background: #fff9ea; color: #6b4600; }
.placeholder pre { max-height: 14rem; }
.notice { background: #fff9ea; border: 1px solid #e5c98c; border-radius: 6px; padding: 0.6rem 1rem; }
.notice ul { margin: 0.3rem 0; }
.warning { background: #fdecea; border: 1px solid #d9928a; border-left: 6px solid #b3261e; border-radius: 6px;
  padding: 0.6rem 1rem; margin: 1rem 0; color: #5f1410; }
tbody tr.capped th, tbody tr.capped td { background: #fdecea; }
table { border-collapse: collapse; background: #fff; font-size: 0.95rem; width: 100%; }
th, td { border: 1px solid #d5d5d5; padding: 0.3rem 0.65rem; text-align: left; vertical-align: top; }
tr:first-child th { background: #ecece6; }
td.num { font-variant-numeric: tabular-nums; white-space: nowrap; }
.tables > div { overflow-x: auto; }
tbody tr:nth-child(even) td { background: #fafaf8; }
tr.exact th, tr.exact td { background: #eef4fb; }
footer { margin-top: 2.5rem; color: #666; font-size: 0.85rem; }
)";

std::string figure_html(const Figure& f) {
  const std::string id = "fig" + num_str(f.number);
  std::string s = "<figure id=\"" + id + "\" class=\"fig" + std::string(f.number == 1 ? " wide" : "") +
                  (f.status != Figure::Status::drawn ? " skipped" : "") + "\">\n";
  const std::string head = "<b>Figure " + std::to_string(f.number) + ". " + f.title + ".</b> ";
  if (f.status == Figure::Status::drawn && f.number == 1) {
    s += "<div class=\"pics\">\n";
    for (const auto& p : f.pictures) {
      s += "<figure><a href=\"" + html_escape(p.link) + "\"><img src=\"" + html_escape(p.image) +
           "\" alt=\"final state, " + p.label + "\"></a><figcaption>" + p.label + "</figcaption></figure>\n";
    }
    s += "</div>\n<figcaption>" + head + f.caption + "</figcaption>\n";
  } else if (f.status == Figure::Status::drawn) {
    s += "<a href=\"" + f.vector + "\"><img src=\"" + f.image + "\" width=\"" + std::to_string(kWidthPx) +
         "\" height=\"" + std::to_string(kHeightPx) + "\" alt=\"Figure " + std::to_string(f.number) + "\"></a>\n";
    s += "<figcaption>" + head + f.caption;
    for (const auto& n : f.notes) s += " <span class=\"note\">" + n + "</span>";
    s += "<span class=\"links\"><a href=\"" + f.vector + "\">SVG</a><a href=\"" + f.image + "\">PNG</a><a href=\"" +
         csv_rel(f) + "\">data (CSV)</a><a href=\"" + f.name + ".gp\">gnuplot script</a></span></figcaption>\n";
  } else {
    const char* what = f.status == Figure::Status::failed ? "failed" : "skipped";
    s += "<div class=\"placeholder\"><p><b>Figure " + std::to_string(f.number) + " " + what + ":</b> " + f.reason +
         "</p></div>\n";
    s += "<figcaption>" + head + "Would show: " + f.caption;
    if (f.has_csv && f.status == Figure::Status::failed) {
      s += "<span class=\"links\"><a href=\"" + csv_rel(f) + "\">data (CSV)</a><a href=\"" + f.name +
           ".gp\">gnuplot script</a></span>";
    }
    s += "</figcaption>\n";
  }
  return s + "</figure>\n";
}

/// "v ± e" of a {"value", "error"} member.
std::string ve_html(const json& j, const char* key) { return fmt_ve(val_err(member(j, key)), Style::html); }

/// The results at a glance: what a reader looks for first (docs/STUDY.md section 6).
std::string at_a_glance(const Ctx& ctx) {
  const json& a = ctx.a;
  std::string s = "<section id=\"glance\" class=\"table\">\n<h2>Results at a glance</h2>\n<div class=\"tables\">\n";
  s += "<div><h3>Material and transition</h3>\n<table>\n";
  s += row({"E<sub>s</sub> (calibration at η = " + fmt_num(num(a, "calibration_eta"), 3, Style::html) +
                calibration_radius_text(a) + ", erg)",
            fmt_num(num(a, "E_s_calibration"), 4, Style::html)});
  if (const json* thr = member(a, "threshold"); thr && thr->is_array()) {
    for (const auto& t : *thr)
      s += row({"η<sub>0</sub> at R = " + fmt_num(num(t, "R"), 4, Style::html) + " cm",
                fmt_pm(num(t, "eta_0"), num(t, "eta_0_error"), Style::html)});
  }
  if (const json* per = member(a, "eta_c_by_R"); per && per->is_array()) {
    for (const auto& r : *per) {
      s += row({"η<sub>c</sub> at R = " + fmt_num(num(r, "R"), 4, Style::html) + " cm: max ⟨ε<sub>R</sub>⟩ / max ⟨M<sub>2</sub>/M<sub>1</sub>⟩",
                ve_html(r, "eta_c_epsR") + " / " + ve_html(r, "eta_c_M2M1")});
    }
  }
  if (const json* ex = member(a, "eta_c_extrapolation"); ex && ex->is_object()) {
    for (const auto& [est, forms] : ex->items()) {
      for (const auto& [form, fit] : forms.items()) {
        if (fit.is_null()) continue;
        s += row({"η<sub>c</sub>(R → ∞), " + html_escape(est) + ", fitted a + b " + html_escape(form),
                  fmt_pm(num(fit, "intercept"), num(fit, "intercept_error"), Style::html)});
      }
    }
  }
  s += "</table>\n</div>\n<div><h3>Exponents (" + ctx.largest_R_html() + ")</h3>\n<table>\n";
  for (const char* k : {"beta", "gamma", "tau"}) {
    const json* fit = member(a, k);
    s += row({k, fit && !fit->is_null() ? fmt_pm(num(*fit, "value"), num(*fit, "error"), Style::html) +
                                              " (n = " + fmt_num(num(*fit, "n"), 4, Style::html) + ")"
                                        : "not measurable"});
  }
  if (const json* m = member(a, "moments"); m && m->is_object()) {
    for (const char* k : {"3", "5"}) {
      const json* f = member(*m, k);
      s += row({std::string("μ<sub>") + k + "</sub>/μ<sub>2</sub> (gap scaling: " +
                    (f && !f->is_null() ? fmt_pm(num(*f, "prediction"), num(*f, "prediction_error"), Style::html) : "—") + ")",
                f && !f->is_null() ? fmt_pm(num(*f, "slope"), num(*f, "error"), Style::html) : "not measurable"});
    }
  }
  s += "</table>\n<p class=\"sub\">Scaling relations: <a href=\"#table13\">Table 13</a>. Flagged events: "
       "<a href=\"#run-checks\">Run checks</a> (" + fmt_num(num(a, "capped_events"), 6, Style::html) +
       " capped grid events).</p>\n</div>\n</div>\n</section>\n";
  return s;
}

/// Finite size: eta_c, the <M_2/M_1> peak and tau by R; tau against its window; the
/// moment-scatter slopes against their threshold (docs/STUDY.md sections 4 and 5).
std::string finite_size_tables(const Ctx& ctx) {
  const json& a = ctx.a;
  std::string s = "<section id=\"finite-size\" class=\"table\">\n<h2>Finite size and the fit windows</h2>\n"
                  "<div class=\"tables\">\n";
  if (const json* per = member(a, "eta_c_by_R"); per && per->is_array()) {
    s += "<div><h3>By radius</h3>\n<table>\n" +
         row({"R (cm)", "η<sub>c</sub> (max ⟨ε<sub>R</sub>⟩)", "η<sub>c</sub> (max ⟨M<sub>2</sub>/M<sub>1</sub>⟩)",
              "max ⟨ε<sub>R</sub>⟩", "peak ⟨M<sub>2</sub>/M<sub>1</sub>⟩ (g)", "peak width (FWHM in η)",
              "⟨M<sub>max</sub>/M<sub>tot</sub>⟩ at η<sub>c</sub>", "τ", "τ window (g)"},
             true);
    for (const auto& r : *per) {
      const json* tau = member(r, "tau");
      const auto win = tau && !tau->is_null() ? range_of(member(*tau, "window")) : std::nullopt;
      s += row({fmt_num(num(r, "R"), 4, Style::html), ve_html(r, "eta_c_epsR"), ve_html(r, "eta_c_M2M1"),
                fmt_num(num(r, "epsR_max"), 3, Style::html), fmt_num(num(r, "M2M1_peak_height"), 3, Style::html),
                fmt_num(num(r, "M2M1_peak_width"), 3, Style::html), ve_html(r, "order_at_eta_c"),
                tau && !tau->is_null() ? fmt_pm(num(*tau, "value"), num(*tau, "error"), Style::html) : "—",
                win ? fmt_num(win->first, 3, Style::html) + " … " + fmt_num(win->second, 3, Style::html) : "—"});
    }
    s += "</table>\n";
    if (const json* ps = member(a, "M2M1_peak_scaling"); ps && ps->is_object()) {
      s += "<table>\n" + row({"power law in R", "exponent", "points"}, true);
      for (const auto& [k, fit] : ps->items()) {
        if (fit.is_null()) continue;
        s += row({html_escape(k), fmt_pm(num(fit, "slope"), num(fit, "slope_error"), Style::html),
                  fmt_num(num(fit, "n"), 3, Style::html)});
      }
      s += "</table>\n";
    }
    s += "</div>\n";
  }
  if (const json* tw = member(a, "tau_windows"); tw && tw->is_array() && !tw->empty()) {
    s += "<div><h3>τ against its window (" + ctx.largest_R_html() + ")</h3>\n<p class=\"sub\">Lower edge in mean "
         "polygon masses, upper edge in units of the cut-off mass m<sub>ξ</sub> = ⟨M<sub>3</sub>/M<sub>2</sub>⟩ = " +
         fmt_num(num(a, "tau_cutoff_mass"), 3, Style::html) + " g at the grid point of F(m; η<sub>c</sub>).</p>\n<table>\n" +
         row({"lower (polygons)", "upper (× m<sub>ξ</sub>)", "window (g)", "τ", "bins"}, true);
    for (const auto& w : *tw) {
      const auto win = range_of(member(w, "window"));
      s += row({fmt_num(num(w, "lo_polygons"), 3, Style::html), fmt_num(num(w, "hi_cutoff"), 3, Style::html),
                win ? fmt_num(win->first, 3, Style::html) + " … " + fmt_num(win->second, 3, Style::html) : "—",
                fmt_pm(num(w, "tau"), num(w, "error"), Style::html), fmt_num(num(w, "n"), 3, Style::html)});
    }
    s += "</table>\n</div>\n";
  }
  if (const json* mt = member(a, "moment_thresholds"); mt && mt->is_array() && !mt->empty()) {
    s += "<div><h3>Moment-scatter slopes against the threshold</h3>\n<p class=\"sub\">Events with "
         "M<sub>2</sub>/M<sub>1</sub> at least the fraction of the largest one at " + ctx.largest_R_html() +
         ".</p>\n<table>\n" + row({"fraction", "threshold (g)", "μ<sub>3</sub>/μ<sub>2</sub>", "μ<sub>5</sub>/μ<sub>2</sub>", "events"}, true);
    for (const auto& t : *mt) {
      s += row({fmt_num(num(t, "fraction"), 3, Style::html), fmt_num(num(t, "threshold"), 3, Style::html),
                ve_html(t, "mu3_mu2"), ve_html(t, "mu5_mu2"), fmt_num(num(t, "n"), 4, Style::html)});
    }
    s += "</table>\n</div>\n";
  }
  s += "</div>\n</section>\n";
  return s;
}

/// The variants of [study.vary] side by side (docs/STUDY.md section 9).
std::string variants_table(const Ctx& ctx) {
  const json* v = member(ctx.a, "variants");
  if (!v || !v->is_array() || v->size() < 2) return {};
  std::string s = "<section id=\"variants\" class=\"table\">\n<h2>Variants</h2>\n<p class=\"sub\">One key changed at a "
                  "time from the base configuration; each variant has its own calibration of E<sub>s</sub> and its "
                  "own η axis. At " + ctx.largest_R_html() + "; errors are bootstrap (η<sub>c</sub>) or standard errors.</p>\n<table>\n";
  s += row({"variant", "events", "E<sub>s</sub> (erg)", "η<sub>0</sub>", "η<sub>c</sub> (ε<sub>R</sub>)",
            "η<sub>c</sub> (M<sub>2</sub>/M<sub>1</sub>)", "max ⟨ε<sub>R</sub>⟩", "⟨M<sub>max</sub>/M<sub>tot</sub>⟩ at η<sub>c</sub>",
            "⟨M<sub>max</sub>/M<sub>tot</sub>⟩ at η = 1.5", "τ", "jet share of E<sub>0</sub> at η = 1", "bending-dominated breaks",
            "breaks under compression", "capped"},
           true);
  for (const auto& r : *v) {
    const json* tau = member(r, "tau");
    auto share = [&](const char* k) {
      const double x = num(r, k);
      return std::isfinite(x) ? fmt_num(100.0 * x, 3, Style::html) + " %" : std::string("—");
    };
    s += row({html_escape(r.value("name", std::string("?"))), fmt_num(num(r, "events"), 5, Style::html),
              fmt_num(num(r, "E_s"), 4, Style::html), ve_html(r, "eta_0"), ve_html(r, "eta_c_epsR"), ve_html(r, "eta_c_M2M1"),
              fmt_num(num(r, "epsR_max"), 3, Style::html), ve_html(r, "order_at_eta_c"), ve_html(r, "order_at_1.5"),
              tau && !tau->is_null() ? fmt_pm(num(*tau, "value"), num(*tau, "error"), Style::html) : "—",
              ve_html(r, "jet_fraction_at_1"), share("bending_share"), share("compression_share"),
              fmt_num(num(r, "capped"), 4, Style::html)});
  }
  s += "</table>\n</section>\n";
  return s;
}

std::string page(const Ctx& ctx, const std::vector<Figure>& figs) {
  const json& a = ctx.a;
  const json* study = member(a, "study");
  const std::string name = study ? (study->is_string() ? study->get<std::string>() : study->dump()) : "unnamed study";
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>fragsim report: " << html_escape(name) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n<main>\n"
    << "<header>\n<h1>fragsim report: " << html_escape(name) << "</h1>\n"
    << "<p>From damage to fragmentation: collisions of two brittle discs at many impact energies, sizes and "
       "disorder realisations (STUDY.md).</p>\n</header>\n"
    << capped_warning(a) << at_a_glance(ctx);

  // Provenance.
  s << "<section id=\"provenance\">\n<h2>Provenance</h2>\n<dl class=\"kv\">\n";
  const json* version = member(a, "code_version");
  s << "<dt>study</dt><dd>" << html_escape(name) << "</dd>\n"
    << "<dt>code version</dt><dd><code>" << (version ? json_html(*version) : "—") << "</code></dd>\n";
  const json* events = member(a, "events");
  s << "<dt>events</dt><dd>" << (events ? json_html(*events) : "—") << "</dd>\n";
  const double cpu = num(a, "cpu_seconds");
  s << "<dt>total CPU time</dt><dd>";
  if (std::isfinite(cpu)) {
    s << fmt_num(cpu, 4, Style::html) << " s";
    if (cpu >= 3600.0) {
      s << " (" << fixed(cpu / 3600.0, 2) << " h)";
    } else if (cpu >= 60.0) {
      s << " (" << fixed(cpu / 60.0, 1) << " min)";
    }
  } else {
    s << "—";
  }
  s << "</dd>\n";
  if (const json* radii = member(a, "radii")) s << "<dt>radii R (cm)</dt><dd>" << json_html(*radii) << "</dd>\n";
  s << "</dl>\n<details open>\n<summary>Configuration</summary>\n<pre>";
  if (const json* cfg = member(a, "configuration")) s << html_escape(cfg->is_string() ? cfg->get<std::string>() : cfg->dump(2));
  s << "</pre>\n</details>\n</section>\n";

  // Fit windows.
  s << "<section id=\"windows\">\n<h2>Fit windows</h2>\n<p class=\"sub\">Documented defaults, the same for every "
       "study (STUDY.md section 4).</p>\n"
    << kv_table(member(a, "windows")) << "</section>\n";

  // Figures.
  s << "<section id=\"figures\">\n<h2>Figures</h2>\n";
  std::vector<std::string> missing;
  for (const auto& f : figs) {
    if (f.status != Figure::Status::drawn) {
      missing.push_back("<a href=\"#fig" + num_str(f.number) + "\">Figure " + std::to_string(f.number) + "</a> " +
                        (f.status == Figure::Status::failed ? "failed" : "skipped"));
    }
  }
  if (!missing.empty()) {
    s << "<div class=\"notice\">Not drawn:<ul>\n";
    for (const auto& m : missing) s << "<li>" << m << "</li>\n";
    s << "</ul></div>\n";
  }
  s << "<p class=\"sub\">Each figure links to its SVG, its data (CSV, in <code>data/</code>) and the gnuplot script "
       "that draws it (<code>gnuplot figNN_name.gp</code> in this folder re-plots it).</p>\n";
  s << "<div class=\"grid\">\n";
  for (const auto& f : figs) s << figure_html(f);
  s << "</div>\n</section>\n";

  s << table12(ctx) << table13(ctx) << finite_size_tables(ctx) << variants_table(ctx) << run_checks(ctx);
  s << "<footer>Written by fragsim's report generator from <code>data/analysis.json</code> and the CSV files in "
       "<code>data/</code>.</footer>\n</main>\n</body>\n</html>\n";
  return s.str();
}

}  // namespace

void write_report(const std::filesystem::path& report_dir, const std::filesystem::path& pictures_dir) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw std::runtime_error(
        "report: gnuplot was not found on PATH; the report's figures need it: install gnuplot-nox "
        "(apt-get install -y gnuplot-nox)");
  }
  Ctx ctx;
  ctx.dir = report_dir;
  const fs::path json_path = report_dir / "data" / "analysis.json";
  {
    std::ifstream in(json_path);
    if (!in) throw std::runtime_error("report: cannot read " + json_path.string() + " (run the analysis first)");
    try {
      ctx.a = json::parse(in);
    } catch (const json::exception& e) {
      throw std::runtime_error("report: " + json_path.string() + " is not valid JSON: " + e.what());
    }
  }
  if (!ctx.a.is_object()) throw std::runtime_error("report: " + json_path.string() + " is not a JSON object");
  if (const json* radii = member(ctx.a, "radii"); radii && radii->is_array()) {
    for (const auto& r : *radii) {
      if (r.is_number() && !(r.get<double>() <= ctx.R_max)) ctx.R_max = r.get<double>();
    }
  }
  ctx.etac = val_err(member(ctx.a, "eta_c_epsR"));
  ctx.etac_m2 = val_err(member(ctx.a, "eta_c_M2M1"));

  std::vector<Figure> figs;
  figs.push_back(fig01(ctx, pictures_dir));
  figs.push_back(fig02(ctx));
  figs.push_back(mean_vs_eta(ctx, 3, "fig03_epsR", "Released fraction", "Mean released fraction ⟨ε<sub>R</sub>⟩ = ⟨E<sub>R</sub>/E<sub>0</sub>⟩ against η",
                             "<ε_R>"));
  figs.push_back(mean_vs_eta(ctx, 4, "fig04_order", "Order parameter",
                             "Order parameter ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ (largest fragment of each body, "
                             "summed, over the total mass) against η",
                             "<M_{max}/M_{tot}>"));
  figs.push_back(mean_vs_eta_by_R(ctx, 5, "fig05_epsR_by_R", "Released fraction for every R",
                                  "⟨ε<sub>R</sub>⟩ against η", "<ε_R>", ctx.etac, "maximum of ⟨ε<sub>R</sub>⟩"));
  figs.push_back(fig06(ctx));
  figs.push_back(fig07(ctx));
  figs.push_back(mean_vs_eta_by_R(ctx, 8, "fig08_M2M1_by_R", "Mean fragment size for every R",
                                  "Mean fragment size ⟨M<sub>2</sub>/M<sub>1</sub>⟩ (largest fragment of each body "
                                  "excluded) against η",
                                  "<M_2/M_1>", ctx.etac_m2, "maximum of ⟨M<sub>2</sub>/M<sub>1</sub>⟩"));
  figs.push_back(fig09(ctx));
  figs.push_back(exponent_fit(ctx, 10, "fig10_beta", "beta", "β", "β", 1.0, "<M_{max}/M_{tot}>",
                              "The β fit: ⟨M<sub>max</sub>/M<sub>tot</sub>⟩ against |η − η<sub>c</sub>| for η &lt; "
                              "η<sub>c</sub> at " + ctx.largest_R_html() +
                                  ", log-log; filled points are in the fit window, open ones outside it."));
  figs.push_back(exponent_fit(ctx, 11, "fig11_gamma", "gamma", "γ", "γ", -1.0, "<M_2/M_1>",
                              "The γ fit: ⟨M<sub>2</sub>/M<sub>1</sub>⟩ against |η − η<sub>c</sub>| for η &gt; "
                              "η<sub>c</sub> at " + ctx.largest_R_html() +
                                  ", log-log; filled points are in the fit window, open ones outside it."));
  figs.push_back(mean_vs_eta_by_R(ctx, 14, "fig14_Es_eta", "Energy per broken beam against η",
                                  "Mean energy per broken beam E<sub>R</sub>/N<sub>broken</sub> (the E<sub>s</sub> of "
                                  "each grid point) against η; the study's E<sub>s</sub>, from its calibration, is " +
                                      fmt_num(num(ctx.a, "E_s_calibration"), 4, Style::html) +
                                      " erg and fixes the η axis whatever this curve does",
                                  "E_R / N_{broken} (erg)", ctx.etac, "maximum of ⟨ε<sub>R</sub>⟩"));
  figs.push_back(fig15(ctx));
  figs.push_back(mean_vs_eta_by_R(ctx, 16, "fig16_jets", "Jets",
                                  "Share of E<sub>0</sub> carried by jets, fragments faster than 2 v<sub>0</sub> in the "
                                  "centre-of-mass frame (their whole kinetic energy over E<sub>0</sub>), against η",
                                  "jet kinetic energy / E_0", ctx.etac, "maximum of ⟨ε<sub>R</sub>⟩"));
  if (const json* v = member(ctx.a, "variants"); v && v->is_array() && v->size() > 1) figs.push_back(fig17(ctx));
  write_text(report_dir / "index.html", page(ctx, figs));
}

}  // namespace fragsim
