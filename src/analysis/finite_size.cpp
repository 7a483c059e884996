#include "analysis/finite_size.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace fragsim::analysis {

namespace {

bool finite(double v) { return std::isfinite(v); }

/// A curve in scaled coordinates.
struct Scaled {
  std::vector<double> x, y, dy;
};

Scaled scale(const CollapseCurve& c, double eta_c, double a, double b) {
  Scaled s;
  if (!(c.L > 0.0)) return s;
  const double Lb = std::pow(c.L, b), La = std::pow(c.L, -a);
  const std::size_t n = std::min({c.eta.size(), c.y.size(), c.se.size()});
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(c.eta[i]) || !finite(c.y[i]) || !(c.se[i] > 0.0) || !finite(c.se[i])) continue;
    s.x.push_back((c.eta[i] - eta_c) * Lb);
    s.y.push_back(c.y[i] * La);
    s.dy.push_back(c.se[i] * La);
  }
  return s;
}

std::size_t usable_points(const CollapseCurve& c) { return scale(c, 0.0, 0.0, 1.0).x.size(); }

}  // namespace

CollapseQuality collapse_quality(std::span<const CollapseCurve> curves, double eta_c, double a, double b,
                                 double x_window) {
  std::vector<Scaled> sc;
  sc.reserve(curves.size());
  for (const CollapseCurve& c : curves) sc.push_back(scale(c, eta_c, a, b));
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < sc.size(); ++i) {
    for (std::size_t j = 0; j < sc[i].x.size(); ++j) {
      const double x = sc[i].x[j];
      if (!(std::fabs(x) <= x_window)) continue;
      // The weighted line through the bracketing points of every other curve.
      double K = 0.0, Kx = 0.0, Kxx = 0.0, Ky = 0.0, Kxy = 0.0;
      std::size_t used = 0;
      for (std::size_t k = 0; k < sc.size(); ++k) {
        if (k == i) continue;
        const std::vector<double>& xs = sc[k].x;
        // x increases along a curve (eta increases and L^b > 0): the nodes around x.
        if (xs.size() < 2 || x < xs.front() || x > xs.back()) continue;
        const auto it = std::upper_bound(xs.begin(), xs.end(), x);
        const std::size_t hi = it == xs.end() ? xs.size() - 1 : static_cast<std::size_t>(it - xs.begin());
        const std::size_t lo = hi - 1;
        for (std::size_t m : {lo, hi}) {
          const double w = 1.0 / (sc[k].dy[m] * sc[k].dy[m]);
          K += w;
          Kx += w * xs[m];
          Kxx += w * xs[m] * xs[m];
          Ky += w * sc[k].y[m];
          Kxy += w * xs[m] * sc[k].y[m];
        }
        ++used;
      }
      if (used == 0) continue;
      const double D = K * Kxx - Kx * Kx;
      if (!(D > 0.0)) continue;
      const double Y = (Kxx * Ky - Kx * Kxy + x * (K * Kxy - Kx * Ky)) / D;
      const double dY2 = (Kxx - 2.0 * x * Kx + x * x * K) / D;
      const double r = sc[i].y[j] - Y;
      sum += r * r / (sc[i].dy[j] * sc[i].dy[j] + std::max(0.0, dY2));
      ++n;
    }
  }
  CollapseQuality q;
  q.n = n;
  if (n > 0) q.S = sum / static_cast<double>(n);
  return q;
}

CollapseFit fit_collapse(std::span<const CollapseCurve> curves, const CollapseSearch& search) {
  CollapseFit f;
  std::size_t good = 0;
  for (const CollapseCurve& c : curves) good += (c.L > 0.0 && usable_points(c) >= 2) ? 1 : 0;
  if (good < 2) {
    f.reason = "a collapse needs at least 2 sizes with 2 or more points each; " + std::to_string(good) + " given";
    return f;
  }
  const std::array<double, 3> lo0{search.eta_c_lo, search.a_lo, search.b_lo};
  const std::array<double, 3> hi0{search.eta_c_hi, search.a_hi, search.b_hi};
  for (int d = 0; d < 3; ++d) {
    if (!finite(lo0[d]) || !finite(hi0[d]) || !(hi0[d] > lo0[d])) {
      f.reason = "the searched box is empty or not finite";
      return f;
    }
  }
  const int nodes = std::max(3, search.nodes);
  auto S_at = [&](const std::array<double, 3>& q) {
    const CollapseQuality c = collapse_quality(curves, q[0], q[1], q[2], search.x_window);
    return (c.n >= search.min_points && finite(c.S)) ? c : CollapseQuality{std::numeric_limits<double>::infinity(), c.n};
  };
  std::array<double, 3> lo = lo0, hi = hi0, best{};
  CollapseQuality best_q{std::numeric_limits<double>::infinity(), 0};
  // Each level searches a sub-box; while its best node lies on a face of the sub-box that is
  // not a face of the whole box, the sub-box moves (same size) to centre on it and is searched
  // again, so that a level follows a valley that runs out of it (a and b are correlated)
  // instead of stopping at its face. Then the next level searches +-1 step around the best.
  constexpr int kMaxMoves = 50;
  for (int level = 0; level < std::max(1, search.levels); ++level) {
    std::array<double, 3> step{};
    for (int move = 0; move < kMaxMoves; ++move) {
      for (int d = 0; d < 3; ++d) step[d] = (hi[d] - lo[d]) / (nodes - 1);
      std::array<int, 3> at{-1, -1, -1};
      for (int i = 0; i < nodes; ++i) {
        for (int j = 0; j < nodes; ++j) {
          for (int k = 0; k < nodes; ++k) {
            const std::array<double, 3> q{lo[0] + i * step[0], lo[1] + j * step[1], lo[2] + k * step[2]};
            const CollapseQuality c = S_at(q);
            if (c.S < best_q.S) {
              best_q = c;
              best = q;
              at = {i, j, k};
            }
          }
        }
      }
      bool moved = false;
      for (int d = 0; d < 3; ++d) {
        const double tol = 1e-9 * (hi0[d] - lo0[d]);
        const bool low_face = at[d] == 0 && lo[d] > lo0[d] + tol;
        const bool high_face = at[d] == nodes - 1 && hi[d] < hi0[d] - tol;
        if (!low_face && !high_face) continue;
        const double w = hi[d] - lo[d];
        lo[d] = std::max(lo0[d], std::min(best[d] - 0.5 * w, hi0[d] - w));
        hi[d] = std::min(hi0[d], lo[d] + w);
        moved = true;
      }
      if (!moved) break;
    }
    if (!finite(best_q.S)) break;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::max(lo0[d], best[d] - step[d]);
      hi[d] = std::min(hi0[d], best[d] + step[d]);
    }
  }
  if (!finite(best_q.S)) {
    f.reason = "no trial in the searched box puts " + std::to_string(search.min_points) +
               " or more points where another size's curve lies";
    return f;
  }
  f.S = best_q.S;
  f.n = best_q.n;
  f.eta_c.value = best[0];
  f.a.value = best[1];
  f.b.value = best[2];
  static const char* names[3] = {"eta_c", "gamma/nu", "1/nu"};
  for (int d = 0; d < 3; ++d) {
    const double tol = 1e-9 * (hi0[d] - lo0[d]);
    if (best[d] - lo0[d] <= tol || hi0[d] - best[d] <= tol) {
      std::ostringstream m;
      m << "the best collapse lies on the edge of the searched box (" << names[d] << " = " << best[d] << ", box ["
        << lo0[d] << ", " << hi0[d] << "])";
      f.reason = m.str();
    }
  }
  // Errors: one parameter at a time over a fine line through the minimum.
  const double limit = f.S + std::max(1.0, f.S) / static_cast<double>(f.n);
  Value* out[3] = {&f.eta_c, &f.a, &f.b};
  constexpr int kLine = 801;
  for (int d = 0; d < 3; ++d) {
    const double h = (hi0[d] - lo0[d]) / (kLine - 1);
    auto S_of = [&](double v) {
      std::array<double, 3> q = best;
      q[d] = v;
      return S_at(q).S;
    };
    // Walk out from the minimum to the first value above the limit, each side; the crossing
    // by linear interpolation between the last two values.
    double edge[2] = {kNaN, kNaN};
    for (int side = 0; side < 2; ++side) {
      const double dir = side == 0 ? -1.0 : 1.0;
      double prev_v = best[d], prev_S = f.S;
      for (int s = 1; s < kLine; ++s) {
        const double v = best[d] + dir * s * h;
        if (v < lo0[d] - 1e-12 * h || v > hi0[d] + 1e-12 * h) break;
        const double Sv = S_of(v);
        if (Sv > limit) {
          const double w = finite(Sv) ? (limit - prev_S) / (Sv - prev_S) : 0.0;
          edge[side] = prev_v + w * (v - prev_v);
          break;
        }
        prev_v = v;
        prev_S = Sv;
      }
    }
    if (finite(edge[0]) && finite(edge[1])) {
      out[d]->se = 0.5 * (edge[1] - edge[0]);
    } else {
      std::ostringstream m;
      m << "the collapse does not bound " << names[d] << ": S stays below S_min + max(1, S_min) / n = " << limit
        << " from " << names[d] << " = " << best[d] << " out to the searched box's edge at "
        << (finite(edge[0]) ? hi0[d] : lo0[d]) << ", the others held";
      f.unbounded[d] = m.str();
    }
  }
  return f;
}

EtaCExtrapolation extrapolate_eta_c(std::span<const double> L, std::span<const Value> eta_c, double b, double b_se) {
  EtaCExtrapolation e;
  auto line_at = [&](double bb) {
    std::vector<double> x, y, s;
    for (std::size_t i = 0; i < std::min(L.size(), eta_c.size()); ++i) {
      if (!(L[i] > 0.0) || !finite(eta_c[i].value) || !(eta_c[i].se > 0.0)) continue;
      x.push_back(std::pow(L[i], -bb));
      y.push_back(eta_c[i].value);
      s.push_back(eta_c[i].se);
    }
    return fit_line(x, y, s);
  };
  if (!finite(b) || !(b > 0.0)) {
    e.reason = "1/nu is not measured";
    return e;
  }
  e.line = line_at(b);
  if (e.line.n < 3) {
    e.reason = "the extrapolation needs eta_c with an error at 3 or more sizes; " + std::to_string(e.line.n) + " have one";
    return e;
  }
  e.eta_inf.value = e.line.intercept;
  double var = e.line.intercept_se * e.line.intercept_se;
  if (finite(b_se) && b_se > 0.0) {
    double shift = 0.0;
    for (double bb : {b - b_se, b + b_se}) {
      if (!(bb > 0.0)) continue;
      const LineFit l = line_at(bb);
      if (l.ok()) shift = std::max(shift, std::fabs(l.intercept - e.line.intercept));
    }
    var += shift * shift;
  }
  e.eta_inf.se = std::sqrt(var);
  return e;
}

PowerLaw fit_power_law(std::span<const double> L, std::span<const Value> y, std::size_t min_points) {
  PowerLaw p;
  std::vector<double> lx, ly, s;
  for (std::size_t i = 0; i < std::min(L.size(), y.size()); ++i) {
    if (!(L[i] > 0.0) || !(y[i].value > 0.0) || !(y[i].se > 0.0)) continue;
    lx.push_back(std::log(L[i]));
    ly.push_back(std::log(y[i].value));
    s.push_back(y[i].se / y[i].value);
  }
  if (lx.size() < std::max<std::size_t>(2, min_points)) {
    p.reason = "a power law needs " + std::to_string(std::max<std::size_t>(2, min_points)) +
               " or more sizes with a value and an error; " + std::to_string(lx.size()) + " have them";
    return p;
  }
  p.line = fit_line(lx, ly, s);
  p.exponent = {p.line.slope, p.line.slope_se};
  return p;
}

PooledTau tau_pooled(const Series& s, double eta_c, double half_width, const AnalysisParams& p) {
  PooledTau t;
  t.eta_c = eta_c;
  t.half_width = half_width;
  if (!finite(eta_c) || !(half_width >= 0.0)) return t;
  PooledMasses pooled;
  std::vector<double> m32;
  const double tol = 1e-9 * std::max(1.0, std::fabs(eta_c));
  for (std::size_t i = 0; i < s.points.size() && i < s.pooled.size(); ++i) {
    if (!(std::fabs(s.points[i].eta - eta_c) <= half_width + tol)) continue;
    ++t.points;
    t.events += s.points[i].events.size();
    pooled.counts.insert(pooled.counts.end(), s.pooled[i].counts.begin(), s.pooled[i].counts.end());
    pooled.total += s.pooled[i].total;
    for (const EventStats& e : s.points[i].events) m32.push_back(e.M[2] > 0.0 ? e.M[3] / e.M[2] : kNaN);
  }
  if (t.events == 0) {
    std::ostringstream m;
    m << "no event lies within " << half_width << " of eta_c = " << eta_c << " (no grid point with events there)";
    t.reason = m.str();
    return t;
  }
  std::sort(pooled.counts.begin(), pooled.counts.end());
  std::vector<std::pair<double, std::uint64_t>> merged;
  for (const auto& c : pooled.counts) {
    if (!merged.empty() && merged.back().first == c.first) merged.back().second += c.second;
    else merged.push_back(c);
  }
  pooled.counts = std::move(merged);
  t.F = log_histogram(pooled, p.bins_per_decade, s.mass_quantum);
  t.cutoff_mass = mean_se(m32).value;
  t.fit = fit_tau(t.F, p.tau_lo_units * s.unit_mass, p.tau_hi_cutoff * t.cutoff_mass, p);
  for (double lo : p.tau_lo_scan) {
    for (double hi : p.tau_hi_scan) t.scan.push_back({lo, hi, fit_tau(t.F, lo * s.unit_mass, hi * t.cutoff_mass, p)});
  }
  return t;
}

EtaCSensitivity eta_c_sensitivity(std::span<const PointSummary> points, double eta_c, double shift,
                                  const AnalysisParams& p) {
  EtaCSensitivity e;
  e.shift = shift;
  e.beta_mid = fit_beta(points, eta_c, p);
  e.gamma_mid = fit_gamma(points, eta_c, p);
  if (finite(shift)) {
    e.beta_lo = fit_beta(points, eta_c - shift, p);
    e.beta_hi = fit_beta(points, eta_c + shift, p);
    e.gamma_lo = fit_gamma(points, eta_c - shift, p);
    e.gamma_hi = fit_gamma(points, eta_c + shift, p);
  }
  return e;
}

}  // namespace fragsim::analysis
