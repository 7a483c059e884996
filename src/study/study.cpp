#include "study/study.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "fragsim/config/config.hpp"

namespace fragsim {

namespace {

std::string where(const std::string& origin, const std::string& key, const std::string& table = "study") {
  return origin + ": " + table + "." + key;
}

std::vector<double> read_list(const toml::table& t, const std::string& key, const std::string& origin,
                              const std::string& unit) {
  std::vector<double> out;
  const toml::node* n = t.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) throw ConfigError(where(origin, key) + " must be an array of numbers (unit: " + unit + "), e.g. [0.1, 0.2].");
  for (const toml::node& e : *a) {
    if (auto d = e.value<double>()) {
      out.push_back(*d);
    } else {
      throw ConfigError(where(origin, key) + " holds a value that is not a number; write numbers like 0.5.");
    }
  }
  return out;
}

void check_increasing(const std::vector<double>& v, const std::string& origin, const std::string& key,
                      const std::string& unit) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!(v[k] > 0.0) || !std::isfinite(v[k])) {
      throw ConfigError(where(origin, key) + "[" + std::to_string(k) + "] = " + std::to_string(v[k]) +
                        " is out of range: every value must be > 0 (unit: " + unit + ").");
    }
    if (k > 0 && !(v[k] > v[k - 1])) {
      throw ConfigError(where(origin, key) + " must be strictly increasing, but value " + std::to_string(k) + " (" +
                        std::to_string(v[k]) + ") is not above value " + std::to_string(k - 1) + " (" +
                        std::to_string(v[k - 1]) + "). Sort the list and remove repeats.");
    }
  }
}

long long read_int(const toml::table& t, const std::string& key, long long def, long long lo,
                   const std::string& origin, const std::string& table = "study", const std::string& unit = "") {
  const toml::node* n = t.get(key);
  if (!n) return def;
  const std::string u = unit.empty() ? "" : " (unit: " + unit + ")";
  const auto v = n->value_exact<int64_t>();
  if (!v) throw ConfigError(where(origin, key, table) + " must be an integer, e.g. " + std::to_string(def) + ".");
  if (*v < lo) {
    throw ConfigError(where(origin, key, table) + " = " + std::to_string(*v) + " is out of range: must be >= " +
                      std::to_string(lo) + u + ". Fix the value or remove the key to use the default " +
                      std::to_string(def) + ".");
  }
  return *v;
}

double read_double(const toml::table& t, const std::string& key, double def, double lo, bool lo_open, double hi,
                   const std::string& origin, const std::string& table = "study", const std::string& unit = "") {
  const toml::node* n = t.get(key);
  if (!n) return def;
  const auto v = n->value<double>();
  if (!v) throw ConfigError(where(origin, key, table) + " must be a number, e.g. " + std::to_string(def) + ".");
  const bool ok = std::isfinite(*v) && (lo_open ? *v > lo : *v >= lo) && *v < hi;
  if (!ok) {
    std::ostringstream m;
    m << where(origin, key, table) << " = " << *v << " is out of range: must be " << (lo_open ? "> " : ">= ") << lo;
    if (std::isfinite(hi)) m << " and < " << hi;
    if (!unit.empty()) m << " (unit: " << unit << ")";
    m << ". Fix the value or remove the key to use the default " << def << ".";
    throw ConfigError(m.str());
  }
  return *v;
}

const char* kStudyKeys[] = {"name",           "radii",         "eta",         "v0",          "n_events",
                            "seed",           "calibration_events", "calibration_eta", "calibration_R", "threshold_events",
                            "threshold_tol",  "picture_eta",   "picture_R",   "vary",        "refine"};


/// The shortest text that reads back to the same double ("0.15", not "0.14999999999999999").
std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // keep it a TOML float
  return t;
}

/// The name is the study's default folder, studies/<name>: one folder name, printable.
void check_name(const std::string& name, const std::string& origin) {
  bool printable = true;
  for (const unsigned char c : name) printable = printable && c >= 0x20 && c != 0x7f;
  if (!name.empty() && name[0] != '.' && printable && name.find_first_of("/\\") == std::string::npos) return;
  throw ConfigError(where(origin, "name") + " = \"" + name +
                    "\" is not allowed: the name is the study's default folder studies/<name>, so it must be one "
                    "folder name, not empty, without '/', '\\' or control characters and not starting with '.'. "
                    "Give a plain name, e.g. name = \"my_study\".");
}

/// `text` as a TOML basic string: quoted, with its quotes and backslashes escaped.
std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string list_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + num(v[k]);
  return s + "]";
}

/// One value of a [study.vary] list as TOML text, for apply_overrides.
std::string value_text(const toml::node& v, const std::string& what) {
  if (auto d = v.value_exact<double>()) return num(*d);
  if (auto i = v.value_exact<std::int64_t>()) return std::to_string(*i);
  if (auto b = v.value_exact<bool>()) return *b ? "true" : "false";
  if (auto t = v.value_exact<std::string>()) return "\"" + *t + "\"";
  throw ConfigError(what + " holds a value that is not a number, boolean or string.");
}

/// Walks [study.vary] (dotted keys nest tables: material.t_eps = [...] is vary.material.t_eps)
/// and appends one variant per listed value.
void read_vary(const toml::table& t, const std::string& prefix, const StudyDef& s, std::vector<Variant>& out,
               const std::string& origin) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      read_vary(*sub, key, s, out, origin);
      continue;
    }
    const std::string what = origin + ": study.vary." + key;
    const toml::array* a = node.as_array();
    if (!a || a->empty())
      throw ConfigError(what + " must be a non-empty list of values, e.g. \"material.t_theta_deg\" = [1.0, 16.0].");
    if (key == "collision.R_A" || key == "collision.R_B" || key == "collision.v0" || key == "collision.seed")
      throw ConfigError(what + " is set by the study grid (study.radii, study.eta or study.v0, study.seed); vary "
                               "another key.");
    for (const toml::node& v : *a) {
      const std::string set = key + "=" + value_text(v, what);
      RunConfig probe = s.base;
      try {
        apply_overrides(probe, {set});
      } catch (const ConfigError& e) {
        throw ConfigError(what + ": " + e.what());
      }
      out.push_back(Variant{key + " = " + value_text(v, what), {set}});
    }
  }
}

/// Refuses a key of `t` (the table `table`) that is not one of `keys`, listing those that are.
template <std::size_t N>
void check_known_keys(const toml::table& t, const char* const (&keys)[N], const std::string& table,
                      const std::string& origin) {
  for (const auto& [k, v] : t) {
    bool known = false;
    for (const char* name : keys) known = known || k.str() == name;
    if (!known) {
      std::string m = origin + ": unknown key " + table + "." + std::string(k.str()) + ". Known keys in [" + table + "]:";
      for (const char* name : keys) m += std::string(" ") + name;
      throw ConfigError(m + ".");
    }
  }
}

const char* kRefineKeys[] = {"spacing", "half_width", "n_events", "rounds", "max_points"};

/// [study.refine]: every key with its unit, default and range (RefineDef).
RefineDef read_refine(const toml::node& node, const StudyDef& s, const std::string& origin) {
  const toml::table* t = node.as_table();
  if (!t)
    throw ConfigError(origin + ": study.refine must be a table, e.g. [study.refine] spacing = 0.02, half_width = 0.02, "
                               "n_events = 10.");
  check_known_keys(*t, kRefineKeys, "study.refine", origin);
  if (s.in_v0())
    throw ConfigError(origin + ": study.refine adds eta points around the transition, but this study is given in v0 "
                               "(study.v0): give the grid in eta (study.eta) or remove [study.refine].");
  const std::string o = origin;
  const char* table = "study.refine";
  RefineDef r;
  auto key = [](const char* k) { return std::string("refine.") + k; };
  r.spacing = read_double(*t, "spacing", r.spacing, 0.0, true, 1.0, o, table, "-, eta");
  r.half_width = read_double(*t, "half_width", r.half_width, 0.0, false, 1.0, o, table, "-, eta");
  r.n_events = static_cast<int>(read_int(*t, "n_events", r.n_events, 1, o, table, "events per added point"));
  r.rounds = static_cast<int>(read_int(*t, "rounds", r.rounds, 1, o, table, "-"));
  if (r.rounds > 2)
    throw ConfigError(where(o, key("rounds")) + " = " + std::to_string(r.rounds) +
                      " is out of range: must be 1 or 2 (unit: -). Fix the value or remove the key to use the default 1.");
  r.max_points = static_cast<int>(read_int(*t, "max_points", r.max_points, 1, o, table, "points per R and round"));
  if (r.max_points > 1000)
    throw ConfigError(where(o, key("max_points")) + " = " + std::to_string(r.max_points) +
                      " is out of range: must be 1 to 1000 (unit: -). Fix the value or remove the key to use the "
                      "default 25.");
  if (s.eta.size() >= static_cast<std::size_t>(kRefineIndexBase))
    throw ConfigError(where(o, "eta") + " has " + std::to_string(s.eta.size()) + " values; a refined study allows " +
                      "fewer than " + std::to_string(kRefineIndexBase) + ".");
  if (s.eta.back() / r.spacing >= static_cast<double>(std::numeric_limits<int>::max() - kRefineIndexBase))
    throw ConfigError(where(o, key("spacing")) + " = " + num(r.spacing) +
                      " is too small for the eta range of the study: give a spacing of at least 1e-4.");
  return r;
}

}  // namespace

RunConfig StudyDef::variant_config(int variant) const {
  RunConfig c = base;
  apply_overrides(c, variants.at(static_cast<std::size_t>(variant)).overrides);
  return c;
}

StudyDef parse_study(const std::string& text, const std::string& origin) {
  StudyDef s;
  s.base = parse_config(text, origin, {"study"});
  // The grid sets these per event; a value in the file would be silently ignored.
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(origin));
  } catch (const toml::parse_error&) {
    throw ConfigError(origin + ": TOML syntax error");  // parse_config reported it first
  }
  if (const toml::table* col = root["collision"].as_table()) {
    for (const char* k : {"R_A", "R_B", "v0", "seed"}) {
      if (col->contains(k)) {
        throw ConfigError(origin + ": collision." + k +
                          " is set by the study grid (study.radii, study.eta or study.v0, study.seed); remove it.");
      }
    }
  }
  const toml::table* st = root["study"].as_table();
  if (!st) throw ConfigError(origin + ": a study file needs a [study] section with at least radii and eta (or v0).");
  check_known_keys(*st, kStudyKeys, "study", origin);
  if (auto n = (*st)["name"].value<std::string>()) s.name = *n;
  check_name(s.name, origin);
  s.radii = read_list(*st, "radii", origin, "cm");
  s.eta = read_list(*st, "eta", origin, "-");
  s.v0 = read_list(*st, "v0", origin, "cm/s");
  if (st->contains("picture_eta")) s.picture_eta = read_list(*st, "picture_eta", origin, "-");
  if (s.radii.empty()) throw ConfigError(where(origin, "radii") + " is empty or missing: give at least one radius (cm), e.g. [10.0].");
  check_increasing(s.radii, origin, "radii", "cm");
  if (s.eta.empty() == s.v0.empty()) {
    throw ConfigError(origin + ": give exactly one of study.eta (control values) and study.v0 (speeds in cm/s), "
                               "as a non-empty array.");
  }
  check_increasing(s.eta, origin, "eta", "-");
  check_increasing(s.v0, origin, "v0", "cm/s");
  if (const toml::array* ne = (*st)["n_events"].as_array()) {
    if (ne->size() != s.n_values())
      throw ConfigError(where(origin, "n_events") + " lists " + std::to_string(ne->size()) + " counts but the grid has " +
                        std::to_string(s.n_values()) + " values of " + (s.in_v0() ? "v0" : "eta") +
                        ": give one count per value, or a single integer.");
    for (const toml::node& n : *ne) {
      const auto v = n.value_exact<std::int64_t>();
      if (!v || *v < 1)
        throw ConfigError(where(origin, "n_events") + " must hold integers >= 1 (events per grid value), e.g. [3, 8, 3].");
      s.n_events_at.push_back(static_cast<int>(*v));
    }
    s.n_events = *std::max_element(s.n_events_at.begin(), s.n_events_at.end());
  } else {
    s.n_events = static_cast<int>(read_int(*st, "n_events", 3, 1, origin));
  }
  s.seed = static_cast<std::uint64_t>(read_int(*st, "seed", 1, 0, origin));
  s.calibration_events = static_cast<int>(read_int(*st, "calibration_events", 3, 1, origin));
  s.calibration_eta = read_double(*st, "calibration_eta", kCalibrationEta, 0.0, true, INFINITY, origin);
  if (st->get("calibration_R")) s.calibration_R = read_double(*st, "calibration_R", 0.0, 0.0, true, INFINITY, origin);
  s.threshold_events = static_cast<int>(read_int(*st, "threshold_events", 3, 0, origin));
  s.threshold_tol = read_double(*st, "threshold_tol", 0.02, 0.0, true, 1.0, origin);
  s.picture_R = read_double(*st, "picture_R", 20.0, 0.0, true, INFINITY, origin);
  if (const toml::node* v = st->get("vary")) {
    const toml::table* vt = v->as_table();
    if (!vt) throw ConfigError(origin + ": study.vary must be a table of key = list of values, e.g. [study.vary] "
                                        "\"material.t_theta_deg\" = [1.0, 16.0].");
    read_vary(*vt, "", s, s.variants, origin);
  }
  if (const toml::node* r = st->get("refine")) s.refine = read_refine(*r, s, origin);
  return s;
}

StudyDef load_study(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": the study file does not exist or cannot be read. Check the path.");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_study(ss.str(), path.string());
}

/// The [study] keys of the sizes preset but its name and radii: the grid, 8 events per value
/// near the transition, E_s calibrated at R = 20 cm. The critical preset refines the same grid.
constexpr const char* kSizesGrid = R"(eta = [0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0, 1.2, 1.5]
n_events = [3, 3, 3, 4, 8, 8, 8, 8, 8, 8, 8, 4, 3, 3, 3]
seed = 1
calibration_events = 3
calibration_R = 20.0
threshold_events = 3
picture_eta = [0.09, 0.2, 0.3, 0.5]
picture_R = 20.0
)";

std::vector<std::string> study_preset_names() {
  return {"quick", "sizes", "critical", "paper", "sensitivity", "offcentre", "unequal"};
}

StudyDef study_preset(const std::string& name) {
  if (name == "quick") {
    // Small discs, about 20 values of eta from below the damage threshold to well above the
    // transition, a handful of events: minutes on two cores (STUDY.md section 8).
    std::string text = R"([study]
name = "quick"
radii = [6.0, 8.0, 10.0]
eta = [0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5]
n_events = 3
seed = 1
calibration_events = 2
threshold_events = 2
picture_eta = [0.09, 0.2, 0.3, 0.5]
picture_R = 10.0
)";
    return parse_study(text, "preset quick");
  }
  if (name == "paper") {
    std::string text = R"([study]
name = "paper"
radii = [10.0, 15.0, 20.0, 25.0, 30.0]
eta = [0.1, 0.15, 0.2, 0.25, 0.3, 0.33, 0.36, 0.39, 0.42, 0.45, 0.48, 0.51, 0.54, 0.57, 0.6, 0.63, 0.66, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5]
n_events = 10
seed = 1
calibration_events = 5
threshold_events = 5
picture_eta = [0.09, 0.2, 0.3, 0.5]
picture_R = 20.0
)";
    return parse_study(text, "preset paper");
  }
  if (name == "sizes") {
    // The transition at R = 10, 15, 20 and 30 cm, 8 events per value near it: about 8 CPU
    // hours, 6 of them at R = 30 (docs/STUDY.md section 8; docs/results/sizes/). E_s is calibrated at
    // R = 20 cm, so the smaller radii keep the events of the earlier R = 10-20 study.
    return parse_study(std::string("[study]\nname = \"sizes\"\nradii = [10.0, 15.0, 20.0, 30.0]\n") + kSizesGrid,
                       "preset sizes");
  }
  if (name == "critical") {
    // The critical point measured (docs/STUDY.md sections 1 and 8): R = 20, 30 and 40 cm,
    // E_s calibrated at R = 20 cm and the coarse grid of the sizes preset, then per R points
    // at 0.02 across the window that holds both estimates of eta_c with their errors, 10
    // events each, in two rounds. Days on two cores; the store resumes.
    return parse_study(std::string("[study]\nname = \"critical\"\nradii = [20.0, 30.0, 40.0]\n") + kSizesGrid +
                           R"(
[study.refine]
spacing = 0.02
half_width = 0.02
n_events = 10
rounds = 2
)",
                       "preset critical");
  }
  if (name == "sensitivity") {
    // What moves the transition (docs/STUDY.md section 7; docs/results/sensitivity/): R = 15 cm,
    // one model choice changed at a time from the defaults, 6 events at each value from 0.5
    // to 0.9. About 45 minutes on two cores.
    std::string text = R"([study]
name = "sensitivity"
radii = [15.0]
eta = [0.3, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.5]
n_events = [3, 6, 6, 6, 6, 6, 4, 3]
seed = 1
calibration_events = 3
threshold_events = 2
picture_eta = []

[study.vary]
"lattice.xi" = [0.5]
"material.break_in_compression" = [true]
"material.contact" = ["kh"]
"material.euler_bernoulli" = [true]
"material.mu" = [0.3]
"material.t_theta_deg" = [1.0, 16.0]
"material.Y_p" = [3.0e9, 1.2e10]
"run.c_dt" = [0.15]
"run.relax" = ["none"]
)";
    return parse_study(text, "preset sensitivity");
  }
  if (name == "offcentre" || name == "unequal") {
    // Off-centre and unequal collisions across the transition (docs/EXPERIMENTS.md;
    // docs/results/experiments/): R_A = 15 cm, the impact parameter b / (R_A + R_B) or the
    // ratio R_B / R_A one value at a time; the base variant is the central equal collision.
    // eta = sqrt(E_0 / E_b) with E_0 the energy of both discs at v0 and E_b that of every beam.
    std::string text = R"([study]
name = ")" + name + R"("
radii = [15.0]
eta = [0.3, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5]
n_events = [2, 4, 4, 4, 4, 4, 3, 3, 2]
seed = 1
calibration_events = 3
threshold_events = 2
picture_eta = []

[study.vary]
)" + (name == "offcentre" ? std::string(R"("collision.b_rel" = [0.25, 0.5, 0.75])")
                          : std::string(R"("collision.R_B_rel" = [0.25, 0.5])")) + "\n";
    return parse_study(text, "preset " + name);
  }
  std::string m = "unknown preset '" + name + "'. Known presets:";
  for (const auto& p : study_preset_names()) m += " " + p;
  throw ConfigError(m + ".");
}

std::string study_to_toml(const StudyDef& s) {
  std::ostringstream o;
  o << "[study]\n";
  o << "name = " << quoted(s.name) << "\n";
  o << "radii = " << list_text(s.radii) << "\n";
  if (s.in_v0()) {
    o << "v0 = " << list_text(s.v0) << "\n";
  } else {
    o << "eta = " << list_text(s.eta) << "\n";
  }
  if (s.n_events_at.empty()) {
    o << "n_events = " << s.n_events << "\n";
  } else {
    o << "n_events = [";
    for (std::size_t k = 0; k < s.n_events_at.size(); ++k) o << (k ? ", " : "") << s.n_events_at[k];
    o << "]\n";
  }
  o << "seed = " << s.seed << "\n";
  o << "calibration_events = " << s.calibration_events << "\n";
  o << "calibration_eta = " << num(s.calibration_eta) << "\n";
  // Written only when set, so the hash of a study without it is unchanged.
  if (s.calibration_R > 0.0) o << "calibration_R = " << num(s.calibration_R) << "\n";
  o << "threshold_events = " << s.threshold_events << "\n";
  o << "threshold_tol = " << num(s.threshold_tol) << "\n";
  o << "picture_eta = " << list_text(s.picture_eta) << "\n";
  o << "picture_R = " << num(s.picture_R) << "\n\n";
  if (s.variants.size() > 1) {
    // Variant k > 0 is one key at one value; consecutive variants of one key form its list.
    o << "[study.vary]\n";
    std::string key, values;
    auto flush = [&] {
      if (!key.empty()) o << '"' << key << "\" = [" << values << "]\n";
    };
    for (std::size_t k = 1; k < s.variants.size(); ++k) {
      const std::string& set = s.variants[k].overrides.at(0);
      const std::string kk = set.substr(0, set.find('=')), v = set.substr(set.find('=') + 1);
      if (kk != key) {
        flush();
        key = kk;
        values.clear();
      }
      values += (values.empty() ? "" : ", ") + v;
    }
    flush();
    o << "\n";
  }
  // Written only when set, so the hash of a study without it is unchanged.
  if (s.refine) {
    o << "[study.refine]\n";
    o << "spacing = " << num(s.refine->spacing) << "\n";
    o << "half_width = " << num(s.refine->half_width) << "\n";
    o << "n_events = " << s.refine->n_events << "\n";
    o << "rounds = " << s.refine->rounds << "\n";
    o << "max_points = " << s.refine->max_points << "\n\n";
  }
  // The run configuration without the per-event collision keys.
  std::istringstream base(config_to_canonical_toml(s.base));
  std::string line, section;
  while (std::getline(base, line)) {
    if (!line.empty() && line[0] == '[') section = line;
    if (section == "[collision]") {
      const auto key = line.substr(0, line.find_first_of(" ="));
      if (key == "R_A" || key == "R_B" || key == "v0" || key == "seed") continue;
    }
    o << line << "\n";
  }
  return o.str();
}

std::string study_hash(const StudyDef& s) { return values_hash(study_to_toml(s)); }

std::string values_hash(const std::string& toml_text) {
  // Comments (the key descriptions of config_to_toml), the blanks before them and empty
  // lines are left out, so that rewording a description does not orphan a store.
  std::string text;
  std::istringstream in(toml_text);
  for (std::string line; std::getline(in, line);) {
    bool quoted = false;
    std::size_t end = line.size();
    for (std::size_t k = 0; k < line.size(); ++k) {
      if (line[k] == '"' && (k == 0 || line[k - 1] != '\\')) quoted = !quoted;
      if (line[k] == '#' && !quoted) {
        end = k;
        break;
      }
    }
    while (end > 0 && (line[end - 1] == ' ' || line[end - 1] == '\t')) --end;
    if (end > 0) text += line.substr(0, end) + '\n';
  }
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double prior_E_s(const RunConfig& cfg) {
  const MaterialDef d{};
  const double a = cfg.lattice.a;
  return 1.4e6 * (cfg.material.Y_b / d.Y_b) * (cfg.material.h / d.h) * a * a;
}

}  // namespace fragsim
