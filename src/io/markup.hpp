#pragma once
// Text inside XML and HTML (the VTK collection, the report page, the viewer page).
#include <string>
#include <string_view>

namespace fragsim {

/// `s` with & < > " ' replaced by their character references: safe in element text and
/// in quoted attribute values of both XML and HTML.
std::string escape_markup(std::string_view s);

}  // namespace fragsim
