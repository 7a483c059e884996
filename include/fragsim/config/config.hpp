#pragma once
// The configuration file (TOML, read with toml++): sections [lattice], [material],
// [collision], [run], whose keys are the fields of params.hpp with the same names.
// Every key is optional (the default applies); an unknown key, a wrong type or a
// value out of range is an error that names the key, the value and the range.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/base/params.hpp"

namespace fragsim {

/// Bad input on the set-up path. what() is a complete message for the user.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses TOML text; `origin` names the source in messages (a path or "<string>").
/// Sections named in `other_sections` belong to the caller (e.g. [study]) and are skipped.
RunConfig parse_config(const std::string& toml_text, const std::string& origin,
                       const std::vector<std::string>& other_sections = {});
/// Reads and parses a file; a missing or unreadable file is a ConfigError naming the path.
RunConfig load_config(const std::filesystem::path& path);
/// Applies "section.key=value" overrides in order (value in TOML syntax: 2.5, true, 7,
/// "text"); each is checked like the file's keys. Integers are accepted for floats.
void apply_overrides(RunConfig& cfg, const std::vector<std::string>& overrides);
/// Range checks across all keys (also called by parse_config and apply_overrides).
void validate(const RunConfig& cfg);

/// Every input, after defaults, as JSON (the same sections and keys).
nlohmann::json config_to_json(const RunConfig& cfg);
/// The configuration as TOML text that parse_config reads back to the same values.
std::string config_to_toml(const RunConfig& cfg);
/// The same, less the keys added since the first results stores (the set-ups' keys, b_rel,
/// R_B_rel) while they have their defaults: the text that keys a study's store, so a study
/// written before those keys existed keeps its key.
std::string config_to_canonical_toml(const RunConfig& cfg);
/// One key of the configuration as the reference describes it, from the parser's own key table.
struct ConfigKeyInfo {
  std::string section, key;    ///< the key is section.key ([section] key = ... in a file)
  std::string type;            ///< "float", "integer", "boolean", "string", ...
  std::string unit;            ///< "cm", "dyn/cm^2", "-" (dimensionless)
  std::string default_value;   ///< as the reference prints it
  std::string range;           ///< the allowed range, as text
  std::string meaning;         ///< what it is, with its special values
  /// A key added with a default other than the value every study had before it existed: that
  /// earlier value (as the reference prints it), which resumes a store written before the key;
  /// empty for every other key.
  std::string earlier_value;
};
/// Every key, in the order of the reference.
std::vector<ConfigKeyInfo> config_keys();

/// The configuration reference as a markdown table (key, type, unit, default,
/// allowed range, meaning), rendered from the same key table the parser uses.
std::string config_reference_markdown();
/// The same reference as the man page fragsim-config(5) (roff, man macros), from the same key
/// table; `version` goes into its header. cmake/manpages.cmake installs it.
std::string config_reference_man(const std::string& version);

}  // namespace fragsim
