// The configuration file: one table of key descriptors drives parsing, overrides,
// validation, JSON and TOML output, the markdown reference and the man page, so that every key,
// range, unit and meaning is written exactly once.
#include "fragsim/config/config.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <system_error>
#include <variant>

#include <toml++/toml.h>

namespace fragsim {
namespace {

// ---------------------------------------------------------------- the key table

/// Where a key's value lives in a RunConfig; the alternative is the key's type.
using Ref = std::variant<double*, int*, bool*, std::uint64_t*, std::string*>;
enum class Kind { Float = 0, Int = 1, Bool = 2, Seed = 3, Choice = 4 };  // same order as Ref

struct Bound {
  double v = 0.0;
  bool closed = false;
  bool on = false;
};
constexpr Bound kNone{};
constexpr Bound gt(double v) { return {v, false, true}; }
constexpr Bound ge(double v) { return {v, true, true}; }
constexpr Bound lt(double v) { return {v, false, true}; }

struct KeyDesc {
  const char* section;
  const char* key;
  Ref (*ref)(RunConfig&);
  Bound lo, hi;
  const char* range_note;  ///< replaces the rendered range when the rule is not a bound
  const char* unit;
  const char* doc;   ///< short noun phrase ("failure elongation")
  const char* note;  ///< special values ("0 means equal to Y_b"); may be empty
  std::vector<std::string_view> choices{};  ///< the allowed values of a Choice key, the default first
  /// A key added after results stores were first written: the canonical TOML that keys a study
  /// (config_to_canonical_toml) leaves it out while it has its default, so those stores stay valid.
  bool canonical_only_if_set = false;
  /// A key that cannot change any result (the threads of a run): never in the canonical TOML.
  bool never_canonical = false;
  /// A key added with a default other than the value every study had before it: the canonical
  /// TOML leaves it out at that earlier value (as formatted), so a store written before the key
  /// existed keeps its hash when resumed with that value, and a study at the new default has
  /// another hash, so the two are never mixed in one store.
  const char* canonical_absent_at = nullptr;
};

// The key name is the field name: FIELD(material, t_eps) reads cfg.material.t_eps.
#define FRAGSIM_FIELD(sec, name) #sec, #name, [](RunConfig& c) -> Ref { return &c.sec.name; }

const std::array kKeys{
    // [lattice]
    KeyDesc{FRAGSIM_FIELD(lattice, a), gt(0), kNone, "", "cm", "lattice constant", ""},
    KeyDesc{FRAGSIM_FIELD(lattice, xi), gt(0), Bound{1.0, true, true}, "", "-",
            "disorder: side of the site sub-square over a", ""},
    KeyDesc{FRAGSIM_FIELD(lattice, w_min_rel), ge(0), kNone, "", "-",
            "shortest Voronoi edge that carries a beam, over a", ""},
    // [material]
    KeyDesc{FRAGSIM_FIELD(material, rho), gt(0), kNone, "", "g/cm^3", "density", ""},
    KeyDesc{FRAGSIM_FIELD(material, h), gt(0), kNone, "", "cm", "out-of-plane thickness", ""},
    KeyDesc{FRAGSIM_FIELD(material, Y_b), gt(0), kNone, "", "dyn/cm^2", "beam Young's modulus",
            "calibrated, see docs/MATERIAL.md"},
    KeyDesc{FRAGSIM_FIELD(material, nu_b), gt(-1), lt(0.5), "", "-", "beam Poisson ratio",
            "sets G_b = Y_b / (2 (1 + nu_b))"},
    KeyDesc{FRAGSIM_FIELD(material, euler_bernoulli), kNone, kNone, "", "-",
            "Euler-Bernoulli beams", "true: Phi = 0 (no shear correction); false: Timoshenko"},
    KeyDesc{FRAGSIM_FIELD(material, Y_p), ge(0), kNone, "", "dyn/cm^2", "polygon (contact) modulus",
            "0 means equal to Y_b"},
    KeyDesc{FRAGSIM_FIELD(material, t_eps), gt(0), kNone, "", "-", "failure elongation", ""},
    KeyDesc{FRAGSIM_FIELD(material, t_theta_deg), gt(0), kNone, "", "degree", "failure bending", ""},
    KeyDesc{FRAGSIM_FIELD(material, break_in_compression), kNone, kNone, "", "-",
            "compression counts for breaking",
            "true: eps_+ = |eps|; false: eps_+ = max(eps, 0)"},
    KeyDesc{FRAGSIM_FIELD(material, gamma_n), ge(0), kNone, "", "1/s",
            "normal viscous damping of contacts", "0 means none (reference model)"},
    KeyDesc{FRAGSIM_FIELD(material, mu), ge(0), kNone, "", "-",
            "Coulomb friction coefficient of contacts", "0 means none (reference model)"},
    KeyDesc{FRAGSIM_FIELD(material, v_slip), gt(0), kNone, "", "cm/s",
            "slip speed below which friction is viscous",
            "raised where needed for a stable step: the viscous coefficient is capped at 0.1 m_eff / dt"},
    KeyDesc{FRAGSIM_FIELD(material, contact), kNone, kNone, "", "-", "contact law",
            "potential: force = -grad of U_c = Y_p h A^2 / (2 L_c l_ij), conservative; kh: the first "
            "version's law (force Y_p h A / L_c at the overlap centroid), not conservative, for comparison",
            {"potential", "kh"}},
    // [setup]
    KeyDesc{FRAGSIM_FIELD(setup, kind), kNone, kNone, "", "-", "the experiment",
            "collision: two discs; wall: disc A on a rigid frictionless wall; explosion: an outward velocity "
            "field inside disc A; projectile: disc B strikes a free rectangular block (docs/EXPERIMENTS.md)",
            {"collision", "wall", "explosion", "projectile"}, true},
    // [collision]
    KeyDesc{FRAGSIM_FIELD(collision, R_A), gt(0), kNone, "", "cm", "radius of disc A",
            "in projectile: the block's scale"},
    KeyDesc{FRAGSIM_FIELD(collision, R_B), ge(0), kNone, "", "cm", "radius of disc B (the projectile)",
            "0 means equal to R_A"},
    KeyDesc{FRAGSIM_FIELD(collision, R_B_rel), ge(0), kNone, "", "-", "radius of disc B over R_A",
            "0 means use R_B; a value sets R_B = R_B_rel R_A and needs R_B = 0", {}, true},
    KeyDesc{FRAGSIM_FIELD(collision, v0), gt(0), kNone, "", "cm/s",
            "speed of each disc towards the other",
            "in wall and projectile: the moving disc's speed; in explosion: the radial speed at r_0"},
    KeyDesc{FRAGSIM_FIELD(collision, b), kNone, kNone, "|b| < R_A + R_B", "cm", "impact parameter",
            "R_B = 0 counts as R_A"},
    KeyDesc{FRAGSIM_FIELD(collision, b_rel), gt(-1), lt(1), "", "-", "impact parameter over R_A + R_B",
            "0 means use b; a value sets b = b_rel (R_A + R_B) and needs b = 0", {}, true},
    KeyDesc{FRAGSIM_FIELD(collision, gap_rel), gt(0), kNone, "", "-",
            "initial smallest gap along the motion, over a", ""},
    KeyDesc{FRAGSIM_FIELD(collision, seed), ge(0), kNone, "", "-",
            "seed of every random stream of the run", ""},
    // [wall]
    KeyDesc{FRAGSIM_FIELD(wall, alpha_deg), ge(0), lt(90), "", "degree",
            "angle of the disc's velocity from the wall's normal", "setup.kind = wall; 0 means head-on", {}, true},
    // [explosion]
    KeyDesc{FRAGSIM_FIELD(explosion, r0_rel), gt(0), Bound{1.0, true, true}, "", "-",
            "radius r_0 of the charge over R_A",
            "setup.kind = explosion; polygons with centroid within r_0 start at v0 r / r_0, outward", {}, true},
    // [projectile]
    KeyDesc{FRAGSIM_FIELD(projectile, width), ge(0), kNone, "", "cm", "width of the block (along x)",
            "setup.kind = projectile; 0 means 4 R_A", {}, true},
    KeyDesc{FRAGSIM_FIELD(projectile, height), ge(0), kNone, "", "cm", "height of the block (along y)",
            "0 means 2 R_A", {}, true},
    KeyDesc{FRAGSIM_FIELD(projectile, x_hit), kNone, kNone, "|x_hit| < width / 2", "cm",
            "where the projectile's path meets the block's top face, from its middle", "", {}, true},
    KeyDesc{FRAGSIM_FIELD(projectile, alpha_deg), gt(-90), lt(90), "", "degree",
            "angle of the projectile's velocity from the top face's normal", "0 means straight down", {}, true},
    KeyDesc{FRAGSIM_FIELD(projectile, rigid), kNone, kNone, "", "-", "unbreakable projectile",
            "true: its beams never break; false: it is of the block's material", {}, true},
    // [run]
    KeyDesc{FRAGSIM_FIELD(run, c_dt), gt(0), Bound{1.0, true, true}, "", "-",
            "safety factor of the automatic time step", "chosen by measurement, see docs/MATERIAL.md"},
    KeyDesc{FRAGSIM_FIELD(run, dt), ge(0), kNone, "", "s", "time step",
            "0 means automatic; a value above the stability estimate is refused"},
    KeyDesc{FRAGSIM_FIELD(run, relax), kNone, kNone, "", "-", "end of a run",
            "damped: collision phase, then the internal motion of each fragment is damped until the "
            "stored elastic energy is small; none: undamped to the quiet rule or the cap",
            {"damped", "none"}},
    KeyDesc{FRAGSIM_FIELD(run, t_quiet), ge(0), kNone, "", "s", "no break during this long ends a phase",
            "0 means max(500 dt, 2R/c), R the larger radius, c = sqrt(Y_b / rho)"},
    KeyDesc{FRAGSIM_FIELD(run, t_1), ge(0), kNone, "", "s", "latest end of the collision phase (relax = damped)",
            "0 means t_1_crossings * 2R/c"},
    KeyDesc{FRAGSIM_FIELD(run, t_1_crossings), gt(0), kNone, "", "-",
            "latest end of the collision phase when t_1 = 0, in wave crossings 2R/c",
            "measured, see docs/MATERIAL.md; 20 resumes a study stored before this key existed",
            {}, false, false, "20.0"},
    KeyDesc{FRAGSIM_FIELD(run, gamma), ge(0), kNone, "", "1/s",
            "damping rate of the fragments' internal motion in the relaxation phase", "0 means 2 c / R"},
    KeyDesc{FRAGSIM_FIELD(run, E_stored_rel), gt(0), kNone, "", "-",
            "stored elastic energy U_beams + U_c over E_0 below which a damped run ends", ""},
    KeyDesc{FRAGSIM_FIELD(run, t_cap), ge(0), kNone, "", "s", "cap on simulated time",
            "0 means 40 * 2R/c"},
    KeyDesc{FRAGSIM_FIELD(run, ledger_tol), gt(0), kNone, "", "-",
            "growth of the total energy above E_0, over E_0, that counts as a blow-up", ""},
    KeyDesc{FRAGSIM_FIELD(run, sample_every), ge(0), kNone, "", "steps",
            "steps between energy samples", "0 means 50 samples per 2R/c"},
    KeyDesc{FRAGSIM_FIELD(run, snapshots), ge(0), kNone, "", "-", "VTK snapshots per wave-crossing time 2R/c",
            "0 means none"},
    KeyDesc{FRAGSIM_FIELD(run, threads), ge(0), kNone, "", "-", "threads of one run (the passes of a step)",
            "0 means, for fragsim run, OMP_NUM_THREADS if set or else every core, at most one per 500 "
            "polygons, and 1 per event in a study; results are the same bit for bit for every value",
            {}, true, true},
    KeyDesc{FRAGSIM_FIELD(run, checkpoint_every), ge(0), kNone, "", "steps",
            "steps between the checkpoints of fragsim run (DIR/checkpoint.bin, continued by fragsim run --resume DIR)",
            "0 means none; results are the same bit for bit for every value; studies take none",
            {}, true, true},
};
#undef FRAGSIM_FIELD

constexpr std::array<const char*, 8> kSections{"lattice",   "material",   "setup",      "collision",
                                               "wall",      "explosion",  "projectile", "run"};

const RunConfig& defaults() {
  static const RunConfig d{};
  return d;
}

Ref ref_of(const KeyDesc& d, const RunConfig& cfg) {
  // The table's accessors take a mutable config; reading through them is safe.
  return d.ref(const_cast<RunConfig&>(cfg));
}

Kind kind_of(const KeyDesc& d) { return static_cast<Kind>(ref_of(d, defaults()).index()); }

std::string full_name(const KeyDesc& d) { return std::string(d.section) + "." + d.key; }

const KeyDesc* find_key(std::string_view section, std::string_view key) {
  for (const auto& d : kKeys)
    if (section == d.section && key == d.key) return &d;
  return nullptr;
}

bool is_section(std::string_view s) {
  return std::any_of(kSections.begin(), kSections.end(), [&](const char* x) { return s == x; });
}

// ---------------------------------------------------------------- formatting

/// Shortest text that reads back to the same double, always a valid TOML float
/// ("1.0", "0.03", "3e9", "1e-3").
std::string fmt_float(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string s(buf.data(), res.ptr);
  // Tidy the exponent: "3e+09" -> "3e9", "1e-05" -> "1e-5".
  if (auto e = s.find('e'); e != std::string::npos) {
    std::string mant = s.substr(0, e);
    std::string ex = s.substr(e + 1);
    bool neg = !ex.empty() && ex[0] == '-';
    if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) ex.erase(0, 1);
    ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
    return mant + "e" + (neg ? "-" : "") + ex;
  }
  if (s.find('.') == std::string::npos) s += ".0";
  return s;
}

std::string fmt_value(const RunConfig& cfg, const KeyDesc& d) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>)
          return fmt_float(*p);
        else if constexpr (std::is_same_v<T, bool>)
          return *p ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return "\"" + *p + "\"";
        else
          return std::to_string(*p);
      },
      ref_of(d, cfg));
}

std::string fmt_default(const KeyDesc& d) { return fmt_value(defaults(), d); }

/// A TOML node as the user wrote it (a value in TOML syntax, or a description).
std::string fmt_node(const toml::node& n) {
  if (n.is_table()) return "(a table)";
  if (const auto* f = n.as_floating_point()) return fmt_float(f->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = n.as_string()) {
    std::string r = "\"";
    for (char c : s->get()) {
      if (c == '"' || c == '\\') r += '\\';
      if (c == '\n') {
        r += "\\n";
        continue;
      }
      r += c;
    }
    return r + "\"";
  }
  if (const auto* a = n.as_array()) {
    std::string r = "[";
    for (std::size_t k = 0; k < a->size(); ++k) r += (k ? ", " : "") + fmt_node(*a->get(k));
    return r + "]";
  }
  std::ostringstream os;  // dates and times
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

std::string node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "an unknown type";
  }
}

std::string type_name(Kind k) {
  switch (k) {
    case Kind::Float: return "float";
    case Kind::Int: return "integer";
    case Kind::Bool: return "boolean";
    case Kind::Seed: return "integer";
    case Kind::Choice: return "string";
  }
  return "?";
}

std::string expected_type(Kind k) {
  switch (k) {
    case Kind::Float: return "a number (a float such as 2.5; integers such as 3 are accepted)";
    case Kind::Int: return "an integer (such as 7; a float such as 7.0 is not accepted)";
    case Kind::Bool: return "a boolean (true or false, without quotes)";
    case Kind::Seed: return "a non-negative integer (such as 42)";
    case Kind::Choice: return "a string in double quotes (such as \"potential\")";
  }
  return "?";
}

std::string fmt_bound(double v, Kind k) {
  if (k == Kind::Float) {
    std::string s = fmt_float(v);
    // Bounds read better without a trailing ".0": "> 0", "<= 1".
    if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
    return s;
  }
  return std::to_string(static_cast<long long>(v));
}

/// The allowed range: "> 0", "0 < xi <= 1", "true or false".
std::string range_text(const KeyDesc& d) {
  const Kind k = kind_of(d);
  if (*d.range_note) return d.range_note;
  if (k == Kind::Bool) return "true or false";
  std::string r;
  if (k == Kind::Choice) {
    for (std::size_t c = 0; c < d.choices.size(); ++c)
      r += std::string(c == 0 ? "" : c + 1 == d.choices.size() ? " or " : ", ") + "\"" + std::string(d.choices[c]) + "\"";
    return r;
  }
  if (d.lo.on && d.hi.on) {
    r = fmt_bound(d.lo.v, k) + (d.lo.closed ? " <= " : " < ") + d.key +
        (d.hi.closed ? " <= " : " < ") + fmt_bound(d.hi.v, k);
  } else if (d.lo.on) {
    r = std::string(d.lo.closed ? ">= " : "> ") + fmt_bound(d.lo.v, k);
  } else if (d.hi.on) {
    r = std::string(d.hi.closed ? "<= " : "< ") + fmt_bound(d.hi.v, k);
  } else {
    r = "any finite number";
  }
  return r;
}

/// "must be > 0", "must satisfy 0 < xi <= 1", "must be an integer >= 0".
std::string must_text(const KeyDesc& d) {
  const Kind k = kind_of(d);
  const std::string r = range_text(d);
  if (k == Kind::Choice) return "must be one of " + r;
  if (*d.range_note || (d.lo.on && d.hi.on)) return "must satisfy " + r;
  if (k == Kind::Int || k == Kind::Seed) return "must be an integer " + r;
  return "must be " + r;
}

/// "(failure elongation, unit: -)" or "(polygon (contact) modulus, unit: dyn/cm^2; 0 means ...)".
std::string about(const KeyDesc& d) {
  std::string s = std::string("(") + d.doc + ", unit: " + d.unit;
  if (*d.note) s += std::string("; ") + d.note;
  return s + ")";
}

// ---------------------------------------------------------------- suggestions

std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); };
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// A suggestion must share something with the word and be a few edits away.
bool close_enough(std::size_t dist, std::string_view word) {
  return dist < word.size() && dist <= 1 + word.size() / 3;
}

/// The closest known key to `key` (in any section; `section` wins ties).
const KeyDesc* closest_key(std::string_view section, std::string_view key) {
  const KeyDesc* best = nullptr;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& d : kKeys) {
    std::size_t dist = 2 * edit_distance(key, d.key) + (section == d.section ? 0 : 1);
    if (dist < best_d) {
      best_d = dist;
      best = &d;
    }
  }
  if (best && close_enough(edit_distance(key, best->key), key)) return best;
  return nullptr;
}

const char* closest_section(std::string_view s) {
  const char* best = nullptr;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const char* x : kSections) {
    std::size_t dist = edit_distance(s, x);
    if (dist < best_d) {
      best_d = dist;
      best = x;
    }
  }
  return close_enough(best_d, s) ? best : nullptr;
}

std::string known_keys(std::string_view section) {
  std::string s;
  for (const auto& d : kKeys)
    if (section == d.section) s += (s.empty() ? "" : ", ") + std::string(d.key);
  return s;
}

std::string known_sections() {
  std::string s;
  for (const char* x : kSections) s += (s.empty() ? "[" : ", [") + std::string(x) + "]";
  return s;
}

std::string unknown_key_message(const std::string& where, std::string_view section, std::string_view key,
                                const std::string& value_text, const std::string& what_to_do) {
  std::string m = where + ": unknown key " + std::string(section) + "." + std::string(key) + " (= " +
                  value_text + ") in section [" + std::string(section) + "].";
  if (const KeyDesc* c = closest_key(section, key)) {
    m += " Did you mean " + full_name(*c);
    if (section != c->section) m += std::string(" (in section [") + c->section + "])";
    m += "?";
  }
  m += " Known keys in [" + std::string(section) + "]: " + known_keys(section) + ". " + what_to_do;
  return m;
}

std::string unknown_section_message(const std::string& where, std::string_view section,
                                    const std::string& what_to_do) {
  std::string m = where + ": unknown section [" + std::string(section) + "].";
  if (const char* c = closest_section(section)) m += std::string(" Did you mean [") + c + "]?";
  m += " Known sections: " + known_sections() + ". " + what_to_do;
  return m;
}

// ---------------------------------------------------------------- checking and setting

/// How an error tells the user to fix a value.
struct Fix {
  enum class Mode { File, Override, Code } mode;
  std::string current;  ///< current value (for overrides)
};

std::string fix_text(const KeyDesc& d, const Fix& fix) {
  switch (fix.mode) {
    case Fix::Mode::File:
      return "Fix the value or remove the key to use the default " + fmt_default(d) + ".";
    case Fix::Mode::Override:
      return "Fix the value or drop the override to keep the current value " + fix.current + ".";
    case Fix::Mode::Code: return "Fix the value (the default is " + fmt_default(d) + ").";
  }
  return "";
}

[[noreturn]] void range_error(const std::string& where, const KeyDesc& d, const std::string& value_text,
                              const Fix& fix, const std::string& must) {
  throw ConfigError(where + ": " + full_name(d) + " = " + value_text + " is out of range: " + must + " " +
                    about(d) + ". " + fix_text(d, fix));
}

[[noreturn]] void type_error(const std::string& where, const KeyDesc& d, const toml::node& n, const Fix& fix) {
  const Kind k = kind_of(d);
  std::string m = where + ": " + full_name(d) + " = " + fmt_node(n) + " has the wrong type: expected " +
                  expected_type(k) + ", got " + node_type_name(n) + " " + about(d) + ".";
  if (k == Kind::Int && n.is_floating_point()) m += " Write the number without a decimal point.";
  if (k == Kind::Bool && n.is_string()) m += " Write true or false without quotes.";
  if (k == Kind::Bool && n.is_integer()) m += " Use true or false, not 1 or 0.";
  if (k == Kind::Choice) m += " Allowed: " + range_text(d) + ".";
  throw ConfigError(m + " " + fix_text(d, fix));
}

bool within(double v, const KeyDesc& d) {
  if (d.lo.on && !(d.lo.closed ? v >= d.lo.v : v > d.lo.v)) return false;
  if (d.hi.on && !(d.hi.closed ? v <= d.hi.v : v < d.hi.v)) return false;
  return true;
}

void check_float(const std::string& where, const KeyDesc& d, double v, const std::string& text, const Fix& fix) {
  if (!std::isfinite(v)) range_error(where, d, text, fix, "must be a finite number; " + must_text(d));
  if (!within(v, d)) range_error(where, d, text, fix, must_text(d));
}

void check_integer(const std::string& where, const KeyDesc& d, long double v, const std::string& text,
                   const Fix& fix) {
  const Kind k = kind_of(d);
  const long double top = k == Kind::Int ? static_cast<long double>(INT_MAX)
                                         : static_cast<long double>(std::numeric_limits<std::int64_t>::max());
  if (!within(static_cast<double>(v), d)) range_error(where, d, text, fix, must_text(d));
  if (v > top)
    range_error(where, d, text, fix,
                must_text(d) + " and <= " +
                    (k == Kind::Int ? std::to_string(INT_MAX)
                                    : std::to_string(std::numeric_limits<std::int64_t>::max())));
}

void check_choice(const std::string& where, const KeyDesc& d, const std::string& v, const std::string& text,
                  const Fix& fix) {
  if (std::find(d.choices.begin(), d.choices.end(), v) == d.choices.end())
    range_error(where, d, text, fix, must_text(d));
}

/// Checks one key of a config already in memory.
void check_key(const RunConfig& cfg, const KeyDesc& d, const std::string& where, const Fix& fix) {
  const std::string text = fmt_value(cfg, d);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>)
          check_float(where, d, *p, text, fix);
        else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>)
          check_integer(where, d, static_cast<long double>(*p), text, fix);
        else if constexpr (std::is_same_v<T, std::string>)
          check_choice(where, d, *p, text, fix);
      },
      ref_of(d, cfg));
}

/// Checks a TOML node against key `d` and stores it in `cfg`.
void set_key(RunConfig& cfg, const KeyDesc& d, const toml::node& n, const std::string& where, const Fix& fix) {
  const std::string text = fmt_node(n);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          double v = 0.0;
          if (const auto* f = n.as_floating_point())
            v = f->get();
          else if (const auto* i = n.as_integer())
            v = static_cast<double>(i->get());
          else
            type_error(where, d, n, fix);
          check_float(where, d, v, text, fix);
          *p = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          const auto* b = n.as_boolean();
          if (!b) type_error(where, d, n, fix);
          *p = b->get();
        } else if constexpr (std::is_same_v<T, std::string>) {
          const auto* str = n.as_string();
          if (!str) type_error(where, d, n, fix);
          check_choice(where, d, str->get(), text, fix);
          *p = str->get();
        } else {  // int or uint64 (the seed)
          const auto* i = n.as_integer();
          if (!i) type_error(where, d, n, fix);
          const std::int64_t v = i->get();
          check_integer(where, d, static_cast<long double>(v), text, fix);
          *p = static_cast<T>(v);
        }
      },
      d.ref(cfg));
}

/// A relative key (b_rel, R_B_rel) and its absolute twin (b, R_B) cannot both be set.
void check_one_of(const std::string& where, const char* rel, double rel_v, const char* abs, double abs_v) {
  if (rel_v == 0.0 || abs_v == 0.0) return;
  throw ConfigError(where + ": collision." + rel + " = " + fmt_float(rel_v) + " and collision." + abs + " = " +
                    fmt_float(abs_v) + " are both set, but they give the same length two ways. Keep one: remove "
                    "collision." + abs + " (or set it to 0) to use collision." + rel + ", or the other way round.");
}

/// The keys of a set-up's own section act only in that set-up; one changed from its default
/// under another set-up would be silently ignored. A set-up's own section is the section
/// named after one of setup.kind's choices, other than the first (the default set-up, two
/// discs, whose section [collision] every set-up reads): [wall], [explosion], [projectile].
bool is_own_section_of_a_setup(std::string_view sec) {
  const std::vector<std::string_view>& kinds = find_key("setup", "kind")->choices;
  return std::find(kinds.begin() + 1, kinds.end(), sec) != kinds.end();
}

void check_setup_sections(const RunConfig& cfg, const std::string& where) {
  for (const auto& d : kKeys) {
    const std::string_view sec = d.section;
    if (!is_own_section_of_a_setup(sec)) continue;
    if (sec == cfg.setup.kind || fmt_value(cfg, d) == fmt_default(d)) continue;
    throw ConfigError(where + ": " + full_name(d) + " = " + fmt_value(cfg, d) + " is set, but setup.kind = \"" +
                      cfg.setup.kind + "\", which does not read [" + std::string(sec) +
                      "]. Set setup.kind = \"" + std::string(sec) + "\" to run that experiment, or remove " +
                      full_name(d) + ".");
  }
}

/// Rules that involve more than one key.
void check_cross(const RunConfig& cfg, const std::string& where) {
  const auto& c = cfg.collision;
  check_one_of(where, "R_B_rel", c.R_B_rel, "R_B", c.R_B);
  check_one_of(where, "b_rel", c.b_rel, "b", c.b);
  check_setup_sections(cfg, where);
  if (cfg.setup.kind == "projectile") {
    const double half = 0.5 * cfg.projectile.block_width(c.R_A);
    if (!(std::fabs(cfg.projectile.x_hit) < half)) {
      throw ConfigError(where + ": projectile.x_hit = " + fmt_float(cfg.projectile.x_hit) +
                        " cm is out of range: must satisfy |x_hit| < width / 2 = " + fmt_float(half) +
                        " cm (where the projectile's path meets the block's top face, from its middle; the block is " +
                        fmt_float(2.0 * half) + " cm wide). Aim at the face: fix projectile.x_hit, or widen the "
                        "block with projectile.width.");
    }
  }
  const double sum = c.R_A + c.radius_B();
  if (!(std::fabs(c.impact_parameter()) < sum)) {
    const KeyDesc& d = *find_key("collision", "b");
    throw ConfigError(where + ": collision.b = " + fmt_float(c.b) + " is out of range: must satisfy |b| < R_A + R_B = " +
                      fmt_float(sum) + " " + about(d) + ", with collision.R_A = " + fmt_float(c.R_A) +
                      " and collision.R_B = " + fmt_float(c.R_B) +
                      ". Fix collision.b, or make collision.R_A or collision.R_B larger; the default b is " +
                      fmt_default(d) + " (head-on).");
  }
}

/// Orders the entries of a table by their position in the source, so the first
/// error reported is the first in the file.
std::vector<std::pair<std::string, const toml::node*>> in_source_order(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> v;
  for (const auto& [k, n] : t) v.emplace_back(std::string(k.str()), &n);
  std::stable_sort(v.begin(), v.end(), [](const auto& x, const auto& y) {
    const auto& a = x.second->source().begin;
    const auto& b = y.second->source().begin;
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return v;
}

toml::table parse_toml(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(std::string_view(text), std::string_view(origin));
  } catch (const toml::parse_error& e) {
    const auto& pos = e.source().begin;
    std::ostringstream m;
    m << origin << ":" << pos.line << ":" << pos.column << ": TOML syntax error: " << e.description()
      << " (line " << pos.line << ", column " << pos.column << "). Fix the syntax there; see the TOML format at "
      << "https://toml.io.";
    throw ConfigError(m.str());
  }
}

}  // namespace

// ---------------------------------------------------------------- public functions

RunConfig parse_config(const std::string& toml_text, const std::string& origin,
                       const std::vector<std::string>& other_sections) {
  const toml::table root = parse_toml(toml_text, origin);
  RunConfig cfg;
  const Fix fix{Fix::Mode::File, ""};
  for (const auto& [name, node] : in_source_order(root)) {
    if (std::find(other_sections.begin(), other_sections.end(), name) != other_sections.end()) continue;
    if (!is_section(name)) {
      if (node->is_table())
        throw ConfigError(unknown_section_message(origin, name, "Fix the section name or remove the section."));
      std::string m = origin + ": key " + name + " = " + fmt_node(*node) + " is outside any section.";
      if (const KeyDesc* c = closest_key("", name))
        m += " Did you mean " + full_name(*c) + "? Put it under [" + c->section + "].";
      else
        m += " Every key belongs in one of the sections " + known_sections() + ".";
      throw ConfigError(m);
    }
    const toml::table* sec = node->as_table();
    if (!sec)
      throw ConfigError(origin + ": " + name + " = " + fmt_node(*node) + " is " + node_type_name(*node) +
                        ", but " + name + " is a section. Write it as a table header [" + name +
                        "] followed by its keys.");
    for (const auto& [key, val] : in_source_order(*sec)) {
      const KeyDesc* d = find_key(name, key);
      if (!d)
        throw ConfigError(
            unknown_key_message(origin, name, key, fmt_node(*val), "Fix the spelling or remove the key."));
      set_key(cfg, *d, *val, origin, fix);
    }
  }
  check_cross(cfg, origin);
  return cfg;
}

RunConfig load_config(const std::filesystem::path& path) {
  const std::string origin = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw ConfigError(origin + ": the configuration file does not exist. Check the path.");
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(origin + ": is a folder, not a configuration file. Give the path of a .toml file.");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(origin + ": the configuration file cannot be opened for reading. Check its permissions.");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(origin + ": reading the configuration file failed.");
  return parse_config(ss.str(), origin);
}

void apply_overrides(RunConfig& cfg, const std::vector<std::string>& overrides) {
  auto trim = [](std::string s) {
    const char* ws = " \t\r\n";
    s.erase(0, s.find_first_not_of(ws));
    s.erase(s.find_last_not_of(ws) + 1);
    return s;
  };
  const std::string form = "An override has the form section.key=value, e.g. material.t_eps=0.05.";
  std::string applied;
  for (const auto& ov : overrides) {
    const std::string where = "override '" + ov + "'";
    const auto eq = ov.find('=');
    if (eq == std::string::npos) throw ConfigError(where + ": missing '='. " + form);
    const std::string lhs = trim(ov.substr(0, eq));
    const std::string rhs = trim(ov.substr(eq + 1));
    const auto dot = lhs.find('.');
    if (dot == std::string::npos) {
      std::string m = where + ": the key " + lhs + " (= " + rhs + ") does not name its section.";
      if (const KeyDesc* c = closest_key("", lhs)) m += " Did you mean " + full_name(*c) + "?";
      throw ConfigError(m + " " + form);
    }
    const std::string section = lhs.substr(0, dot);
    const std::string key = lhs.substr(dot + 1);
    if (!is_section(section)) throw ConfigError(unknown_section_message(where, section, form));
    const KeyDesc* d = find_key(section, key);
    if (!d) throw ConfigError(unknown_key_message(where, section, key, rhs, form));

    // The value is TOML: parse "x = <value>" and insist on exactly one key. A string key
    // also takes its value as a bare word (run.relax=none), which shells make easy to type.
    toml::table t;
    try {
      const bool bare_word = kind_of(*d) == Kind::Choice && !rhs.empty() && rhs.front() != '"' &&
                             rhs.front() != '\'' &&
                             rhs.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                                 std::string::npos;
      const std::string doc = "x = " + (bare_word ? "\"" + rhs + "\"" : rhs) + "\n";
      t = toml::parse(std::string_view(doc), std::string_view("override"));
    } catch (const toml::parse_error& e) {
      throw ConfigError(where + ": " + lhs + " = " + rhs + " is not a TOML value (" + std::string(e.description()) +
                        "); expected " + expected_type(kind_of(*d)) + ". " + form);
    }
    const toml::node* n = t.get("x");
    if (t.size() != 1 || !n)
      throw ConfigError(where + ": " + lhs + " = " + rhs + " is not a single TOML value; expected " +
                        expected_type(kind_of(*d)) + ". " + form);
    set_key(cfg, *d, *n, where, Fix{Fix::Mode::Override, fmt_value(cfg, *d)});
    applied += (applied.empty() ? "" : " ") + ov;
  }
  if (!overrides.empty()) check_cross(cfg, "after the overrides '" + applied + "'");
}

void validate(const RunConfig& cfg) {
  const std::string where = "configuration";
  for (const auto& d : kKeys) check_key(cfg, d, where, Fix{Fix::Mode::Code, ""});
  check_cross(cfg, where);
}

nlohmann::json config_to_json(const RunConfig& cfg) {
  nlohmann::json j = nlohmann::json::object();
  for (const char* s : kSections) j[s] = nlohmann::json::object();
  for (const auto& d : kKeys)
    std::visit([&](auto* p) { j[d.section][d.key] = *p; }, ref_of(d, cfg));
  return j;
}

namespace {

std::string toml_of(const RunConfig& cfg, bool canonical) {
  std::string out = "# fragsim configuration: every key with its value (units CGS).\n";
  for (const char* s : kSections) {
    std::string lines;
    for (const auto& d : kKeys) {
      if (std::string_view(d.section) != s) continue;
      if (canonical && d.never_canonical) continue;
      if (canonical && d.canonical_only_if_set && fmt_value(cfg, d) == fmt_default(d)) continue;
      if (canonical && d.canonical_absent_at && fmt_value(cfg, d) == d.canonical_absent_at) continue;
      std::string line = std::string(d.key) + " = " + fmt_value(cfg, d);
      if (line.size() < 28) line.resize(28, ' ');
      lines += line + "  # " + d.doc + " (unit: " + d.unit + ", " + range_text(d) + ")";
      if (*d.note) lines += std::string("; ") + d.note;
      lines += "\n";
    }
    if (!lines.empty()) out += std::string("\n[") + s + "]\n" + lines;
  }
  return out;
}

}  // namespace

std::string config_to_toml(const RunConfig& cfg) { return toml_of(cfg, false); }

std::string config_to_canonical_toml(const RunConfig& cfg) { return toml_of(cfg, true); }

std::vector<ConfigKeyInfo> config_keys() {
  std::vector<ConfigKeyInfo> keys;
  keys.reserve(kKeys.size());
  for (const auto& d : kKeys) {
    std::string meaning = d.doc;
    if (*d.note) meaning += std::string("; ") + d.note;
    keys.push_back({d.section, d.key, type_name(kind_of(d)), d.unit, fmt_default(d), range_text(d), meaning,
                    d.canonical_absent_at ? d.canonical_absent_at : ""});
  }
  return keys;
}

std::string config_reference_markdown() {
  auto esc = [](const std::string& s) {
    std::string r;
    for (char c : s) {
      if (c == '|') r += '\\';
      r += c;
    }
    return r;
  };
  std::string out =
      "| key | type | unit | default | allowed range | meaning |\n"
      "|-----|------|------|---------|---------------|---------|\n";
  for (const ConfigKeyInfo& k : config_keys()) {
    out += "| `" + k.section + "." + k.key + "` | " + k.type + " | " + esc(k.unit) + " | " + k.default_value +
           " | " + esc(k.range) + " | " + esc(k.meaning) + " |\n";
  }
  return out;
}

namespace {

/// Text for a roff line: backslashes doubled as \e, a minus before a digit as \- (a hyphen would
/// break there), and a leading "." or "'" guarded, so that no text reads as a request.
std::string roff_text(const std::string& t) {
  std::string r;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\\') {
      r += "\\e";
    } else if (c == '-' && i + 1 < t.size() && (std::isdigit(static_cast<unsigned char>(t[i + 1])) != 0)) {
      r += "\\-";
    } else {
      r += c;
    }
  }
  if (!r.empty() && (r[0] == '.' || r[0] == '\'')) r.insert(0, "\\&");
  return r;
}

}  // namespace

std::string config_reference_man(const std::string& version) {
  std::string m;
  m += ".TH FRAGSIM-CONFIG 5 \"\" \"fragsim " + roff_text(version) + "\" \"File Formats\"\n";
  m += ".SH NAME\nfragsim-config \\- the configuration file of fragsim: every key with its unit, default and "
       "allowed range\n";
  m += ".SH SYNOPSIS\n.nf\n[section]\nkey = value\n.fi\n";
  m += ".SH DESCRIPTION\n"
       "A configuration is a TOML file read by\n.BR fragsim\\-run (1)\n"
       "and, with a [study] section, by\n.BR fragsim\\-study (1).\n"
       "Every key is optional: a key left out has its default. Units are CGS (cm, g, s, erg; a unit of\n"
       ".B -\nis dimensionless). An unknown key, a value of the wrong type or out of its range is refused\n"
       "before anything runs, with a message that names the key, the value, the range and the fix, and\n"
       "exit status 2.\n"
       ".PP\n"
       ".B fragsim run CONFIG \\-\\-set section.key=value\n"
       "overrides a key of the file, checked the same way.\n"
       ".PP\n"
       ".B fragsim defaults\n"
       "prints a configuration with every key at its default;\n"
       ".B fragsim config\\-reference\n"
       "prints the table of this page as markdown. Both, and this page, are made from the key table\n"
       "that the parser checks every file against.\n"
       ".PP\n"
       "The documents named docs/NAME.md below are installed with fragsim, in share/doc/fragsim/docs/\n"
       "under its prefix (/usr/share/doc/fragsim/docs/ from the .deb), beside its README.md.\n";
  m += ".SH KEYS\n";
  std::string section;
  for (const ConfigKeyInfo& k : config_keys()) {
    if (k.section != section) {
      section = k.section;
      m += ".SS [" + roff_text(section) + "]\n";
    }
    m += ".TP\n.B " + roff_text(k.key) + "\n";
    m += roff_text(k.meaning) + ".\n.br\n";
    m += roff_text(k.type) + "; unit " + roff_text(k.unit) + "; default " + roff_text(k.default_value) +
         "; allowed " + roff_text(k.range) + ".\n";
  }
  m += ".SH EXAMPLE\n.nf\n[collision]\nR_A = 8.0      # cm\nv0 = 2500.0    # cm/s\n\n[run]\nsnapshots = 4\n.fi\n";
  m += ".SH SEE ALSO\n.BR fragsim (1),\n.BR fragsim\\-run (1),\n.BR fragsim\\-defaults (1),\n"
       ".BR fragsim\\-config\\-reference (1)\n";
  return m;
}

}  // namespace fragsim
