// libFuzzer target: the configuration parser. The input is TOML text, then optionally a
// NUL byte and --set strings, one per line. The property: every input is either accepted
// (and then valid, and round-trips through TOML) or refused with a ConfigError that has
// a message. Anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "fragsim/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = in.find('\0');
  const std::string text = in.substr(0, nul);
  std::vector<std::string> sets;
  if (nul != std::string::npos) {
    std::istringstream rest(in.substr(nul + 1));
    for (std::string line; std::getline(rest, line);) sets.push_back(line);
  }
  using fragsim::ConfigError;
  try {
    fragsim::RunConfig cfg = fragsim::parse_config(text, "fuzz.toml");
    fragsim::apply_overrides(cfg, sets);
    fragsim::validate(cfg);
    // An accepted configuration reads back to itself.
    const std::string again = fragsim::config_to_toml(cfg);
    if (fragsim::config_to_toml(fragsim::parse_config(again, "round trip")) != again) std::abort();
  } catch (const ConfigError& e) {
    if (std::string(e.what()).empty()) std::abort();  // every refusal says why
  }
  return 0;
}
