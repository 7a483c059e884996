#include "analysis/critical.hpp"

#include <algorithm>
#include <cmath>

namespace fragsim::analysis {

CriticalSummary critical_summary(const std::vector<Series>& series, const std::vector<SeriesAnalysis>& analyses,
                                 const AnalysisParams& p, const CriticalParams& c) {
  CriticalSummary out;
  const std::size_t n = std::min(series.size(), analyses.size());
  std::vector<double> L;
  std::vector<Value> etas;
  std::vector<CollapseCurve> curves;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const SeriesAnalysis& a = analyses[i];
    SizeSummary s;
    s.R = a.R;
    const CriticalPoint& cp = a.eta_c_source == CriticalFrom::eps_R ? a.eta_c_eps : a.eta_c_M2M1;
    s.eta_c = {a.eta_c, cp.boot_sd};
    for (double w : c.tau_pool_widths) s.tau.push_back(tau_pooled(series[i], a.eta_c, w * c.spacing, p));
    s.sensitivity = eta_c_sensitivity(a.points, a.eta_c, cp.boot_sd, p);
    L.push_back(a.R);
    etas.push_back(s.eta_c);
    if (std::isfinite(a.eta_c)) {
      CollapseCurve cc;
      cc.L = a.R;
      for (const PointSummary& q : a.points) {
        if (!(std::fabs(q.eta - a.eta_c) <= c.collapse_t_max * std::fabs(a.eta_c))) continue;
        cc.eta.push_back(q.eta);
        cc.y.push_back(q.M2M1.value);
        cc.se.push_back(q.M2M1.se);
      }
      curves.push_back(std::move(cc));
      lo = std::min(lo, a.eta_c);
      hi = std::max(hi, a.eta_c);
    }
    out.sizes.push_back(std::move(s));
  }
  CollapseSearch box;
  if (std::isfinite(lo)) {
    box.eta_c_lo = std::max(0.0, lo - c.collapse_eta_margin);
    box.eta_c_hi = hi + c.collapse_eta_margin;
  }
  out.collapse = fit_collapse(curves, box);
  if (out.collapse.ok() && !out.collapse.unbounded[2].empty()) {
    out.eta_inf.reason = "1/nu is not measured: " + out.collapse.unbounded[2];
  } else if (out.collapse.ok()) {
    out.eta_inf = extrapolate_eta_c(L, etas, out.collapse.b.value, out.collapse.b.se);
  } else {
    out.eta_inf.reason = "no collapse, so no 1/nu: " + out.collapse.reason;
  }
  return out;
}

}  // namespace fragsim::analysis
