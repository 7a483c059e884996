// The critical point across sizes (analysis.json "critical", docs/STUDY.md section 5): the
// collapse and the extrapolated eta_c, tau pooled around eta_c and beta and gamma with eta_c
// moved, per R, and the percolation twin's measurements with each one's bias.
#include <cmath>
#include <string>

#include "report/tables.hpp"

namespace fragsim::report_detail {

namespace {

Reading exponent_of(const json& j, const char* key, const char* name) {
  return reading(j, key, Quantity::exponent, name);
}

/// gamma/nu, 1/nu and eta_c of a collapse, and its quality.
std::string collapse_rows(const json* frag, const json* twin, Reasons& why) {
  const json none = json::object();
  const json& f = frag ? *frag : none;
  // No twin collapse (fewer than two radii have a twin): its cells are empty, not "not measured".
  const bool has_twin = twin && twin->is_object();
  const json& t = has_twin ? *twin : none;
  const json* exact = member(t, "exact");
  auto exact_cell = [&](const char* k) { return exact ? fmt_num(num(*exact, k), 4, Style::html) : "—"; };
  auto twin_cell = [&](const Reading& r) { return has_twin ? why.cell(r) : std::string("—"); };
  std::string s;
  s += row({"γ/ν", why.cell(exponent_of(f, "gamma_over_nu", "gamma/nu")),
            twin_cell(exponent_of(t, "gamma_over_nu", "gamma/nu")), exact_cell("gamma_over_nu")});
  s += row({"1/ν", why.cell(exponent_of(f, "inv_nu", "1/nu")), twin_cell(exponent_of(t, "inv_nu", "1/nu")),
            exact_cell("inv_nu")});
  s += row({"η<sub>c</sub> (twin: x<sub>c</sub>)", why.cell(reading(f, "eta_c", Quantity::eta_c, "eta_c")),
            twin_cell(reading(t, "eta_c", Quantity::eta_c, "x_c")), exact_cell("x_c")});
  auto quality = [](const json& c) {
    const double S = num(c, "quality_S");
    return std::isfinite(S) ? fmt_num(S, 3, Style::html) + " (" + fmt_num(num(c, "points"), 4, Style::html) + " points)"
                            : std::string("—");
  };
  s += row({"quality S (points)", quality(f), quality(t), "—"});
  return s;
}

/// Per R: eta_c, tau pooled at each width, beta and gamma at eta_c - its error, eta_c, eta_c + its error.
std::string by_radius_rows(const json& by_R, Reasons& why) {
  std::string s;
  for (const auto& r : by_R) {
    std::string tau;
    if (const json* tp = member(r, "tau_pooled"); tp && tp->is_array()) {
      for (const auto& t : *tp) {
        if (!tau.empty()) tau += "<br>";
        tau += "±" + fmt_num(num(t, "half_width"), 3, Style::html) + ": " +
               why.cell(reading(t, "tau", Quantity::tau, "tau")) + " (" + fmt_num(num(t, "events"), 4, Style::html) +
               " events)";
      }
    }
    auto three = [&](const char* k, const char* name) {
      const json* e = member(r, k);
      if (!e) return std::string("—");
      return why.cell(exponent_of(*e, "eta_c_minus", name)) + "<br>" + why.cell(exponent_of(*e, "eta_c", name)) +
             "<br>" + why.cell(exponent_of(*e, "eta_c_plus", name));
    };
    s += row({fmt_num(num(r, "R"), 4, Style::html), why.cell(reading(r, "eta_c", Quantity::eta_c, "eta_c")), tau,
              three("beta", "beta"), three("gamma", "gamma")});
  }
  return s;
}

/// A bias, measured - exact, where the quantity was measured: its value and error as they are (a bias
/// consistent with zero is a result, not a failed measurement); else "not measured" with the reason.
std::string bias_cell(const json* b, const char* name, Reasons& why) {
  if (!b) return "—";
  const double v = num(*b, "value"), e = num(*b, "error");
  if (std::isfinite(v)) return std::isfinite(e) ? fmt_pm(v, e, Style::html) : fmt_num(v, 3, Style::html);
  return why.cell(fragsim::read_measurement(b, Quantity::any_sign, name));
}

/// The twin of each R: every quantity measured on it, the exact value and the bias.
std::string twin_rows(const json& twin, Reasons& why) {
  static const char* const keys[][3] = {{"x_c", "x<sub>c</sub>", "eta_c"},
                                        {"tau", "τ", "tau"},
                                        {"beta", "β", "exponent"},
                                        {"gamma", "γ", "exponent"},
                                        {"mu3_mu2", "μ<sub>3</sub>/μ<sub>2</sub>", "moment"},
                                        {"mu5_mu2", "μ<sub>5</sub>/μ<sub>2</sub>", "moment"}};
  std::string s;
  for (const auto& t : twin) {
    const std::string where = fmt_num(num(t, "R"), 4, Style::html) + " cm";
    if (const json* r = member(t, "reason"); r && r->is_string()) {
      s += "<tr><th>" + where + "</th><td colspan=\"5\">" + escape_markup(r->get<std::string>()) + "</td></tr>\n";
      continue;
    }
    const std::string lattice = fmt_num(num(t, "L"), 4, Style::html) + " × " + fmt_num(num(t, "L"), 4, Style::html);
    const json* exact = member(t, "exact");
    const json* bias = member(t, "bias");
    for (const auto& k : keys) {
      const std::string kind = k[2];
      const Quantity q = kind == "eta_c" ? Quantity::eta_c
                         : kind == "tau" ? Quantity::tau
                         : kind == "moment" ? Quantity::moment_ratio
                                            : Quantity::exponent;
      const Reading m = reading(t, k[0], q, k[0]);
      s += row({where + ", " + lattice, k[1], why.cell(m), exact ? fmt_num(num(*exact, k[0]), 4, Style::html) : "—",
                bias_cell(bias ? member(*bias, k[0]) : nullptr, k[0], why)});
    }
  }
  return s;
}

/// A table across the section's width: its heading, the line under it, the rows (header included)
/// and the reasons the rows gave. The rows are made before this is called, so that `why` holds
/// their reasons (the operands of + are not evaluated in order).
std::string wide_table(const char* title, const char* sub, const std::string& rows, const Reasons& why) {
  return std::string("<div class=\"wide\"><h3>") + title + "</h3>\n<p class=\"sub\">" + sub +
         "</p>\n<table class=\"compact\">\n" + rows + "</table>\n" + why.list() + "</div>\n";
}

}  // namespace

std::string critical_tables(const Ctx& ctx) {
  const json* c = member(ctx.a, "critical");
  if (!c || !c->is_object()) return {};
  std::string s =
      "<section id=\"critical\" class=\"table\">\n<h2>The critical point across sizes</h2>\n<p class=\"sub\">"
      "STUDY.md section 5: the data collapse of ⟨M<sub>2</sub>/M<sub>1</sub>⟩(η, R) (figure 19), η<sub>c</sub> "
      "extrapolated with the collapse's 1/ν, τ from F(m) pooled over the points near η<sub>c</sub>, β and γ "
      "with η<sub>c</sub> moved by its error, and the same analysis on bond percolation of as many sites as a "
      "disc has polygons (the twin), whose exact exponents give the method's bias. An exponent of the discs is "
      "compared with anything only together with that bias. Refinement spacing " +
      fmt_num(num(*c, "spacing"), 3, Style::html) + ".</p>\n<div class=\"tables\">\n";
  {
    Reasons why;
    s += "<div><h3>Collapse</h3>\n<table>\n" +
         row({"quantity", "fragmentation", "percolation twin", "exact (2D percolation)"}, true) +
         collapse_rows(member(*c, "collapse"), member(*c, "twin_collapse"), why);
    s += row({"η<sub>c</sub>(R → ∞)", why.cell(reading(*c, "eta_c_inf", Quantity::eta_c, "eta_c(R -> inf)")), "—",
              "—"});
    s += "</table>\n" + why.list() + "</div>\n";
  }
  if (const json* by_R = member(*c, "by_R"); by_R && by_R->is_array() && !by_R->empty()) {
    Reasons why;
    const std::string rows = by_radius_rows(*by_R, why);
    s += wide_table("Near η<sub>c</sub>, by radius",
                    "τ pooled over the points within the half width of η<sub>c</sub> (in η); β and γ each at "
                    "η<sub>c</sub> − its error, η<sub>c</sub> and η<sub>c</sub> + its error (three lines).",
                    row({"R (cm)", "η<sub>c</sub>", "τ pooled", "β", "γ"}, true) + rows, why);
  }
  if (const json* twin = member(*c, "twin"); twin && twin->is_array() && !twin->empty()) {
    Reasons why;
    const std::string rows = twin_rows(*twin, why);
    s += wide_table("The percolation twin: the method's bias",
                    "Bias = measured on the twin − exact; <code>data/twin.csv</code> has its "
                    "⟨M<sub>2</sub>/M<sub>1</sub>⟩ curves.",
                    row({"R, lattice", "quantity", "twin", "exact", "bias"}, true) + rows, why);
  }
  return s + "</div>\n</section>\n";
}

}  // namespace fragsim::report_detail
