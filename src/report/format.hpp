#pragma once
// Text and numbers of the report: HTML escaping (io/markup.hpp), gnuplot and shell quoting, and the
// number formats shared by the page (HTML) and the figures' keys (gnuplot enhanced text).
#include <string>
#include <string_view>

#include "io/markup.hpp"

namespace fragsim::report_detail {

using fragsim::escape_markup;

/// Where a formatted number goes: the page, or a gnuplot label in enhanced text.
enum class Style { html, gnuplot };

/// A double-quoted gnuplot string literal.
std::string gp_quote(std::string_view s);

/// A single-quoted POSIX shell word.
std::string sh_quote(const std::string& s);

/// `v` with `decimals` digits after the point.
std::string fixed(double v, int decimals);

/// Full precision, for numbers written into scripts.
std::string g17(double v);

/// Two digits at least, zero-padded: the NN of figNN.
std::string num_str(int n);

/// The text of a missing value: a dash on the page, "n/a" in a figure.
std::string missing_text(Style st);

/// `sig` significant digits; plain decimals for 1e-3 <= |v| < 1e5, else a power of ten.
std::string fmt_num(double v, int sig, Style st);

/// "value ± error", the error to two significant digits and the value to the same
/// decimal place; a common power of ten outside 1e-3 .. 1e5. Without a usable
/// error, the value alone to four digits.
std::string fmt_pm(double v, double err, Style st);

/// A count as a plain integer (rounded), "—" when not finite.
std::string whole(double v);

}  // namespace fragsim::report_detail
