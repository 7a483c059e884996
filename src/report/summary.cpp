// The main results of a study's analysis as the command line prints them after `fragsim study` and
// `fragsim analyze` (fragsim/report/report.hpp).
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <string>

#include "fragsim/base/measurement.hpp"
#include "fragsim/report/report.hpp"
#include "report/data.hpp"

namespace fragsim {

namespace {

/// Appends printf-formatted text to `out`.
[[gnu::format(printf, 2, 3)]] void appendf(std::string& out, const char* fmt, ...) {
  char t[4096];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(t, sizeof t, fmt, args);
  va_end(args);
  if (n > 0) out.append(t, static_cast<std::size_t>(std::min<int>(n, static_cast<int>(sizeof t) - 1)));
}

/// One estimate of an analysis as the summary prints it: "0.4474 +- 0.011", or "not measured (why)"
/// by the rule that the report and analysis.json follow (fragsim/base/measurement.hpp).
std::string measured_text(const EstimateJson& e, Quantity q, const char* name) {
  const Reading r = read_measurement(e.is_null() ? nullptr : &e, q, name);
  if (!r.measured) return "not measured (" + r.reason + ")";
  std::string s;
  if (std::isfinite(r.error)) {
    appendf(s, "%.4g +- %.2g", r.value, r.error);
  } else {
    appendf(s, "%.4g", r.value);
  }
  return s;
}

/// A bias of the percolation twin (bias_reading) as text, signed.
std::string bias_text(const EstimateJson& b, const char* name) {
  const Reading r = report_detail::bias_reading(b, name);
  if (!r.measured) return "not measured (" + r.reason + ")";
  std::string s;
  if (std::isfinite(r.error)) {
    appendf(s, "%+.3g +- %.2g", r.value, r.error);
  } else {
    appendf(s, "%+.3g", r.value);
  }
  return s;
}

/// The twin of radius R that was measured; nullptr when there is none.
const TwinMeasured* twin_at(const StudyAnalysis& A, double R) {
  if (!A.critical) return nullptr;
  for (const TwinRow& t : A.critical->twin)
    if (t.R == R && t.measured) return &*t.measured;
  return nullptr;
}

}  // namespace

std::string analysis_summary(const StudyAnalysis& A) {
  std::string out;
  appendf(out,
          "E_s: %.4e erg (calibration at eta = %g; it fixes the eta axis); pooled energy per break %.4e erg "
          "(%+.1f %%)\n",
          A.E_s_calibration, A.calibration_eta, A.E_s_pooled, 100.0 * A.E_s_pooled_relative_change);
  for (const ThresholdRow& t : A.threshold) {
    appendf(out, "R = %g cm: E_d = %.4e erg, eta_0 = %.4f (%lld events)\n", t.R, t.E_d, t.eta_0,
            static_cast<long long>(t.n.value_or(0)));
  }
  if (A.eta_c_by_R.size() > 1) {
    for (const RadiusRow& r : A.eta_c_by_R)
      appendf(out, "R = %g cm: eta_c = %s from <eps_R>, %s from <M2/M1>\n", r.R,
              measured_text(r.eta_c_epsR, Quantity::eta_c, "eta_c").c_str(),
              measured_text(r.eta_c_M2M1, Quantity::eta_c, "eta_c").c_str());
    if (A.critical) {
      const Collapse& c = A.critical->collapse;
      appendf(out, "collapse of <M2/M1>(eta, R): gamma/nu = %s, 1/nu = %s, eta_c = %s\n",
              measured_text(c.gamma_over_nu, Quantity::exponent, "gamma/nu").c_str(),
              measured_text(c.inv_nu, Quantity::exponent, "1/nu").c_str(),
              measured_text(c.eta_c, Quantity::eta_c, "eta_c").c_str());
    }
  }
  const double R_max = A.eta_c_by_R.empty() ? std::numeric_limits<double>::quiet_NaN() : A.eta_c_by_R.back().R;
  if (std::isfinite(R_max)) appendf(out, "at the largest R, %g cm:\n", R_max);
  appendf(out, "eta_c from <eps_R>: %s\n", measured_text(A.eta_c_epsR, Quantity::eta_c, "eta_c").c_str());
  appendf(out, "eta_c from <M2/M1>: %s\n", measured_text(A.eta_c_M2M1, Quantity::eta_c, "eta_c").c_str());
  // Each exponent with the bias that the same analysis has on its percolation twin at that R.
  const TwinMeasured* twin = twin_at(A, R_max);
  auto with_bias = [&](const std::string& text, EstimateJson TwinEstimates::*bias, const char* name) {
    if (!twin) return text;
    const std::string L = std::to_string(twin->L.value_or(0));
    return text + "; the method's bias on its percolation twin (" + L + " x " + L + "): " + bias_text(twin->bias.*bias, name);
  };
  appendf(out, "beta = %s\n", with_bias(measured_text(A.beta, Quantity::exponent, "beta"), &TwinEstimates::beta, "beta").c_str());
  appendf(out, "gamma = %s\n",
          with_bias(measured_text(A.gamma, Quantity::exponent, "gamma"), &TwinEstimates::gamma, "gamma").c_str());
  appendf(out, "tau = %s\n", with_bias(measured_text(A.tau, Quantity::tau, "tau"), &TwinEstimates::tau, "tau").c_str());
  return out;
}

}  // namespace fragsim
