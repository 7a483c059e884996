#include "analysis/percolation_twin.hpp"

#include <algorithm>
#include <cmath>

namespace fragsim::analysis {

int twin_side(double polygons) { return std::max(2, static_cast<int>(std::lround(std::sqrt(std::max(0.0, polygons))))); }

TwinSpec twin_spec(int L, const std::vector<double>& eta, const std::vector<int>& n_events, double spacing,
                   double half_width, int n_refine, int rounds, int max_points, double eta_ref, std::uint64_t seed) {
  TwinSpec t;
  const double s = PercolationExact::p_c / eta_ref;  // x_c = 1 - p_c = 1/2
  t.L = L;
  for (std::size_t i = 0; i < eta.size(); ++i) {
    const double x = eta[i] * s;
    if (!(x > 0.0 && x < 1.0)) continue;  // x = 1 - p must be a probability
    t.x.push_back(x);
    t.n.push_back(i < n_events.size() ? n_events[i] : n_events.empty() ? 1 : n_events.back());
  }
  t.spacing = spacing * s;
  t.half_width = half_width * s;
  t.n_refine = n_refine;
  t.rounds = rounds;
  t.max_points = max_points;
  t.seed = seed;
  return t;
}

namespace {

AnalysisParams twin_params(AnalysisParams p) {
  p.critical_from = CriticalFrom::M2M1;  // percolation has no energy
  return p;
}

}  // namespace

TwinResult percolation_twin(const TwinSpec& spec, const AnalysisParams& params) {
  const AnalysisParams p = twin_params(params);
  TwinResult out;
  out.L = spec.L;
  std::vector<double> xs = spec.x;
  std::vector<int> ns = spec.n;
  auto build = [&]() {
    SeriesBuilder b(1.0);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      for (int r = 0; r < ns[i]; ++r) {
        const std::uint64_t index = (static_cast<std::uint64_t>(i) << 32) + static_cast<std::uint64_t>(r);
        b.add(percolation_event(spec.L, 1.0 - xs[i], static_cast<int>(i), spec.seed, index));
      }
    }
    std::vector<Series> s = b.finish();
    return s.empty() ? Series{} : std::move(s.front());
  };
  Series s = build();
  const double grid_lo = spec.x.empty() ? 0.0 : *std::min_element(spec.x.begin(), spec.x.end());
  const double grid_hi = spec.x.empty() ? 0.0 : *std::max_element(spec.x.begin(), spec.x.end());
  for (int round = 1; round <= spec.rounds; ++round) {
    TwinRound r;
    r.round = round;
    const SeriesAnalysis a = analyse(s, p);
    r.x_c = a.eta_c_M2M1.value;
    r.x_c_error = a.eta_c_M2M1.boot_sd;
    const TransitionEstimate est[1] = {{r.x_c, r.x_c_error}};
    r.window = refine_window(est, spec.half_width, spec.spacing, grid_lo, grid_hi, xs, spec.max_points);
    for (int k : r.window.added) {
      r.added.push_back(lattice_value(k, spec.spacing));
      xs.push_back(r.added.back());
      ns.push_back(spec.n_refine);
    }
    out.rounds.push_back(r);
    if (r.added.empty()) break;
    s = build();
  }
  out.series = std::move(s);
  out.analysis = analyse(out.series, p);
  out.tau = tau_pooled(out.series, out.analysis.eta_c, spec.spacing, p);
  return out;
}

std::vector<CollapseCurve> twin_curves(const std::vector<TwinResult>& twins, double t_max) {
  std::vector<CollapseCurve> out;
  for (const TwinResult& t : twins) {
    CollapseCurve c;
    c.L = t.L;
    const double xc = t.analysis.eta_c;
    for (const PointSummary& q : t.analysis.points) {
      if (std::isfinite(t_max) && !(std::fabs(q.eta - xc) <= t_max * std::fabs(xc))) continue;
      c.eta.push_back(q.eta);
      c.y.push_back(q.M2M1.value);
      c.se.push_back(q.M2M1.se);
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace fragsim::analysis
