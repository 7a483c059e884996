#pragma once
#include <string_view>

namespace fragsim {
/// Code version recorded in every output: "<project version>+<git describe>".
std::string_view code_version();
}  // namespace fragsim
