// Analysis library: per-event quantities, averages, F(m), fits, bootstrap and the
// exponent fits on synthetic data whose answers are known (STUDY.md sections 2 to 4).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "study/event_adapter.hpp"
#include "analysis/stats.hpp"
#include "base/random.hpp"

namespace fragsim::analysis {
namespace {

Event make_event(std::vector<Piece> pieces, double M_tot, double eta = 0.0) {
  Event e;
  e.eta = eta;
  e.M_tot = M_tot;
  e.fragments = std::move(pieces);
  return e;
}

// ---------------------------------------------------------------------------------
// Per-event quantities

TEST(AnalysisEvent, MomentsExcludeTheLargestOfEachBodyAndOnlyThose) {
  // Body 0: 2, 5, 1 (largest 5); body 1: 3, 4, 3 (largest 4); not in mass order.
  const Event e = make_event({{0, 2.0}, {1, 3.0}, {0, 5.0}, {1, 4.0}, {0, 1.0}, {1, 3.0}}, 18.0);
  const EventStats s = event_stats(e);
  // Left: 2, 1, 3, 3.
  EXPECT_DOUBLE_EQ(s.M[0], 4.0);
  EXPECT_DOUBLE_EQ(s.M[1], 9.0);
  EXPECT_DOUBLE_EQ(s.M[2], 4.0 + 1.0 + 9.0 + 9.0);
  EXPECT_DOUBLE_EQ(s.M[3], 8.0 + 1.0 + 27.0 + 27.0);
  EXPECT_DOUBLE_EQ(s.M[4], 16.0 + 1.0 + 81.0 + 81.0);
  EXPECT_DOUBLE_EQ(s.M[5], 32.0 + 1.0 + 243.0 + 243.0);
  EXPECT_DOUBLE_EQ(s.M_max, 9.0);   // 5 + 4
  EXPECT_DOUBLE_EQ(s.order, 0.5);   // 9 / 18
  ASSERT_TRUE(s.M2M1.has_value());
  EXPECT_DOUBLE_EQ(*s.M2M1, 23.0 / 9.0);
  EXPECT_EQ(s.n_pieces, 6u);
  EXPECT_DOUBLE_EQ(s.m_min, 1.0);

  const Moments none = single_event_moments(e.fragments, Exclusion::none);
  EXPECT_EQ(none.excluded, 0u);
  EXPECT_DOUBLE_EQ(none.M[0], 6.0);
  EXPECT_DOUBLE_EQ(none.M[1], 18.0);
}

TEST(AnalysisEvent, EqualLargestPiecesExcludeOnlyOne) {
  const Event e = make_event({{1, 4.0}, {1, 4.0}, {1, 1.0}, {0, 7.0}}, 16.0);
  const Moments m = single_event_moments(e.fragments);
  EXPECT_EQ(m.excluded, 2u);
  EXPECT_DOUBLE_EQ(m.M[0], 2.0);    // one 4 and the 1 of body 1
  EXPECT_DOUBLE_EQ(m.M[1], 5.0);
  EXPECT_DOUBLE_EQ(event_stats(e).M_max, 11.0);
}

TEST(AnalysisEvent, MeanSizeUndefinedWhenOnlyTheTwoLargestExist) {
  const EventStats s = event_stats(make_event({{0, 6.0}, {1, 4.0}}, 10.0));
  EXPECT_FALSE(s.M2M1.has_value());
  EXPECT_DOUBLE_EQ(s.M[0], 0.0);
  EXPECT_DOUBLE_EQ(s.order, 1.0);
  // One body (percolation): only its largest piece is left out.
  const EventStats p = event_stats(make_event({{0, 6.0}, {0, 4.0}}, 10.0));
  ASSERT_TRUE(p.M2M1.has_value());
  EXPECT_DOUBLE_EQ(*p.M2M1, 4.0);
  EXPECT_DOUBLE_EQ(p.order, 0.6);
  EXPECT_FALSE(event_stats(make_event({{0, 10.0}}, 10.0)).M2M1.has_value());
}

TEST(AnalysisEvent, ReleasedFraction) {
  Event e = make_event({{0, 1.0}, {1, 1.0}}, 2.0);
  e.E_0 = 8.0;
  e.E_R = 2.0;
  EXPECT_DOUBLE_EQ(event_stats(e).eps_R, 0.25);
  e.E_0 = kNaN;
  EXPECT_TRUE(std::isnan(event_stats(e).eps_R));
  e.E_0 = 0.0;
  EXPECT_TRUE(std::isnan(event_stats(e).eps_R));
}

// ---------------------------------------------------------------------------------
// Averages and series

TEST(AnalysisMean, MeanAndStandardErrorSkipNaN) {
  const std::vector<double> v = {1.0, 2.0, kNaN, 3.0, 4.0};
  const Mean m = mean_se(v);
  EXPECT_EQ(m.n, 4u);
  EXPECT_DOUBLE_EQ(m.value, 2.5);
  // Sample variance (1.5^2 + 0.5^2 + 0.5^2 + 1.5^2) / 3 = 5 / 3; se = sqrt(5 / 3 / 4).
  EXPECT_NEAR(m.se, std::sqrt(5.0 / 12.0), 1e-15);
  const std::vector<double> one = {7.0};
  EXPECT_DOUBLE_EQ(mean_se(one).value, 7.0);
  EXPECT_TRUE(std::isnan(mean_se(one).se));
  EXPECT_TRUE(std::isnan(mean_se(std::vector<double>{}).value));
}

TEST(AnalysisSeries, GroupsByRadiusAndPointSortsByEtaAndPools) {
  std::vector<Event> ev;
  auto add = [&](double R, int point, double eta, std::vector<Piece> f) {
    Event e = make_event(std::move(f), 10.0, eta);
    e.R = R;
    e.point = point;
    ev.push_back(std::move(e));
  };
  add(20.0, 1, 0.30, {{0, 5.0}, {1, 3.0}, {0, 1.0}, {1, 1.0}});
  add(20.0, 0, 0.11, {{0, 6.0}, {1, 4.0}});
  add(10.0, 0, 0.50, {{0, 6.0}, {1, 4.0}});
  add(20.0, 1, 0.32, {{0, 5.0}, {1, 2.0}, {0, 2.0}, {1, 1.0}});
  const std::vector<Series> s = build_series(ev);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].R, 10.0);
  ASSERT_EQ(s[1].points.size(), 2u);
  EXPECT_EQ(s[1].points[0].index, 0);
  EXPECT_DOUBLE_EQ(s[1].points[0].eta, 0.11);
  EXPECT_EQ(s[1].points[1].index, 1);
  EXPECT_DOUBLE_EQ(s[1].points[1].eta, 0.31);  // mean of the events' eta
  ASSERT_EQ(s[1].points[1].events.size(), 2u);
  const PooledMasses& pm = s[1].pooled[1];
  EXPECT_EQ(pm.total, 8u);
  const std::vector<std::pair<double, std::uint64_t>> want = {{1.0, 3}, {2.0, 2}, {3.0, 1}, {5.0, 2}};
  EXPECT_EQ(pm.counts, want);

  const PointSummary sm = summarise(s[1].points[1]);
  EXPECT_EQ(sm.n_events, 2u);
  EXPECT_DOUBLE_EQ(sm.order.value, 0.75);                    // (8 + 7) / 2 / 10
  EXPECT_DOUBLE_EQ(sm.M2M1.value, 0.5 * (1.0 + 5.0 / 3.0));  // 2 / 2 and (4 + 1) / (2 + 1)
  EXPECT_EQ(sm.M2M1.n, 2u);
  EXPECT_EQ(summarise(s[1].points[0]).M2M1.n, 0u);      // only the two largest there
}

TEST(AnalysisAdapter, RecordsToEvents) {
  EventRecord r;
  r.key.R = 15.0;
  r.key.eta_index = 3;
  r.eta_nominal = 0.25;
  r.N_c_breakable = 100;
  r.M_A = 1.5;
  r.M_B = 2.5;
  r.M_tot = 4.0;
  r.v0 = 3.0;  // = eta sqrt(2 N_c E_s / (M_A + M_B)) = eta sqrt(2 * 100 * 2 / 4) = 10 eta with E_s = 2
  r.E_0 = 5.0;
  r.E_R = 1.0;
  r.fragments = {{0, 2.0, 3, 0, 0}, {1, 1.5, 2, 0, 0}, {1, 0.5, 1, 0, 0}};
  const std::vector<EventRecord> recs = {r};
  const std::vector<Event> a = events_from_records(recs);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_DOUBLE_EQ(a[0].eta, 0.25);
  EXPECT_DOUBLE_EQ(a[0].R, 15.0);
  EXPECT_EQ(a[0].point, 3);
  EXPECT_DOUBLE_EQ(a[0].E_0, 5.0);
  EXPECT_DOUBLE_EQ(a[0].M_tot, 4.0);
  ASSERT_EQ(a[0].fragments.size(), 3u);
  EXPECT_EQ(a[0].fragments[2].body, 1);
  EXPECT_DOUBLE_EQ(a[0].fragments[2].mass, 0.5);
  EXPECT_NEAR(events_from_records(recs, 2.0)[0].eta, 0.3, 1e-15);
}

// ---------------------------------------------------------------------------------
// F(m)

TEST(AnalysisHistogram, IntegratesToOneWithFixedBinsPerDecade) {
  Rng rng(7, Stream::test_velocities, 0);
  std::vector<double> m;
  for (int i = 0; i < 5000; ++i) m.push_back(0.37 * std::exp(9.0 * rng.uniform()));
  const LogHistogram h = log_histogram(m, 5.0);
  ASSERT_FALSE(h.F.empty());
  EXPECT_EQ(h.total, 5000u);
  double sum = 0.0;
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < h.F.size(); ++i) {
    sum += h.F[i] * h.width[i];
    n += h.count[i];
    EXPECT_NEAR(std::log10(h.hi[i] / h.lo[i]), 0.2, 1e-12);  // 5 bins per decade
  }
  EXPECT_EQ(n, 5000u);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.lo.front(), h.m_min);
  EXPECT_LE(h.lo.back(), h.m_max);
  EXPECT_GT(h.hi.back(), h.m_max);
}

TEST(AnalysisHistogram, QuantisedMassesUseTheMultiplesInEachBin) {
  // Integer sizes 1..999 once each: F * width sums to 1 with the effective widths,
  // and every bin's F is exactly 1 / total (one per integer). (The last bin ends at
  // 10^3 > 999, so it holds no integer beyond the data.)
  std::vector<double> m;
  for (int s = 1; s <= 999; ++s) m.push_back(s);
  const LogHistogram h = log_histogram(m, 10.0, 1.0);
  double sum = 0.0;
  for (std::size_t i = 0; i < h.F.size(); ++i) {
    if (h.width[i] == 0.0) {
      EXPECT_EQ(h.count[i], 0u);  // e.g. [1.26, 1.58) holds no integer
      continue;
    }
    sum += h.F[i] * h.width[i];
    EXPECT_NEAR(h.F[i], 1.0 / 999.0, 1e-15);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.centre[0], 1.0);  // a bin holding only 1
}

TEST(AnalysisHistogram, PowerLawGivesTauBack) {
  // Inverse-transform sampling of p(m) ~ m^-tau, m >= 1: m = (1 - u)^(-1 / (tau - 1)).
  // 2000 events of 100 fragments each (body alternating), pooled as in a series; one
  // lattice element weighs 1 and each body 1e5.
  const double tau = 2.2;
  SeriesBuilder b;
  for (int j = 0; j < 2000; ++j) {
    Rng rng(11, Stream::test_velocities, static_cast<std::uint64_t>(j));
    Event e;
    e.eta = 0.3;
    e.M_tot = 2e5;
    e.unit_mass = 1.0;
    for (int i = 0; i < 100; ++i) e.fragments.push_back({i % 2, std::pow(1.0 - rng.uniform(), -1.0 / (tau - 1.0))});
    b.add(e);
  }
  const std::vector<Series> s = b.finish();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].unit_mass, 1.0);
  const AnalysisParams p;
  const LogHistogram h = log_histogram(s[0].pooled[0], p.bins_per_decade);
  EXPECT_EQ(h.total, 200000u);
  const ExponentFit f = fit_tau(h, 4.0, 1e4, p);
  ASSERT_TRUE(f.ok());
  EXPECT_GE(f.n(), 10u);
  EXPECT_LT(f.se, 0.05);
  EXPECT_NEAR(f.value, tau, 3.0 * f.se) << "tau = " << f.value << " +- " << f.se;
  EXPECT_DOUBLE_EQ(f.window_lo, 4.0);
  EXPECT_DOUBLE_EQ(f.window_hi, 1e4);
}

TEST(AnalysisTau, WindowStartsAboveTheSinglePolygonPeak) {
  // A distribution with a lattice cut-off: many single polygons of masses spread over
  // 0.3 .. 1.7 (mean 1, as in the Voronoi lattice), and pieces of n >= 2 polygons with
  // p(n) ~ n^-tau up to the body mass of 3000. The old window, anchored on the smallest
  // mass, starts inside the peak and measures it; the window from the distribution
  // (4 polygon masses to 0.1 <M_3 / M_2>) finds tau.
  const double tau = 2.0;
  SeriesBuilder b;
  for (int j = 0; j < 200; ++j) {
    Rng rng(12, Stream::test_velocities, static_cast<std::uint64_t>(j));
    Event e;
    e.eta = 0.5;
    e.M_tot = 6000.0;
    e.unit_mass = 1.0;
    e.fragments.push_back({0, 1500.0});
    e.fragments.push_back({1, 1500.0});
    for (int i = 0; i < 3000; ++i) e.fragments.push_back({i % 2, 0.3 + 1.4 * rng.uniform()});
    for (int i = 0; i < 300; ++i) {
      double n = 0.0;
      do {  // a Pareto n >= 2, kept below the body mass
        n = 2.0 * std::pow(1.0 - rng.uniform(), -1.0 / (tau - 1.0));
      } while (n > 1400.0);
      e.fragments.push_back({i % 2, std::floor(n)});
    }
    b.add(e);
  }
  const std::vector<Series> s = b.finish();
  const SeriesAnalysis a = analyse(s[0], AnalysisParams{});
  ASSERT_TRUE(a.tau.ok());
  EXPECT_DOUBLE_EQ(a.tau.window_lo, 4.0);
  EXPECT_DOUBLE_EQ(a.tau.window_hi, 0.1 * a.tau_cutoff_mass);
  EXPECT_GT(a.tau.n(), 4u);
  EXPECT_NEAR(a.tau.value, tau, std::max(3.0 * a.tau.se, 0.1)) << a.tau.value << " +- " << a.tau.se;
  // The old rule, for the record: a window anchored on the smallest mass is far off.
  const double D = std::log10(a.F_c.m_max / a.F_c.m_min);
  const ExponentFit old = fit_tau(a.F_c, a.F_c.m_min * std::pow(10.0, 0.15 * D), a.F_c.m_min * std::pow(10.0, 0.5 * D),
                                  AnalysisParams{});
  ASSERT_TRUE(old.ok());
  EXPECT_GT(std::fabs(old.value - tau), 0.15) << "old window tau = " << old.value;
  // The table of tau against its window holds every pair of edges.
  AnalysisParams p;
  EXPECT_EQ(a.tau_scan.size(), p.tau_lo_scan.size() * p.tau_hi_scan.size());
  for (const TauWindow& w : a.tau_scan) {
    EXPECT_DOUBLE_EQ(w.fit.window_lo, w.lo_units * 1.0);
    EXPECT_DOUBLE_EQ(w.fit.window_hi, w.hi_cutoff * a.tau_cutoff_mass);
  }
}

// ---------------------------------------------------------------------------------
// Fits

TEST(AnalysisFit, OrdinaryLeastSquaresGoldenValues) {
  // x = 0..4, y = 1, 2.9, 5.1, 7, 8.9: x_mean = 2, y_mean = 4.98, Sxx = 10,
  // Sxy = 7.96 + 2.08 + 0 + 2.02 + 7.84 = 19.9 -> slope 1.99, intercept 4.98 - 3.98 = 1.
  // Residuals 0, -0.09, 0.12, 0.03, -0.06: RSS = 0.027, s^2 = RSS / 3 = 0.009,
  // se(slope) = sqrt(0.009 / 10) = 0.03, se(intercept) = sqrt(0.009 (1/5 + 4/10)).
  const std::vector<double> x = {0, 1, 2, 3, 4}, y = {1.0, 2.9, 5.1, 7.0, 8.9};
  const LineFit f = fit_line(x, y);
  EXPECT_EQ(f.n, 5u);
  EXPECT_NEAR(f.slope, 1.99, 1e-13);
  EXPECT_NEAR(f.intercept, 1.0, 1e-13);
  EXPECT_NEAR(f.chi2, 0.027, 1e-13);
  EXPECT_NEAR(f.slope_se, 0.03, 1e-13);
  EXPECT_NEAR(f.intercept_se, std::sqrt(0.0054), 1e-13);
  EXPECT_DOUBLE_EQ(f.x_lo, 0.0);
  EXPECT_DOUBLE_EQ(f.x_hi, 4.0);
  // Equal errors 0.1: same line, se(slope) = 0.1 / sqrt(Sxx), chi2 = RSS / 0.01.
  const std::vector<double> s(5, 0.1);
  const LineFit w = fit_line(x, y, s);
  EXPECT_NEAR(w.slope, 1.99, 1e-13);
  EXPECT_NEAR(w.slope_se, 0.1 / std::sqrt(10.0), 1e-13);
  EXPECT_NEAR(w.chi2, 2.7, 1e-11);
  // Two points: a line, but no standard error.
  const LineFit two = fit_line(std::vector<double>{0, 1}, std::vector<double>{1, 3});
  EXPECT_DOUBLE_EQ(two.slope, 2.0);
  EXPECT_TRUE(std::isnan(two.slope_se));
}

TEST(AnalysisFit, WeightedLeastSquaresGoldenValues) {
  // x = 0, 1, 2; y = 0, 1, 4; sigma = 1, 1, 2 -> weights 1, 1, 1/4, S = 9/4.
  // Weighted means x = 2/3, y = 8/9; Sxx = 4/9 + 1/9 + (1/4)(16/9) = 1;
  // Sxy = (2/3)(8/9) + (1/3)(1/9) + (1/4)(4/3)(28/9) = 45/27 = 5/3 -> slope 5/3, se 1;
  // intercept = 8/9 - (5/3)(2/3) = -2/9, se = sqrt(1/S + x^2 / Sxx) = sqrt(8/9).
  const std::vector<double> x = {0, 1, 2}, y = {0, 1, 4}, s = {1, 1, 2};
  const LineFit f = fit_line(x, y, s);
  EXPECT_NEAR(f.slope, 5.0 / 3.0, 1e-14);
  EXPECT_NEAR(f.slope_se, 1.0, 1e-14);
  EXPECT_NEAR(f.intercept, -2.0 / 9.0, 1e-14);
  EXPECT_NEAR(f.intercept_se, std::sqrt(8.0 / 9.0), 1e-14);
}

TEST(AnalysisParabola, ExactParabolaGivesItsMaximum) {
  // Non-uniform grid; y = 3 - 2 (x - 0.37)^2; 5 points around the largest (x = 0.4).
  const std::vector<double> x = {0.1, 0.2, 0.28, 0.33, 0.4, 0.45, 0.6, 0.8};
  std::vector<double> y;
  for (double v : x) y.push_back(3.0 - 2.0 * (v - 0.37) * (v - 0.37));
  const ParabolaMax p = parabola_max(x, y);
  EXPECT_TRUE(p.vertex_inside);
  EXPECT_EQ(p.i_max, 4u);
  EXPECT_EQ(p.lo, 2u);
  EXPECT_EQ(p.hi, 6u);
  EXPECT_NEAR(p.x_max, 0.37, 1e-12);
  EXPECT_NEAR(p.y_max, 3.0, 1e-12);
  // Three points only (half window 1).
  EXPECT_NEAR(parabola_max(x, y, 1).x_max, 0.37, 1e-12);
}

TEST(AnalysisParabola, WindowIsClippedAtTheEnds) {
  // Largest value at the first point; the window is [0, 2] and the vertex 0.05 inside it.
  const std::vector<double> x = {0.0, 0.1, 0.2, 0.3, 0.4};
  std::vector<double> y;
  for (double v : x) y.push_back(-(v - 0.05) * (v - 0.05));
  const ParabolaMax p = parabola_max(x, y);
  EXPECT_EQ(p.lo, 0u);
  EXPECT_EQ(p.hi, 2u);
  EXPECT_NEAR(p.x_max, 0.05, 1e-12);
  // Rising to the end: no vertex inside, the last point is the answer.
  const std::vector<double> up = {1.0, 2.0, 3.5, 5.5, 8.0};
  const ParabolaMax q = parabola_max(x, up);
  EXPECT_FALSE(q.vertex_inside);
  EXPECT_DOUBLE_EQ(q.x_max, 0.4);
}

TEST(AnalysisParabola, NoisyParabolaWithinTolerance) {
  // y = 1 - 10 (x - 0.37)^2 on a grid of step 0.05 plus uniform noise of half-width
  // 0.005 (sd 0.0029): over the 5-point window y changes by 0.1; the vertex error is
  // about sd / (2 * 10 * 0.1) ~ 0.002. Every realisation within 0.015, the mean within 0.002.
  std::vector<double> x;
  for (int i = 0; i < 15; ++i) x.push_back(0.05 * i);
  double sum = 0.0;
  for (std::uint64_t r = 0; r < 200; ++r) {
    Rng rng(3, Stream::test_velocities, r);
    std::vector<double> y;
    for (double v : x) y.push_back(1.0 - 10.0 * (v - 0.37) * (v - 0.37) + rng.uniform(-0.005, 0.005));
    const ParabolaMax p = parabola_max(x, y);
    EXPECT_NEAR(p.x_max, 0.37, 0.015);
    sum += p.x_max;
  }
  EXPECT_NEAR(sum / 200.0, 0.37, 0.002);
}

// ---------------------------------------------------------------------------------
// Bootstrap

std::vector<GridPoint> random_points(std::uint64_t seed) {
  std::vector<GridPoint> pts(3);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].eta = 0.1 * static_cast<double>(i);
    Rng rng(seed, Stream::test_velocities, i);
    for (int j = 0; j < 400; ++j) {
      EventStats e;
      e.eps_R = rng.uniform();
      pts[i].events.push_back(e);
    }
  }
  return pts;
}

TEST(AnalysisBootstrap, ReproducibleWithTheSameSeed) {
  const std::vector<GridPoint> pts = random_points(5);
  auto stat = [](std::span<const GridPoint> p) {
    return std::vector<double>{summarise(p[0]).eps_R.value, summarise(p[2]).eps_R.value};
  };
  const BootstrapResult a = bootstrap(pts, stat, 300, 42);
  const BootstrapResult b = bootstrap(pts, stat, 300, 42);
  const BootstrapResult c = bootstrap(pts, stat, 300, 43);
  ASSERT_EQ(a.mean.size(), 2u);
  EXPECT_EQ(a.valid[0], 300u);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.sd, b.sd);
  EXPECT_NE(a.mean[0], c.mean[0]);
  // The bootstrap sd of a mean is its standard error (within the 300-replicate noise, ~4 %).
  const Mean m = summarise(pts[0]).eps_R;
  EXPECT_NEAR(a.sd[0], m.se, 0.2 * m.se);
  EXPECT_NEAR(a.mean[0], m.value, 3.0 * m.se / std::sqrt(300.0) + 1e-3);
}

// ---------------------------------------------------------------------------------
// The exponent fits on synthetic series whose answers are known

TEST(AnalysisMomentScatter, SlopesOfEventsWithEqualPieces) {
  // An event whose pieces (besides the largest of each body) all have mass s gives
  // M_k / M_1 = s^(k - 1) and M_2 / M_1 = s: slopes k - 1.
  std::vector<Event> ev;
  for (int j = 0; j < 30; ++j) {
    const double s = 1.0 + j;
    Event e = make_event({{0, 1000.0}, {1, 1000.0}}, 3000.0, 0.5);
    for (int i = 0; i < 5; ++i) e.fragments.push_back({i % 2, s});
    ev.push_back(std::move(e));
  }
  const std::vector<Series> s = build_series(ev);
  const AnalysisParams p;
  const ExponentFit f3 = fit_moment_scatter(s[0].points, 3, 4.0, p);
  const ExponentFit f5 = fit_moment_scatter(s[0].points, 5, 4.0, p);
  EXPECT_EQ(f3.n(), 27u);  // s = 4 .. 30
  EXPECT_NEAR(f3.value, 2.0, 1e-12);
  EXPECT_NEAR(f5.value, 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(f3.window_lo, 4.0);
  EXPECT_DOUBLE_EQ(f3.window_hi, 30.0);
}

TEST(AnalysisMomentScatter, ThresholdIsAFractionOfTheLargestMeanSize) {
  // Near-critical events (equal pieces of mass s = 10 .. 100: slopes k - 1 exactly) and
  // damaged ones (M_2 / M_1 of 3.7 .. 6.9, a mix of single polygons and one piece of a few:
  // off the line). The threshold scatter_fraction * max M_2 / M_1 = 10 keeps only the
  // first; the old one, 4 smallest masses, let the damaged events bend the slopes.
  std::vector<Event> ev;
  for (int j = 0; j < 10; ++j) {
    const double s = 10.0 * (1 + j);
    Event e = make_event({{0, 1000.0}, {1, 1000.0}}, 3000.0, 0.5);
    for (int i = 0; i < 5; ++i) e.fragments.push_back({i % 2, s});
    ev.push_back(std::move(e));
  }
  for (int j = 0; j < 20; ++j) {
    Event e = make_event({{0, 1000.0}, {1, 1000.0}}, 3000.0, 0.4);
    for (int i = 0; i < 5; ++i) e.fragments.push_back({i % 2, 1.0});
    e.fragments.push_back({0, 6.0 + 0.2 * j});  // M_2 / M_1 from 3.7 to 6.9
    ev.push_back(std::move(e));
  }
  const std::vector<Series> s = build_series(ev);
  const AnalysisParams p;
  const SeriesAnalysis a = analyse(s[0], p);
  EXPECT_DOUBLE_EQ(a.max_M2M1, 100.0);
  EXPECT_DOUBLE_EQ(a.scatter_threshold, p.scatter_fraction * 100.0);
  EXPECT_EQ(a.scatter3.fit.n(), 10u);
  EXPECT_NEAR(a.scatter3.fit.value, 2.0, 1e-12);
  EXPECT_NEAR(a.scatter5.fit.value, 4.0, 1e-12);
  const ExponentFit old3 = fit_moment_scatter(s[0].points, 3, 4.0 * 1.0, p);
  EXPECT_GT(old3.n(), 10u);
  EXPECT_GT(std::fabs(old3.value - 2.0), 0.05) << old3.value;
  // The slopes against the threshold: one row per fraction, fewer events as it rises.
  ASSERT_EQ(a.scatter_scan.size(), p.scatter_scan.size());
  for (std::size_t k = 1; k < a.scatter_scan.size(); ++k) {
    EXPECT_DOUBLE_EQ(a.scatter_scan[k].threshold, p.scatter_scan[k] * 100.0);
    EXPECT_LE(a.scatter_scan[k].fit3.n(), a.scatter_scan[k - 1].fit3.n());
  }
}

TEST(AnalysisPipeline, RecoversKnownTransitionAndExponents) {
  // A synthetic series: <eps_R> is a parabola near its maximum at eta_c = 0.4;
  // M_max / M_tot = 0.8 (t)^0.3 below eta_c and M_2 / M_1 = 2 t^-1.7 above, with
  // t = |eta - eta_c| / eta_c, exactly, in every event. All pieces other than the two
  // largest have the same mass, so M_2 / M_1 is that mass. The analysis must find
  // eta_c, beta = 0.3 and gamma = 1.7 to rounding, with the default windows.
  const double eta_c = 0.4, beta = 0.3, gamma = 1.7;
  std::vector<double> etas;
  for (double t : {-0.6, -0.45, -0.3, -0.2, -0.12, -0.06, -0.02, 0.0, 0.03, 0.07, 0.15, 0.25, 0.35, 0.6, 1.0})
    etas.push_back(eta_c * (1.0 + t));
  std::vector<Event> ev;
  for (std::size_t i = 0; i < etas.size(); ++i) {
    const double eta = etas[i], t = std::fabs(eta - eta_c) / eta_c;
    for (int j = 0; j < 4; ++j) {
      Event e;
      e.point = static_cast<int>(i);
      e.eta = eta;
      e.E_0 = 1.0;
      // <E_R / E_0> = 0.5 - 10 d^2 for |d| <= 0.05 (d = eta - eta_c; the five points
      // around the maximum), falling linearly outside; the events of a point differ by
      // offsets of mean zero.
      const double d = std::fabs(eta - eta_c);
      e.E_R = (d <= 0.05 ? 0.5 - 10.0 * d * d : 0.475 - 0.1 * (d - 0.05)) + 0.001 * (j - 1.5);
      const double M_tot = 1e5;  // the two largest pieces (>= 2500) outweigh the others (<= 770)
      const double order = eta < eta_c ? 0.8 * std::pow(t, beta) : 0.05;
      const double size = eta > eta_c ? 2.0 * std::pow(t, -gamma) : 1.0;
      e.M_tot = M_tot;
      e.fragments = {{0, 0.5 * order * M_tot}, {1, 0.5 * order * M_tot}, {0, size}, {1, size}, {0, size}};
      ev.push_back(std::move(e));
    }
  }
  const std::vector<Series> s = build_series(ev);
  ASSERT_EQ(s.size(), 1u);
  const SeriesAnalysis a = analyse(s[0]);
  EXPECT_EQ(a.eta_c_source, CriticalFrom::eps_R);
  EXPECT_NEAR(a.eta_c, eta_c, 1e-12);
  EXPECT_TRUE(a.eta_c_eps.fit.vertex_inside);
  // Bootstrap: resampled offsets (sd of a point's mean 0.0006) move the vertex by about
  // 0.0006 / (2 * 10 * 0.028) ~ 0.001; the replicates are centred on eta_c.
  EXPECT_GT(a.eta_c_eps.boot_sd, 0.0);
  EXPECT_LT(a.eta_c_eps.boot_sd, 0.01);
  EXPECT_NEAR(a.eta_c_eps.boot_mean, eta_c, 3.0 * a.eta_c_eps.boot_sd);
  // Window t in [0.04, 0.40] below eta_c: t = 0.06, 0.12, 0.2, 0.3.
  EXPECT_EQ(a.beta.n(), 4u);
  EXPECT_DOUBLE_EQ(a.beta.window_lo, 0.04);
  EXPECT_DOUBLE_EQ(a.beta.window_hi, 0.40);
  EXPECT_NEAR(a.beta.value, beta, 1e-9);
  EXPECT_NEAR(a.beta.se, 0.0, 1e-9);
  // Above: t = 0.07, 0.15, 0.25, 0.35.
  EXPECT_EQ(a.gamma.n(), 4u);
  EXPECT_NEAR(a.gamma.value, gamma, 1e-9);
  // The M_2 / M_1 maximum is the grid point nearest eta_c above it (t = 0.03); a
  // parabola through a cusp: reported, near eta_c.
  EXPECT_NEAR(a.eta_c_M2M1.value, eta_c, 0.05);
  // F is taken at the grid point nearest eta_c (eta = eta_c itself).
  EXPECT_DOUBLE_EQ(a.points[a.tau_point].eta, eta_c);
  EXPECT_EQ(a.F_c.total, 20u);
  // The gap-scaling prediction uses the fitted tau (NaN here: too few bins for a fit).
  EXPECT_FALSE(a.tau.ok());
  EXPECT_TRUE(std::isnan(a.scatter3.prediction));
}

TEST(AnalysisPipeline, FitsNeedTheirMinimumNumberOfPoints) {
  AnalysisParams p;
  // beta below eta_c = 0.4 and gamma above it, each through 3 grid points in its window
  // (t in [0.04, 0.4]): fewer than the 4 an exponent needs.
  std::vector<PointSummary> s(6);
  for (int i = 0; i < 3; ++i) {
    s[i].eta = 0.26 + 0.04 * i;
    s[i].order.value = 0.5 + 0.1 * i;
    s[3 + i].eta = 0.46 + 0.04 * i;
    s[3 + i].M2M1.value = 30.0 - 5.0 * i;
  }
  for (const ExponentFit& f : {fit_beta(s, 0.4, p), fit_gamma(s, 0.4, p)}) {
    EXPECT_EQ(f.n(), 3u);
    EXPECT_EQ(f.min_points, 4u);
    EXPECT_FALSE(f.ok());
  }
  p.min_exponent_points = 3;
  EXPECT_TRUE(fit_beta(s, 0.4, p).ok());
  EXPECT_TRUE(fit_gamma(s, 0.4, p).ok());
  // The other fits keep min_fit_points: a line fit of 2 points is not made, of 3 it is.
  std::vector<GridPoint> g(1);
  for (double m2m1 : {10.0, 20.0}) {
    EventStats e;
    e.M2M1 = m2m1;
    e.M = {1.0, 1.0, m2m1, m2m1 * m2m1, 1.0, 1.0};
    g[0].events.push_back(e);
  }
  EXPECT_FALSE(fit_moment_scatter(g, 2, 1.0, p).ok());
  EXPECT_EQ(fit_moment_scatter(g, 2, 1.0, p).min_points, 3u);
  g[0].events.push_back(g[0].events[0]);
  g[0].events.back().M2M1 = 40.0;
  g[0].events.back().M[2] = 40.0;
  EXPECT_TRUE(fit_moment_scatter(g, 2, 1.0, p).ok());
}

}  // namespace
}  // namespace fragsim::analysis
