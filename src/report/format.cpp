#include "report/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fragsim::report_detail {
namespace {

std::string strip_zeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string times_pow10(int p, Style st) {
  return st == Style::html ? " × 10<sup>" + std::to_string(p) + "</sup>" : "×10^{" + std::to_string(p) + "}";
}

}  // namespace

std::string gp_quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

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

std::string g17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string num_str(int n) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02d", n);
  return buf;
}

std::string missing_text(Style st) { return st == Style::html ? "—" : "n/a"; }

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
  // Appended, not "(" + std::string: g++ 12 warns falsely (-Wrestrict) on that at -O3.
  std::string s = "(";
  s += fixed(v / scale, d) + " ± " + fixed(err / scale, d) + ")" + times_pow10(mag, st);
  return s;
}

std::string whole(double v) { return std::isfinite(v) ? fixed(std::round(v), 0) : missing_text(Style::html); }

}  // namespace fragsim::report_detail
