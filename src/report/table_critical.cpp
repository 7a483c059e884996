// The critical point across sizes (analysis.json "critical", docs/STUDY.md section 5): the
// collapse and the extrapolated eta_c, tau pooled around eta_c and beta and gamma with eta_c
// moved, per R, and the percolation twin's measurements with each one's bias.
#include <cmath>
#include <string>

#include "report/tables.hpp"

namespace fragsim::report_detail {

namespace {

Reading exponent_of(const EstimateJson& e, const char* name) { return reading(e, Quantity::exponent, name); }

/// gamma/nu, 1/nu and eta_c of a collapse, and its quality.
std::string collapse_rows(const Collapse& f, const std::optional<Collapse>& twin, Reasons& why) {
  // No twin collapse (fewer than two radii have a twin): its cells are empty, not "not measured".
  const Collapse none;
  const Collapse& t = twin ? *twin : none;
  const CollapseExact* exact = t.exact ? &*t.exact : nullptr;
  auto exact_cell = [&](double CollapseExact::*k) { return exact ? fmt_num(exact->*k, 4, Style::html) : "—"; };
  auto twin_cell = [&](const Reading& r) { return twin ? why.cell(r) : std::string("—"); };
  std::string s;
  s += row({"γ/ν", why.cell(exponent_of(f.gamma_over_nu, "gamma/nu")), twin_cell(exponent_of(t.gamma_over_nu, "gamma/nu")),
            exact_cell(&CollapseExact::gamma_over_nu)});
  s += row({"1/ν", why.cell(exponent_of(f.inv_nu, "1/nu")), twin_cell(exponent_of(t.inv_nu, "1/nu")),
            exact_cell(&CollapseExact::inv_nu)});
  s += row({"η<sub>c</sub> (twin: x<sub>c</sub>)", why.cell(reading(f.eta_c, Quantity::eta_c, "eta_c")),
            twin_cell(reading(t.eta_c, Quantity::eta_c, "x_c")), exact_cell(&CollapseExact::x_c)});
  auto quality = [](const Collapse& c) {
    return std::isfinite(c.quality_S)
               ? fmt_num(c.quality_S, 3, Style::html) + " (" + fmt_num(num(c.points), 4, Style::html) + " points)"
               : std::string("—");
  };
  s += row({"quality S (points)", quality(f), quality(t), "—"});
  return s;
}

/// Per R: eta_c, tau pooled at each width, beta and gamma at eta_c - its error, eta_c, eta_c + its error.
std::string by_radius_rows(const std::vector<CriticalRadiusRow>& by_R, Reasons& why) {
  std::string s;
  for (const CriticalRadiusRow& r : by_R) {
    std::string tau;
    for (const PooledTauRow& t : r.tau_pooled) {
      if (!tau.empty()) tau += "<br>";
      tau += "±" + fmt_num(t.half_width, 3, Style::html) + ": " + why.cell(reading(t.tau, Quantity::tau, "tau")) + " (" +
             fmt_num(num(t.events), 4, Style::html) + " events)";
    }
    auto three = [&](const AtShiftedEtaC& e, const char* name) {
      return why.cell(exponent_of(e.eta_c_minus, name)) + "<br>" + why.cell(exponent_of(e.eta_c, name)) + "<br>" +
             why.cell(exponent_of(e.eta_c_plus, name));
    };
    s += row({fmt_num(r.R, 4, Style::html), why.cell(reading(r.eta_c, Quantity::eta_c, "eta_c")), tau,
              three(r.beta, "beta"), three(r.gamma, "gamma")});
  }
  return s;
}

/// A bias (bias_reading) in a cell: "—" where the twin has no such estimate.
std::string bias_cell(const EstimateJson& b, const char* name, Reasons& why) {
  if (!present(b)) return "—";
  const Reading r = bias_reading(b, name);
  if (!r.measured) return why.cell(r);
  return std::isfinite(r.error) ? fmt_pm(r.value, r.error, Style::html) : fmt_num(r.value, 3, Style::html);
}

/// The twin of each R: every quantity measured on it, the exact value and the bias.
std::string twin_rows(const std::vector<TwinRow>& twin, Reasons& why) {
  struct Of {
    const char* key;
    const char* html;
    Quantity q;
    EstimateJson TwinMeasured::*measured;
    double TwinExact::*exact;
    EstimateJson TwinEstimates::*bias;
  };
  static constexpr Of kOf[] = {
      {"x_c", "x<sub>c</sub>", Quantity::eta_c, &TwinMeasured::x_c, &TwinExact::x_c, &TwinEstimates::x_c},
      {"tau", "τ", Quantity::tau, &TwinMeasured::tau, &TwinExact::tau, &TwinEstimates::tau},
      {"beta", "β", Quantity::exponent, &TwinMeasured::beta, &TwinExact::beta, &TwinEstimates::beta},
      {"gamma", "γ", Quantity::exponent, &TwinMeasured::gamma, &TwinExact::gamma, &TwinEstimates::gamma},
      {"mu3_mu2", "μ<sub>3</sub>/μ<sub>2</sub>", Quantity::moment_ratio, &TwinMeasured::mu3_mu2, &TwinExact::mu3_mu2,
       &TwinEstimates::mu3_mu2},
      {"mu5_mu2", "μ<sub>5</sub>/μ<sub>2</sub>", Quantity::moment_ratio, &TwinMeasured::mu5_mu2, &TwinExact::mu5_mu2,
       &TwinEstimates::mu5_mu2}};
  std::string s;
  for (const TwinRow& t : twin) {
    const std::string where = fmt_num(t.R, 4, Style::html) + " cm";
    if (t.reason) {
      s += "<tr><th>" + where + "</th><td colspan=\"5\">" + escape_markup(*t.reason) + "</td></tr>\n";
      continue;
    }
    const TwinMeasured none;
    const TwinMeasured& m = t.measured ? *t.measured : none;
    const std::string L = fmt_num(num(m.L), 4, Style::html);
    for (const Of& k : kOf) {
      s += row({where + ", " + L + " × " + L, k.html, why.cell(reading(m.*k.measured, k.q, k.key)),
                fmt_num(m.exact.*k.exact, 4, Style::html), bias_cell(m.bias.*k.bias, k.key, why)});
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
  if (!ctx.A.critical) return {};
  const Critical& c = *ctx.A.critical;
  std::string s =
      "<section id=\"critical\" class=\"table\">\n<h2>The critical point across sizes</h2>\n<p class=\"sub\">"
      "STUDY.md section 5: the data collapse of ⟨M<sub>2</sub>/M<sub>1</sub>⟩(η, R) (figure 19), η<sub>c</sub> "
      "extrapolated with the collapse's 1/ν, τ from F(m) pooled over the points near η<sub>c</sub>, β and γ "
      "with η<sub>c</sub> moved by its error, and the same analysis on bond percolation of as many sites as a "
      "disc has polygons (the twin), whose exact exponents give the method's bias. An exponent of the discs is "
      "compared with anything only together with that bias. Refinement spacing " +
      fmt_num(c.spacing, 3, Style::html) + ".</p>\n<div class=\"tables\">\n";
  {
    Reasons why;
    s += "<div><h3>Collapse</h3>\n<table>\n" +
         row({"quantity", "fragmentation", "percolation twin", "exact (2D percolation)"}, true) +
         collapse_rows(c.collapse, c.twin_collapse, why);
    s += row({"η<sub>c</sub>(R → ∞)", why.cell(reading(c.eta_c_inf, Quantity::eta_c, "eta_c(R -> inf)")), "—", "—"});
    s += "</table>\n" + why.list() + "</div>\n";
  }
  if (!c.by_R.empty()) {
    Reasons why;
    const std::string rows = by_radius_rows(c.by_R, why);
    s += wide_table("Near η<sub>c</sub>, by radius",
                    "τ pooled over the points within the half width of η<sub>c</sub> (in η); β and γ each at "
                    "η<sub>c</sub> − its error, η<sub>c</sub> and η<sub>c</sub> + its error (three lines).",
                    row({"R (cm)", "η<sub>c</sub>", "τ pooled", "β", "γ"}, true) + rows, why);
  }
  if (!c.twin.empty()) {
    Reasons why;
    const std::string rows = twin_rows(c.twin, why);
    s += wide_table("The percolation twin: the method's bias",
                    "Bias = measured on the twin − exact; <code>data/twin.csv</code> has its "
                    "⟨M<sub>2</sub>/M<sub>1</sub>⟩ curves.",
                    row({"R, lattice", "quantity", "twin", "exact", "bias"}, true) + rows, why);
  }
  return s + "</div>\n</section>\n";
}

}  // namespace fragsim::report_detail
