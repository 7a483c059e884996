#include "analysis/critical.hpp"

#include <algorithm>
#include <cmath>

namespace fragsim::analysis {

PeakShape peak_shape(std::span<const PointSummary> points) {
  PeakShape s;
  std::size_t im = points.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double v = points[i].mean_size.value;
    if (std::isfinite(v) && (im == points.size() || v > points[im].mean_size.value)) im = i;
  }
  if (im == points.size()) return s;
  const double top = points[im].mean_size.value;
  s.height = {top, points[im].mean_size.se};
  s.eta_at = points[im].eta;
  const double half = 0.5 * top;
  // The first crossing of half the maximum on each side, walking out from the peak.
  auto crossing = [&](int dir) {
    for (int i = static_cast<int>(im) + dir; i >= 0 && i < static_cast<int>(points.size()); i += dir) {
      const double y = points[static_cast<std::size_t>(i)].mean_size.value;
      if (!std::isfinite(y)) continue;
      if (y <= half) {
        // Between this point and the nearest finite one towards the peak.
        int j = i - dir;
        while (!std::isfinite(points[static_cast<std::size_t>(j)].mean_size.value)) j -= dir;
        const PointSummary& a = points[static_cast<std::size_t>(j)];
        const PointSummary& b = points[static_cast<std::size_t>(i)];
        const double w = (a.mean_size.value - half) / (a.mean_size.value - b.mean_size.value);
        return a.eta + w * (b.eta - a.eta);
      }
    }
    return kNaN;
  };
  const double lo = crossing(-1), hi = crossing(+1);
  if (std::isfinite(lo) && std::isfinite(hi)) s.fwhm = hi - lo;
  return s;
}

CriticalSummary critical_summary(const std::vector<Series>& series, const std::vector<SeriesAnalysis>& analyses,
                                 const AnalysisParams& p, const CriticalParams& c) {
  CriticalSummary out;
  const std::size_t n = std::min(series.size(), analyses.size());
  std::vector<double> L, wL, log_w;
  std::vector<Value> heights, etas;
  std::vector<CollapseCurve> curves;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const SeriesAnalysis& a = analyses[i];
    SizeSummary s;
    s.R = a.R;
    const CriticalPoint& cp = a.eta_c_source == CriticalFrom::eps_R ? a.eta_c_eps : a.eta_c_size;
    s.eta_c = {a.eta_c, cp.boot_sd};
    s.peak = peak_shape(a.points);
    for (double w : c.tau_pool_widths) s.tau.push_back(tau_pooled(series[i], a.eta_c, w * c.spacing, p));
    s.sensitivity = eta_c_sensitivity(a.points, a.eta_c, cp.boot_sd, p);
    L.push_back(a.R);
    heights.push_back(s.peak.height);
    etas.push_back(s.eta_c);
    if (std::isfinite(s.peak.fwhm) && s.peak.fwhm > 0.0) {
      wL.push_back(std::log(a.R));
      log_w.push_back(std::log(s.peak.fwhm));
    }
    if (std::isfinite(a.eta_c)) {
      CollapseCurve cc;
      cc.L = a.R;
      for (const PointSummary& q : a.points) {
        if (!(std::fabs(q.eta - a.eta_c) <= c.collapse_t_max * std::fabs(a.eta_c))) continue;
        cc.eta.push_back(q.eta);
        cc.y.push_back(q.mean_size.value);
        cc.se.push_back(q.mean_size.se);
      }
      curves.push_back(std::move(cc));
      lo = std::min(lo, a.eta_c);
      hi = std::max(hi, a.eta_c);
    }
    out.sizes.push_back(std::move(s));
  }
  out.height = fit_power_law(L, heights, 3);
  // The width has no error of its own: a plain least-squares line in logs, its slope's
  // error from the scatter of the points about it.
  if (wL.size() >= 3) {
    out.width.line = fit_line(wL, log_w);
    out.width.exponent = {out.width.line.slope, out.width.line.slope_se};
  } else {
    out.width.reason = "the width at half maximum needs 3 or more sizes where the peak falls below half on both "
                       "sides; " + std::to_string(wL.size()) + " have it";
  }
  CollapseSearch box;
  if (std::isfinite(lo)) {
    box.eta_c_lo = std::max(0.0, lo - c.collapse_eta_margin);
    box.eta_c_hi = hi + c.collapse_eta_margin;
  }
  out.collapse = fit_collapse(curves, box);
  if (out.collapse.ok()) {
    out.eta_inf = extrapolate_eta_c(L, etas, out.collapse.b.value, out.collapse.b.se);
  } else {
    out.eta_inf.reason = "no collapse, so no 1/nu: " + out.collapse.reason;
  }
  return out;
}

}  // namespace fragsim::analysis
