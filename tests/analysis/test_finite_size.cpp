// The finite-size analysis (src/analysis/finite_size.hpp): the Houdayer-Hartmann collapse
// quality by hand, the collapse recovering the exponents it was given (and refusing where it
// cannot), the eta_c extrapolation and power laws on exact data, tau from pooled grid points,
// and beta and gamma with eta_c moved.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "analysis/finite_size.hpp"

namespace fragsim::analysis {
namespace {

// Two curves at L = 1 (no scaling), eta_c = 0: curve 0 = (0, 1), (1, 3); curve 1 = (0.5, 2.5),
// (2, 4); every error 1. Point (0.5, 2.5) of curve 1: curve 0 brackets it, the line through
// its two points gives Y = 2 and, with equal weights (K = 2, Kx = 1, Kxx = 1, D = 1),
// dY^2 = Kxx - 2 x Kx + x^2 K = 0.5: the term is 0.5^2 / (1 + 0.5) = 1/6. Point (1, 3) of
// curve 0: curve 1 brackets it, Y = 2.5 + (1 - 0.5) = 3: the term is 0. (0, 1) and (2, 4) lie
// outside the other curve. S = (1/6 + 0) / 2 = 1/12 over n = 2 points.
TEST(Collapse, QualityByHand) {
  std::vector<CollapseCurve> c{{1.0, {0.0, 1.0}, {1.0, 3.0}, {1.0, 1.0}}, {1.0, {0.5, 2.0}, {2.5, 4.0}, {1.0, 1.0}}};
  const CollapseQuality q = collapse_quality(c, 0.0, 0.0, 1.0);
  EXPECT_EQ(q.n, 2u);
  EXPECT_NEAR(q.S, 1.0 / 12.0, 1e-14);
  // A window |x| <= 0.6 keeps (0.5, 2.5) alone.
  const CollapseQuality w = collapse_quality(c, 0.0, 0.0, 1.0, 0.6);
  EXPECT_EQ(w.n, 1u);
  EXPECT_NEAR(w.S, 1.0 / 6.0, 1e-14);
  // Moving eta_c by 1 shifts both curves alike: nothing changes.
  const CollapseQuality s = collapse_quality(c, 1.0, 0.0, 1.0);
  EXPECT_EQ(s.n, 2u);
  EXPECT_NEAR(s.S, 1.0 / 12.0, 1e-14);
}

/// y(eta, L) = L^a f((eta - eta_c) L^b) with f(x) = 0.3 + exp(-x^2), on a grid of eta, each
/// value with a relative error rel and, when noise, a Gaussian deviate of that size.
std::vector<CollapseCurve> scaling_curves(double eta_c, double a, double b, double rel, bool noise) {
  std::mt19937_64 gen(12345);
  std::vector<CollapseCurve> out;
  for (double L : {20.0, 30.0, 40.0}) {
    CollapseCurve c;
    c.L = L;
    for (int i = 0; i <= 24; ++i) {
      const double eta = eta_c - 0.3 + 0.025 * i;
      const double x = (eta - eta_c) * std::pow(L, b);
      const double y = std::pow(L, a) * (0.3 + std::exp(-x * x));
      // Box-Muller from the generator's raw 64-bit output (fixed across standard libraries).
      const double u1 = (static_cast<double>(gen() >> 11) + 0.5) * 0x1p-53;
      const double u2 = (static_cast<double>(gen() >> 11) + 0.5) * 0x1p-53;
      const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
      c.eta.push_back(eta);
      c.y.push_back(noise ? y * (1.0 + rel * z) : y);
      c.se.push_back(rel * y);
    }
    out.push_back(c);
  }
  return out;
}

/// The search box of the tests below: eta_c over [0.2, 0.6] around the true 0.4, the default
/// ranges of gamma/nu and 1/nu.
CollapseSearch box_around_eta_c() {
  CollapseSearch box;
  box.eta_c_lo = 0.2;
  box.eta_c_hi = 0.6;
  return box;
}

TEST(Collapse, TheTrueExponentsCollapseBetterThanWrongOnes) {
  const auto c = scaling_curves(0.4, 1.2, 0.75, 0.02, false);
  const double at_truth = collapse_quality(c, 0.4, 1.2, 0.75).S;
  for (const auto& [e, a, b] : std::vector<std::array<double, 3>>{{0.43, 1.2, 0.75}, {0.4, 1.5, 0.75}, {0.4, 1.2, 1.0}}) {
    EXPECT_GT(collapse_quality(c, e, a, b).S, 10.0 * at_truth) << e << " " << a << " " << b;
  }
}

TEST(Collapse, RecoversTheExponentsOfNoisyScalingData) {
  const auto c = scaling_curves(0.4, 1.2, 0.75, 0.02, true);
  CollapseSearch box = box_around_eta_c();
  const CollapseFit f = fit_collapse(c, box);
  ASSERT_TRUE(f.ok()) << f.reason;
  EXPECT_GT(f.n, 30u);
  // The errors are 2 % of every point: a collapse within them has S of order 1.
  EXPECT_GT(f.S, 0.3);
  EXPECT_LT(f.S, 3.0);
  for (const auto& [v, truth, name] : {std::tuple{f.eta_c, 0.4, "eta_c"}, std::tuple{f.a, 1.2, "a"},
                                       std::tuple{f.b, 0.75, "b"}}) {
    ASSERT_TRUE(std::isfinite(v.se) && v.se > 0.0) << name;
    EXPECT_LT(std::fabs(v.value - truth), 4.0 * v.se + 1e-3) << name << " = " << v.value << " +- " << v.se;
    EXPECT_LT(v.se, 0.1 * std::fabs(truth)) << name << ": the error must resolve the value";
  }
}

TEST(Collapse, RefusesWhatItCannotMeasure) {
  auto c = scaling_curves(0.4, 1.2, 0.75, 0.02, true);
  CollapseSearch box = box_around_eta_c();
  const std::vector<CollapseCurve> one{c[0]};
  EXPECT_NE(fit_collapse(one, box).reason.find("at least 2 sizes"), std::string::npos);
  // A box that leaves the true 1/nu out puts the best collapse on its edge.
  box.b_lo = 0.05;
  box.b_hi = 0.5;
  const CollapseFit edge = fit_collapse(c, box);
  EXPECT_FALSE(edge.ok());
  EXPECT_NE(edge.reason.find("edge"), std::string::npos) << edge.reason;
  box.b_hi = 0.05;
  EXPECT_NE(fit_collapse(c, box).reason.find("empty"), std::string::npos);
}

TEST(Collapse, ASmallerBoxAroundTheMinimumFindsTheSameMinimum) {
  // a and b are correlated: S has a diagonal valley, which a grid refined only around its
  // first best node leaves where the valley runs out of the refined box.
  const auto c = scaling_curves(0.4, 1.2, 0.75, 0.02, true);
  CollapseSearch wide = box_around_eta_c();
  const CollapseFit f = fit_collapse(c, wide);
  ASSERT_TRUE(f.ok()) << f.reason;
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0.45, 1.3}, {0.70, 0.80}, {0.735, 0.77}, {0.72, 0.745}}) {
    CollapseSearch narrow = wide;
    narrow.b_lo = lo;
    narrow.b_hi = hi;
    const CollapseFit g = fit_collapse(c, narrow);
    ASSERT_TRUE(g.ok()) << g.reason;
    // The same minimum: S alike within 1 % of its one-sigma rise (S jumps where a point
    // leaves the overlap, so the grid's last step still shows), the parameters within a
    // fifth of their errors.
    const std::string box = "1/nu in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    EXPECT_LE(f.S, g.S + 0.01 * std::max(1.0, g.S) / static_cast<double>(g.n)) << box;
    for (const auto& [u, v, name] : {std::tuple{f.eta_c, g.eta_c, "eta_c"}, std::tuple{f.a, g.a, "gamma/nu"},
                                     std::tuple{f.b, g.b, "1/nu"}}) {
      EXPECT_LT(std::fabs(u.value - v.value), 0.2 * u.se) << box << ": " << name << " " << v.value << " against " << u.value;
    }
  }
}

TEST(Collapse, AParameterItsBoxDoesNotBoundIsNotMeasured) {
  const auto c = scaling_curves(0.4, 1.2, 0.75, 0.02, true);
  CollapseSearch box = box_around_eta_c();
  const CollapseFit wide = fit_collapse(c, box);
  ASSERT_TRUE(wide.ok()) << wide.reason;
  for (const std::string& u : wide.unbounded) EXPECT_TRUE(u.empty()) << u;
  ASSERT_TRUE(std::isfinite(wide.b.se) && wide.b.se > 0.0);
  // A box whose upper edge in 1/nu lies inside the minimum's one-sigma interval: the minimum
  // stays inside, but the interval does not close on that side. (S of these data jumps just
  // below the minimum, where a point leaves the overlap, so the interval closes on that side.)
  box.b_lo = wide.b.value - 5.0 * wide.b.se;
  box.b_hi = wide.b.value + 0.3 * wide.b.se;
  const CollapseFit f = fit_collapse(c, box);
  ASSERT_TRUE(f.ok()) << f.reason;
  EXPECT_NEAR(f.b.value, wide.b.value, 0.1 * wide.b.se);
  EXPECT_TRUE(std::isnan(f.b.se)) << f.b.value << " +- " << f.b.se;
  EXPECT_NE(f.unbounded[2].find("does not bound 1/nu"), std::string::npos) << f.unbounded[2];
  EXPECT_TRUE(f.unbounded[0].empty()) << f.unbounded[0];
  EXPECT_TRUE(std::isfinite(f.eta_c.se));
}

TEST(FiniteSize, EtaCExtrapolationOfExactData) {
  // eta_c(L) = 0.3 + 2 L^-0.75, errors 0.01.
  const std::vector<double> L{10.0, 20.0, 40.0};
  std::vector<Value> e;
  for (double l : L) e.push_back({0.3 + 2.0 * std::pow(l, -0.75), 0.01});
  const EtaCExtrapolation x = extrapolate_eta_c(L, e, 0.75, kNaN);
  ASSERT_TRUE(x.ok()) << x.reason;
  EXPECT_NEAR(x.eta_inf.value, 0.3, 1e-12);
  EXPECT_NEAR(x.line.slope, 2.0, 1e-10);
  EXPECT_NEAR(x.eta_inf.se, x.line.intercept_se, 1e-15);
  EXPECT_GT(x.eta_inf.se, 0.0);
  // An uncertain 1/nu widens the error.
  const EtaCExtrapolation w = extrapolate_eta_c(L, e, 0.75, 0.2);
  EXPECT_GT(w.eta_inf.se, 1.5 * x.eta_inf.se);
  EXPECT_FALSE(extrapolate_eta_c(std::vector<double>{10.0, 20.0}, std::vector<Value>{e[0], e[1]}, 0.75, kNaN).ok());
  EXPECT_FALSE(extrapolate_eta_c(L, e, kNaN, kNaN).ok());
}

TEST(FiniteSize, PowerLawOfExactData) {
  const std::vector<double> L{20.0, 30.0, 40.0};
  std::vector<Value> y;
  for (double l : L) y.push_back({3.0 * std::pow(l, 1.5), 0.01 * 3.0 * std::pow(l, 1.5)});
  const PowerLaw p = fit_power_law(L, y, 3);
  ASSERT_TRUE(p.ok()) << p.reason;
  EXPECT_NEAR(p.exponent.value, 1.5, 1e-12);
  EXPECT_GT(p.exponent.se, 0.0);
  EXPECT_FALSE(fit_power_law(std::vector<double>{20.0, 30.0}, std::vector<Value>{y[0], y[1]}, 3).ok());
}

/// An event at eta whose 20 000 pieces follow n(m) ~ m^-2.2 on m >= 1 (the quantiles
/// m_k = (1 - u_k)^(-1 / 1.2), u_k = (k + 1/2) / 20 000, of that distribution), plus one
/// large piece per body (left out of the moments).
Event power_law_event(int point, double eta) {
  Event e;
  e.R = 20.0;
  e.point = point;
  e.eta = eta;
  e.unit_mass = 1.0;
  e.fragments.push_back({0, 1e6});
  e.fragments.push_back({1, 1e6});
  constexpr int kN = 20000;
  for (int k = 0; k < kN; ++k) {
    const double u = (k + 0.5) / kN;
    e.fragments.push_back({k % 2, std::pow(1.0 - u, -1.0 / 1.2)});
  }
  double tot = 0.0;
  for (const Piece& p : e.fragments) tot += p.mass;
  e.M_tot = tot;
  return e;
}

TEST(FiniteSize, TauFromThePooledPointsNearEtaC) {
  std::vector<Event> ev;
  const double etas[4] = {0.38, 0.40, 0.42, 0.50};
  for (int i = 0; i < 4; ++i) {
    for (int r = 0; r < 2; ++r) ev.push_back(power_law_event(i, etas[i]));
  }
  const std::vector<Series> s = build_series(ev);
  ASSERT_EQ(s.size(), 1u);
  const AnalysisParams p;
  const PooledTau t = tau_pooled(s[0], 0.40, 0.02, p);
  EXPECT_EQ(t.points, 3u);
  EXPECT_EQ(t.events, 6u);
  EXPECT_EQ(t.F.total, s[0].pooled[0].total * 3);
  ASSERT_TRUE(t.fit.ok());
  EXPECT_NEAR(t.fit.value, 2.2, 0.05);
  EXPECT_EQ(t.scan.size(), p.tau_lo_scan.size() * p.tau_hi_scan.size());
  // Pooling identical points changes F's normalisation only: tau is that of one point.
  const PooledTau one = tau_pooled(s[0], 0.40, 0.0, p);
  EXPECT_EQ(one.points, 1u);
  EXPECT_NEAR(one.fit.value, t.fit.value, 1e-9);
  EXPECT_EQ(tau_pooled(s[0], 0.45, 0.01, p).points, 0u);
}

TEST(FiniteSize, BetaAndGammaWithEtaCMoved) {
  // < M_max / M_tot > = (0.5 - eta)^0.4 below eta_c = 0.5; < M_2 / M_1 > = (eta - 0.5)^-1.3 above.
  std::vector<PointSummary> pts;
  for (int i = 0; i < 40; ++i) {
    PointSummary q;
    q.eta = 0.3 + 0.01 * i + 0.005;
    q.order.value = q.eta < 0.5 ? std::pow(0.5 - q.eta, 0.4) : 0.05;
    q.M2M1.value = q.eta > 0.5 ? std::pow(q.eta - 0.5, -1.3) : 1.0;
    pts.push_back(q);
  }
  const AnalysisParams p;
  const EtaCSensitivity e = eta_c_sensitivity(pts, 0.5, 0.01, p);
  ASSERT_TRUE(e.beta_mid.ok() && e.gamma_mid.ok());
  EXPECT_NEAR(e.beta_mid.value, 0.4, 1e-9);
  EXPECT_NEAR(e.gamma_mid.value, 1.3, 1e-9);
  // A wrong eta_c bends the log-log line: the slopes move, and in opposite directions.
  ASSERT_TRUE(e.beta_lo.ok() && e.beta_hi.ok() && e.gamma_lo.ok() && e.gamma_hi.ok());
  EXPECT_GT(std::fabs(e.beta_lo.value - 0.4), 1e-3);
  EXPECT_GT(std::fabs(e.beta_hi.value - 0.4), 1e-3);
  EXPECT_LT((e.beta_lo.value - 0.4) * (e.beta_hi.value - 0.4), 0.0);
  EXPECT_LT((e.gamma_lo.value - 1.3) * (e.gamma_hi.value - 1.3), 0.0);
}

}  // namespace
}  // namespace fragsim::analysis
