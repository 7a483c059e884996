// libFuzzer target: the study file. Property: accepted (and round-trips through
// study_to_toml with the same hash) or refused with a ConfigError that has a message.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fragsim/config/config.hpp"
#include "study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fragsim::StudyDef s = fragsim::parse_study(text, "fuzz-study.toml");
    const fragsim::StudyDef back = fragsim::parse_study(fragsim::study_to_toml(s), "round trip");
    if (fragsim::study_hash(back) != fragsim::study_hash(s)) std::abort();
  } catch (const fragsim::ConfigError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
