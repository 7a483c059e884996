// Statistical analysis of a study (STUDY.md sections 2, 3 and 4); see stats.hpp.
#include "analysis/stats.hpp"

#include <algorithm>
#include <cmath>

#include "base/random.hpp"

namespace fragsim::analysis {

namespace {

bool finite(double v) { return std::isfinite(v); }

/// Sorts (mass, count) pairs by mass and merges equal masses.
void compact(std::vector<std::pair<double, std::uint64_t>>& v) {
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (out > 0 && v[out - 1].first == v[i].first) {
      v[out - 1].second += v[i].second;
    } else {
      v[out++] = v[i];
    }
  }
  v.resize(out);
}

/// Index of the largest piece of each body id (the first of equal largest masses).
std::vector<std::pair<int, std::size_t>> largest_of_each_body(std::span<const Piece> pieces) {
  std::vector<std::pair<int, std::size_t>> best;  // (body, index); few bodies: linear search
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    auto it = std::find_if(best.begin(), best.end(), [&](const auto& b) { return b.first == pieces[i].body; });
    if (it == best.end()) {
      best.emplace_back(pieces[i].body, i);
    } else if (pieces[i].mass > pieces[it->second].mass) {
      it->second = i;
    }
  }
  return best;
}

}  // namespace

// ---------------------------------------------------------------------------------
// Per-event quantities

Moments single_event_moments(std::span<const Piece> pieces, Exclusion rule) {
  Moments out;
  std::vector<char> skip(pieces.size(), 0);
  if (rule == Exclusion::largest_of_each_body) {
    for (const auto& [body, i] : largest_of_each_body(pieces)) {
      skip[i] = 1;
      ++out.excluded;
    }
  }
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (skip[i]) continue;
    const double m = pieces[i].mass;
    double mk = 1.0;
    for (std::size_t k = 0; k < out.M.size(); ++k) {
      out.M[k] += mk;
      mk *= m;
    }
  }
  return out;
}

EventStats event_stats(const Event& e) {
  EventStats s;
  s.eta = e.eta;
  s.eps_R = (finite(e.E_0) && e.E_0 > 0.0 && finite(e.E_R)) ? e.E_R / e.E_0 : kNaN;
  for (const auto& [body, i] : largest_of_each_body(e.fragments)) s.M_max += e.fragments[i].mass;
  s.M_tot = e.M_tot;
  s.order = e.M_tot > 0.0 ? s.M_max / e.M_tot : kNaN;
  const Moments m = single_event_moments(e.fragments, Exclusion::largest_of_each_body);
  s.M = m.M;
  if (e.fragments.size() > m.excluded && m.M[1] > 0.0) s.M2M1 = m.M[2] / m.M[1];
  s.n_pieces = e.fragments.size();
  for (const Piece& p : e.fragments) {
    if (!(s.m_min <= p.mass)) s.m_min = p.mass;  // also replaces the initial NaN
  }
  s.unit_mass = e.unit_mass;
  return s;
}

// ---------------------------------------------------------------------------------
// Averages

Mean mean_se(std::span<const double> v) {
  Mean m;
  double sum = 0.0;
  for (double x : v) {
    if (!finite(x)) continue;
    sum += x;
    ++m.n;
  }
  if (m.n == 0) return m;
  m.value = sum / static_cast<double>(m.n);
  if (m.n < 2) return m;
  double ss = 0.0;
  for (double x : v) {
    if (finite(x)) ss += (x - m.value) * (x - m.value);
  }
  const double n = static_cast<double>(m.n);
  m.se = std::sqrt(ss / (n - 1.0) / n);
  return m;
}

PointSummary summarise(const GridPoint& g) {
  PointSummary s;
  s.index = g.index;
  s.eta = g.eta;
  s.n_events = g.events.size();
  std::vector<double> v(g.events.size());
  auto column = [&](auto get) {
    for (std::size_t j = 0; j < g.events.size(); ++j) v[j] = get(g.events[j]);
    return mean_se(v);
  };
  s.eps_R = column([](const EventStats& e) { return e.eps_R; });
  s.order = column([](const EventStats& e) { return e.order; });
  s.M2M1 = column([](const EventStats& e) { return e.M2M1 ? *e.M2M1 : kNaN; });
  for (std::size_t k = 0; k < s.M.size(); ++k) s.M[k] = column([k](const EventStats& e) { return e.M[k]; });
  return s;
}

void SeriesBuilder::add(const Event& e) {
  auto it = std::find_if(acc_.begin(), acc_.end(), [&](const Acc& a) { return a.R == e.R && a.point == e.point; });
  if (it == acc_.end()) {
    acc_.push_back(Acc{e.R, e.point, {}, {}, 0, 0});
    it = acc_.end() - 1;
  }
  it->events.push_back(event_stats(e));
  for (const Piece& p : e.fragments) it->masses.emplace_back(p.mass, 1);
  it->total += e.fragments.size();
  // Keep the pooled list compact: merge whenever it has doubled since the last merge.
  if (it->masses.size() > 2 * it->merged + 4096) {
    compact(it->masses);
    it->merged = it->masses.size();
  }
}

std::vector<Series> SeriesBuilder::finish() const {
  std::vector<double> Rs;
  for (const Acc& a : acc_) Rs.push_back(a.R);
  std::sort(Rs.begin(), Rs.end());
  Rs.erase(std::unique(Rs.begin(), Rs.end()), Rs.end());
  std::vector<Series> out;
  for (double R : Rs) {
    Series s;
    s.R = R;
    s.mass_quantum = quantum_;
    std::vector<std::pair<GridPoint, PooledMasses>> pts;
    std::vector<double> units;
    for (const Acc& a : acc_) {
      if (a.R != R) continue;
      for (const EventStats& e : a.events) units.push_back(e.unit_mass);
      GridPoint g;
      g.index = a.point;
      g.events = a.events;
      std::vector<double> etas;
      for (const EventStats& e : a.events) etas.push_back(e.eta);
      g.eta = mean_se(etas).value;
      PooledMasses pm;
      pm.counts = a.masses;
      compact(pm.counts);
      pm.total = a.total;
      pts.emplace_back(std::move(g), std::move(pm));
    }
    std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
      return a.first.eta < b.first.eta || (a.first.eta == b.first.eta && a.first.index < b.first.index);
    });
    for (auto& [g, pm] : pts) {
      s.points.push_back(std::move(g));
      s.pooled.push_back(std::move(pm));
    }
    s.unit_mass = mean_se(units).value;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Series> build_series(std::span<const Event> events, double mass_quantum) {
  SeriesBuilder b(mass_quantum);
  for (const Event& e : events) b.add(e);
  return b.finish();
}

// ---------------------------------------------------------------------------------
// F(m)

LogHistogram log_histogram(const PooledMasses& masses, double bins_per_decade, double mass_quantum) {
  LogHistogram h;
  for (const auto& [m, c] : masses.counts) {
    if (!(m > 0.0) || !finite(m)) continue;
    if (!(h.m_min <= m)) h.m_min = m;
    if (!(h.m_max >= m)) h.m_max = m;
    h.total += c;
  }
  if (h.total == 0 || !(bins_per_decade > 0.0)) return h;
  const double m0 = h.m_min;
  auto edge = [&](std::size_t i) { return m0 * std::pow(10.0, static_cast<double>(i) / bins_per_decade); };
  std::size_t nb = static_cast<std::size_t>(std::floor(bins_per_decade * std::log10(h.m_max / m0))) + 1;
  while (nb > 1 && edge(nb - 1) > h.m_max) --nb;
  while (edge(nb) <= h.m_max) ++nb;
  for (std::size_t i = 0; i < nb; ++i) {
    h.lo.push_back(i == 0 ? m0 : edge(i));
    h.hi.push_back(edge(i + 1));
  }
  h.count.assign(nb, 0);
  for (const auto& [m, c] : masses.counts) {
    if (!(m > 0.0) || !finite(m)) continue;
    auto k = static_cast<std::ptrdiff_t>(std::floor(bins_per_decade * std::log10(m / m0)));
    k = std::clamp<std::ptrdiff_t>(k, 0, static_cast<std::ptrdiff_t>(nb) - 1);
    while (k > 0 && m < h.lo[k]) --k;
    while (k + 1 < static_cast<std::ptrdiff_t>(nb) && m >= h.hi[k]) ++k;
    h.count[k] += c;
  }
  const double total = static_cast<double>(h.total);
  for (std::size_t i = 0; i < nb; ++i) {
    double c = std::sqrt(h.lo[i] * h.hi[i]);
    double w = h.hi[i] - h.lo[i];
    if (mass_quantum > 0.0) {
      // The multiples n q with lo <= n q < hi, n = a .. b - 1; each stands for the
      // interval [(n - 1/2) q, (n + 1/2) q), so the bin is [(a - 1/2) q, (b - 1/2) q).
      auto first_at_or_above = [&](double x) {
        double n = std::ceil(x / mass_quantum);
        while ((n - 1.0) * mass_quantum >= x) n -= 1.0;
        while (n * mass_quantum < x) n += 1.0;
        return n;
      };
      const double a = first_at_or_above(h.lo[i]), b = first_at_or_above(h.hi[i]);
      w = (b - a) * mass_quantum;
      if (b - a == 1.0) {
        c = a * mass_quantum;
      } else if (b - a > 1.0) {
        c = std::sqrt((a - 0.5) * (b - 0.5)) * mass_quantum;
      }
    }
    h.centre.push_back(c);
    h.width.push_back(w);
    h.F.push_back(w > 0.0 ? static_cast<double>(h.count[i]) / w / total : kNaN);
  }
  return h;
}

LogHistogram log_histogram(std::span<const double> masses, double bins_per_decade, double mass_quantum) {
  PooledMasses pm;
  for (double m : masses) pm.counts.emplace_back(m, 1);
  pm.total = masses.size();
  compact(pm.counts);
  return log_histogram(pm, bins_per_decade, mass_quantum);
}

// ---------------------------------------------------------------------------------
// Fits

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  LineFit f;
  const std::size_t n = std::min(x.size(), y.size());
  double sx = 0.0, sy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(x[i]) || !finite(y[i])) continue;
    sx += x[i];
    sy += y[i];
    ++f.n;
    if (!(f.x_lo <= x[i])) f.x_lo = x[i];
    if (!(f.x_hi >= x[i])) f.x_hi = x[i];
  }
  if (f.n < 2) return f;
  const double nn = static_cast<double>(f.n);
  const double xm = sx / nn, ym = sy / nn;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(x[i]) || !finite(y[i])) continue;
    sxx += (x[i] - xm) * (x[i] - xm);
    sxy += (x[i] - xm) * (y[i] - ym);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = ym - f.slope * xm;
  double rss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(x[i]) || !finite(y[i])) continue;
    const double r = y[i] - f.intercept - f.slope * x[i];
    rss += r * r;
  }
  f.chi2 = rss;
  if (f.n > 2) {
    const double s2 = rss / (nn - 2.0);
    f.slope_se = std::sqrt(s2 / sxx);
    f.intercept_se = std::sqrt(s2 * (1.0 / nn + xm * xm / sxx));
  }
  return f;
}

LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> sigma_y) {
  LineFit f;
  const std::size_t n = std::min({x.size(), y.size(), sigma_y.size()});
  auto use = [&](std::size_t i) { return finite(x[i]) && finite(y[i]) && finite(sigma_y[i]) && sigma_y[i] > 0.0; };
  double S = 0.0, Sx = 0.0, Sy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(i)) continue;
    const double w = 1.0 / (sigma_y[i] * sigma_y[i]);
    S += w;
    Sx += w * x[i];
    Sy += w * y[i];
    ++f.n;
    if (!(f.x_lo <= x[i])) f.x_lo = x[i];
    if (!(f.x_hi >= x[i])) f.x_hi = x[i];
  }
  if (f.n < 2) return f;
  const double xm = Sx / S, ym = Sy / S;
  double Sxx = 0.0, Sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(i)) continue;
    const double w = 1.0 / (sigma_y[i] * sigma_y[i]);
    Sxx += w * (x[i] - xm) * (x[i] - xm);
    Sxy += w * (x[i] - xm) * (y[i] - ym);
  }
  if (!(Sxx > 0.0)) return f;
  f.slope = Sxy / Sxx;
  f.intercept = ym - f.slope * xm;
  f.slope_se = std::sqrt(1.0 / Sxx);
  f.intercept_se = std::sqrt(1.0 / S + xm * xm / Sxx);
  double chi2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use(i)) continue;
    const double r = (y[i] - f.intercept - f.slope * x[i]) / sigma_y[i];
    chi2 += r * r;
  }
  f.chi2 = chi2;
  return f;
}

ParabolaMax parabola_max(std::span<const double> x, std::span<const double> y, int half_window) {
  ParabolaMax p;
  const std::size_t n = std::min(x.size(), y.size());
  bool found = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(x[i]) || !finite(y[i])) continue;
    if (!found || y[i] > y[p.i_max]) p.i_max = i;
    found = true;
  }
  if (!found) return p;
  const std::size_t h = static_cast<std::size_t>(std::max(half_window, 1));
  p.lo = p.i_max >= h ? p.i_max - h : 0;
  p.hi = std::min(n - 1, p.i_max + h);
  p.x_max = x[p.i_max];
  p.y_max = y[p.i_max];
  // y = a + b u + c u^2 with u = (x - x_i) / scale, by least squares (normal equations).
  double xl = x[p.i_max], xh = x[p.i_max];
  std::size_t m = 0;
  for (std::size_t i = p.lo; i <= p.hi; ++i) {
    if (!finite(x[i]) || !finite(y[i])) continue;
    xl = std::min(xl, x[i]);
    xh = std::max(xh, x[i]);
    ++m;
  }
  if (m < 3 || !(xh > xl)) return p;
  const double x0 = x[p.i_max], scale = 0.5 * (xh - xl);
  double A[3][4] = {};
  for (std::size_t i = p.lo; i <= p.hi; ++i) {
    if (!finite(x[i]) || !finite(y[i])) continue;
    const double u = (x[i] - x0) / scale;
    const double b[3] = {1.0, u, u * u};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) A[r][c] += b[r] * b[c];
      A[r][3] += b[r] * y[i];
    }
  }
  // Gaussian elimination with partial pivoting.
  for (int c = 0; c < 3; ++c) {
    int piv = c;
    for (int r = c + 1; r < 3; ++r) {
      if (std::fabs(A[r][c]) > std::fabs(A[piv][c])) piv = r;
    }
    if (!(std::fabs(A[piv][c]) > 0.0)) return p;
    if (piv != c) {
      for (int k = 0; k < 4; ++k) std::swap(A[c][k], A[piv][k]);
    }
    for (int r = c + 1; r < 3; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < 4; ++k) A[r][k] -= f * A[c][k];
    }
  }
  double coef[3];
  for (int r = 2; r >= 0; --r) {
    double s = A[r][3];
    for (int k = r + 1; k < 3; ++k) s -= A[r][k] * coef[k];
    coef[r] = s / A[r][r];
  }
  const double a = coef[0], b = coef[1], c = coef[2];
  if (!(c < 0.0)) return p;
  const double u = -b / (2.0 * c);
  const double xv = x0 + u * scale;
  if (!(xv >= xl && xv <= xh)) return p;
  p.x_max = xv;
  p.y_max = a + b * u + c * u * u;
  p.vertex_inside = true;
  return p;
}

// ---------------------------------------------------------------------------------
// Bootstrap

BootstrapResult bootstrap(std::span<const GridPoint> points,
                          const std::function<std::vector<double>(std::span<const GridPoint>)>& stat,
                          std::size_t replicates, std::uint64_t seed) {
  BootstrapResult out;
  out.replicates = replicates;
  std::vector<GridPoint> res(points.begin(), points.end());
  std::vector<std::vector<double>> values;
  for (std::size_t r = 0; r < replicates; ++r) {
    // Stream id 200 = bootstrap resampling (not in base/random.hpp's enum; reserved here).
    Rng rng(seed, static_cast<Stream>(200), r);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::size_t n = points[i].events.size();
      for (std::size_t j = 0; j < n; ++j) {
        const auto k = std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
        res[i].events[j] = points[i].events[k];
      }
    }
    values.push_back(stat(res));
  }
  const std::size_t nc = values.empty() ? 0 : values.front().size();
  out.mean.assign(nc, kNaN);
  out.sd.assign(nc, kNaN);
  out.valid.assign(nc, 0);
  std::vector<double> col(values.size());
  for (std::size_t c = 0; c < nc; ++c) {
    for (std::size_t r = 0; r < values.size(); ++r) col[r] = c < values[r].size() ? values[r][c] : kNaN;
    const Mean m = mean_se(col);
    out.mean[c] = m.value;
    out.valid[c] = m.n;
    out.sd[c] = m.n >= 2 ? m.se * std::sqrt(static_cast<double>(m.n)) : kNaN;
  }
  return out;
}

// ---------------------------------------------------------------------------------
// The transition point and the exponents

ParabolaMax critical_point(std::span<const PointSummary> s, CriticalFrom from, int half_window) {
  std::vector<double> x, y;
  for (const PointSummary& p : s) {
    x.push_back(p.eta);
    y.push_back(from == CriticalFrom::eps_R ? p.eps_R.value : p.M2M1.value);
  }
  return parabola_max(x, y, half_window);
}

namespace {

/// A fit that needs `min_points` points (at least 2), before its points are gathered.
ExponentFit new_fit(std::size_t min_points) {
  ExponentFit f;
  f.min_points = std::max<std::size_t>(min_points, 2);
  return f;
}

ExponentFit finish_fit(ExponentFit f, double sign) {
  if (f.x.size() >= f.min_points) {
    f.line = fit_line(f.x, f.y);
    if (f.line.ok()) {
      f.value = sign * f.line.slope;
      f.se = f.line.slope_se;
    }
  } else {
    f.line.n = f.x.size();
  }
  return f;
}

}  // namespace

ExponentFit fit_beta(std::span<const PointSummary> s, double eta_c, const AnalysisParams& p) {
  ExponentFit f = new_fit(p.min_exponent_points);
  f.window_lo = p.beta_t_min;
  f.window_hi = p.beta_t_max;
  if (!finite(eta_c) || eta_c == 0.0) return f;
  for (const PointSummary& q : s) {
    const double d = eta_c - q.eta;
    const double t = d / std::fabs(eta_c);
    if (!(d > 0.0) || t < p.beta_t_min || t > p.beta_t_max || !(q.order.value > 0.0)) continue;
    f.x.push_back(std::log(d));
    f.y.push_back(std::log(q.order.value));
  }
  return finish_fit(std::move(f), 1.0);
}

ExponentFit fit_gamma(std::span<const PointSummary> s, double eta_c, const AnalysisParams& p) {
  ExponentFit f = new_fit(p.min_exponent_points);
  f.window_lo = p.gamma_t_min;
  f.window_hi = p.gamma_t_max;
  if (!finite(eta_c) || eta_c == 0.0) return f;
  for (const PointSummary& q : s) {
    const double d = q.eta - eta_c;
    const double t = d / std::fabs(eta_c);
    if (!(d > 0.0) || t < p.gamma_t_min || t > p.gamma_t_max || !(q.M2M1.value > 0.0)) continue;
    f.x.push_back(std::log(d));
    f.y.push_back(std::log(q.M2M1.value));
  }
  return finish_fit(std::move(f), -1.0);
}

ExponentFit fit_tau(const LogHistogram& F, double m_lo, double m_hi, const AnalysisParams& p) {
  ExponentFit f = new_fit(p.min_fit_points);
  f.window_lo = m_lo;
  f.window_hi = m_hi;
  if (!(m_lo > 0.0) || !(m_hi > m_lo)) return f;
  for (std::size_t i = 0; i < F.centre.size(); ++i) {
    if (F.centre[i] < f.window_lo || F.centre[i] > f.window_hi || F.count[i] == 0 || !(F.F[i] > 0.0)) continue;
    f.x.push_back(std::log(F.centre[i]));
    f.y.push_back(std::log(F.F[i]));
  }
  return finish_fit(std::move(f), -1.0);
}

ExponentFit fit_moment_scatter(std::span<const GridPoint> points, int k, double threshold, const AnalysisParams& p) {
  ExponentFit f = new_fit(p.min_fit_points);
  f.window_lo = threshold;
  if (k < 0 || k > 5) return f;
  for (const GridPoint& g : points) {
    for (const EventStats& e : g.events) {
      if (!e.M2M1 || !(*e.M2M1 >= threshold) || !(e.M[k] > 0.0) || !(e.M[1] > 0.0)) continue;
      f.x.push_back(std::log(*e.M2M1));
      f.y.push_back(std::log(e.M[k] / e.M[1]));
      if (!(f.window_hi >= *e.M2M1)) f.window_hi = *e.M2M1;
    }
  }
  return finish_fit(std::move(f), 1.0);
}

namespace {

std::vector<PointSummary> summarise_all(std::span<const GridPoint> points) {
  std::vector<PointSummary> s;
  s.reserve(points.size());
  for (const GridPoint& g : points) s.push_back(summarise(g));
  return s;
}

/// eta_c from the chosen maximum (p.critical_from), falling back to the <M_2/M_1> peak
/// when the <eps_R> parabola failed; `source` says which one was used.
double choose_critical(const AnalysisParams& p, const ParabolaMax& eps, const ParabolaMax& size, CriticalFrom& source) {
  source = p.critical_from;
  if (source == CriticalFrom::eps_R && !eps.ok()) source = CriticalFrom::M2M1;
  return source == CriticalFrom::eps_R ? eps.x_max : size.x_max;
}

/// tau from F at the grid point nearest eta_c, and its scan over the window's edges.
void fit_tau_near_critical(const Series& s, const AnalysisParams& p, SeriesAnalysis& a) {
  if (s.points.empty() || !finite(a.eta_c)) return;
  for (std::size_t i = 1; i < s.points.size(); ++i) {
    if (std::fabs(s.points[i].eta - a.eta_c) < std::fabs(s.points[a.tau_point].eta - a.eta_c)) a.tau_point = i;
  }
  if (a.tau_point < s.pooled.size()) a.F_c = log_histogram(s.pooled[a.tau_point], p.bins_per_decade, s.mass_quantum);
  std::vector<double> m32;
  for (const EventStats& e : s.points[a.tau_point].events) m32.push_back(e.M[2] > 0.0 ? e.M[3] / e.M[2] : kNaN);
  a.tau_cutoff_mass = mean_se(m32).value;
  a.tau = fit_tau(a.F_c, p.tau_lo_units * s.unit_mass, p.tau_hi_cutoff * a.tau_cutoff_mass, p);
  for (double lo : p.tau_lo_scan) {
    for (double hi : p.tau_hi_scan) {
      a.tau_scan.push_back({lo, hi, fit_tau(a.F_c, lo * s.unit_mass, hi * a.tau_cutoff_mass, p)});
    }
  }
}

/// Moment scatter: the events whose M_2 / M_1 is a fraction of the largest one; the
/// slopes at the chosen threshold, their scan over it, and tau's predictions.
void fit_moment_scatters(const Series& s, const AnalysisParams& p, SeriesAnalysis& a) {
  for (const GridPoint& g : s.points) {
    for (const EventStats& e : g.events) {
      if (e.M2M1 && !(a.max_M2M1 >= *e.M2M1)) a.max_M2M1 = *e.M2M1;
    }
  }
  const double threshold = p.scatter_fraction * a.max_M2M1;
  a.scatter_threshold = threshold;
  for (double fr : p.scatter_scan) {
    const double th = fr * a.max_M2M1;
    a.scatter_scan.push_back({fr, th, fit_moment_scatter(s.points, 3, th, p), fit_moment_scatter(s.points, 5, th, p)});
  }
  auto scatter = [&](int k) {
    MomentScatter m;
    m.k = k;
    m.fit = fit_moment_scatter(s.points, k, threshold, p);
    const double tau = a.tau.value;
    m.prediction = (1.0 + k - tau) / (3.0 - tau);
    m.prediction_se = std::fabs(k - 2.0) / ((3.0 - tau) * (3.0 - tau)) * a.tau.se;
    return m;
  };
  a.scatter3 = scatter(3);
  a.scatter5 = scatter(5);
}

/// Bootstrap over events: both eta_c, beta and gamma (with eta_c re-located in every
/// replicate) and the scatter slopes. tau is not resampled (the pooled masses are
/// not kept per event); its error is the fit's.
void bootstrap_errors(const Series& s, const AnalysisParams& p, SeriesAnalysis& a) {
  const double threshold = a.scatter_threshold;
  auto stat = [&](std::span<const GridPoint> pts) {
    const std::vector<PointSummary> sm = summarise_all(pts);
    const ParabolaMax e = critical_point(sm, CriticalFrom::eps_R, p.parabola_half_window);
    const ParabolaMax z = critical_point(sm, CriticalFrom::M2M1, p.parabola_half_window);
    CriticalFrom src;
    const double ec = choose_critical(p, e, z, src);
    return std::vector<double>{e.x_max,
                               z.x_max,
                               fit_beta(sm, ec, p).value,
                               fit_gamma(sm, ec, p).value,
                               fit_moment_scatter(pts, 3, threshold, p).value,
                               fit_moment_scatter(pts, 5, threshold, p).value};
  };
  const BootstrapResult b = bootstrap(s.points, stat, p.bootstrap_replicates, p.bootstrap_seed);
  auto set = [&](double& mean, double& sd, std::size_t c) {
    mean = b.mean[c];
    sd = b.sd[c];
  };
  set(a.eta_c_eps.boot_mean, a.eta_c_eps.boot_sd, 0);
  set(a.eta_c_M2M1.boot_mean, a.eta_c_M2M1.boot_sd, 1);
  set(a.beta.boot_mean, a.beta.boot_sd, 2);
  set(a.gamma.boot_mean, a.gamma.boot_sd, 3);
  set(a.scatter3.fit.boot_mean, a.scatter3.fit.boot_sd, 4);
  set(a.scatter5.fit.boot_mean, a.scatter5.fit.boot_sd, 5);
}

}  // namespace

SeriesAnalysis analyse(const Series& s, const AnalysisParams& p) {
  SeriesAnalysis a;
  a.R = s.R;
  a.points = summarise_all(s.points);
  // eta_c from both maxima, and the one the fits use.
  a.eta_c_eps.fit = critical_point(a.points, CriticalFrom::eps_R, p.parabola_half_window);
  a.eta_c_eps.value = a.eta_c_eps.fit.x_max;
  a.eta_c_M2M1.fit = critical_point(a.points, CriticalFrom::M2M1, p.parabola_half_window);
  a.eta_c_M2M1.value = a.eta_c_M2M1.fit.x_max;
  a.eta_c = choose_critical(p, a.eta_c_eps.fit, a.eta_c_M2M1.fit, a.eta_c_source);
  a.beta = fit_beta(a.points, a.eta_c, p);
  a.gamma = fit_gamma(a.points, a.eta_c, p);
  fit_tau_near_critical(s, p, a);
  fit_moment_scatters(s, p, a);
  if (p.bootstrap_replicates > 0) bootstrap_errors(s, p, a);
  return a;
}

}  // namespace fragsim::analysis
