// Bond percolation on finite square lattices: the analysis code's acceptance test
// (STUDY.md section 7). The analysis runs with its default windows, unchanged; only the
// lattice sizes and the grid of p are chosen here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "analysis/percolation.hpp"
#include "analysis/scaling.hpp"
#include "fragsim/analysis/percolation.hpp"

namespace fragsim::analysis {
namespace {

// ---------------------------------------------------------------------------------
// The lattice itself

TEST(BondPercolation, LimitingCasesAndSiteCount) {
  const auto none = bond_percolation_clusters(16, 0.0, 1, 0);
  EXPECT_EQ(none.size(), 256u);
  EXPECT_EQ(none.front(), 1u);
  const auto all = bond_percolation_clusters(16, 1.0, 1, 0);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all.front(), 256u);
  const auto half = bond_percolation_clusters(64, 0.5, 1, 0);
  EXPECT_EQ(std::accumulate(half.begin(), half.end(), 0u), 64u * 64u);
  EXPECT_TRUE(std::is_sorted(half.rbegin(), half.rend()));  // largest first
}

TEST(BondPercolation, DeterministicPerSeedAndIndex) {
  EXPECT_EQ(bond_percolation_clusters(64, 0.5, 9, 3), bond_percolation_clusters(64, 0.5, 9, 3));
  EXPECT_NE(bond_percolation_clusters(64, 0.5, 9, 3), bond_percolation_clusters(64, 0.5, 9, 4));
  EXPECT_NE(bond_percolation_clusters(64, 0.5, 9, 3), bond_percolation_clusters(64, 0.5, 10, 3));
}

TEST(BondPercolation, NumberOfClustersAtSmallP) {
  // Clusters = sites - bonds + independent cycles; a cycle needs the 4 bonds of a
  // plaquette at least ((L-1)^2 p^4 = 0.025 expected at L = 64, p = 0.05): so the mean
  // number of clusters is L^2 - 2 L (L - 1) p = 4096 - 403.2 = 3692.8. The bond count has
  // sd sqrt(8064 * 0.05 * 0.95) = 19.6 per realisation, 2.8 over 50.
  double sum = 0.0;
  for (std::uint64_t r = 0; r < 50; ++r) sum += static_cast<double>(bond_percolation_clusters(64, 0.05, 2, r).size());
  EXPECT_NEAR(sum / 50.0, 3692.8, 10.0);
}

TEST(BondPercolation, EventMapping) {
  const Event e = percolation_event(32, 0.3, 7, 1, 0);
  EXPECT_DOUBLE_EQ(e.eta, 0.7);  // x = 1 - p
  EXPECT_DOUBLE_EQ(e.R, 32.0);
  EXPECT_EQ(e.point, 7);
  EXPECT_DOUBLE_EQ(e.M_tot, 1024.0);
  EXPECT_TRUE(std::isnan(e.E_0));
  double m = 0.0;
  for (const Piece& p : e.fragments) {
    EXPECT_EQ(p.body, 0);
    m += p.mass;
  }
  EXPECT_DOUBLE_EQ(m, 1024.0);
  // One body: only the largest cluster is left out of the moments.
  EXPECT_EQ(single_event_moments(e.fragments).excluded, 1u);
}

// ---------------------------------------------------------------------------------
// Acceptance: the exponents of two-dimensional percolation
//
// Two measurements, both with bounds from theory or from the data's own errors.
//
// 1. Finite-size scaling at p_c = 1/2 (the exponent ratios). At p_c the only length is
//    L, so <M_max / M_tot> ~ L^(-beta/nu), <M_2> / L^2 ~ L^(gamma/nu) (M_2 without the
//    largest cluster: the susceptibility) and <M_3 / M_2> ~ L^(D_f) (the cut-off mass,
//    D_f = 2 - beta/nu = 91/48), with nu = 4/3 exact. Lattices L = 64, 128, 256, 512,
//    400 realisations each. Weighted fits of the logs against log L, each point
//    weighted by its standard error (sd / sqrt(n) of the realisations, relative: se of
//    log <q> = se(q) / q); the slopes must equal the exact ratios within 3 of their
//    standard errors, and the chi^2 of each fit (2 degrees of freedom) must stay below
//    13.8, its 0.999 quantile: the four sizes follow one power law within their errors,
//    with no visible correction to scaling. (M_2 is divided by L^2 and not by M_1: M_1 =
//    L^2 - M_max carries the factor 1 - P_max, which still drifts with L at these sizes,
//    since P_max ~ L^(-5/48) falls only from 0.42 to 0.32 from L = 64 to 512.) From the
//    ratios: beta and gamma (times nu), tau = 1 + 2 / D_f (hyperscaling) and sigma =
//    1 / (beta + gamma), each within 3 propagated standard errors of the exact value.
//
// 2. The analysis itself with its default windows, unchanged, on the grid p = 0.5 +-
//    {0, 0.005, ..., 0.17} at L = 64, 128, 256 (100 realisations per p). The windows
//    t = |x - x_c| / x_c in [0.04, 0.40] (|p - p_c| in [0.02, 0.2]) hold points rounded
//    by the finite size: xi ~ |p - p_c|^(-4/3) reaches L at |p - p_c| ~ L^(-3/4) = 0.044,
//    0.026, 0.016 for L = 64, 128, 256, where M_2 / M_1 saturates at ~L^(gamma/nu). The
//    rounding flattens the log-log curve, and it recedes as L grows:
//    - gamma: the deviation |gamma(L) - 43/18| must shrink from each L to the next by more
//      than twice the combined error (the larger of the fit's standard error and the
//      bootstrap sd at each L);
//    - beta: the order parameter is rounded too, but also saturates far from p_c; beta
//      must lie within 3 standard errors of its fit of 5/36 at every L;
//    - tau: an effective slope over [4, 0.1 m_xi] (STUDY.md section 4); within 3 of its
//      standard errors plus the window systematic of the data (half the range of tau
//      over the 9 windows of the scan the report tabulates) of 187/91 at every L.
//
// About 10 s (windows) and 8 s (finite-size scaling) on one core (Release).

// The grid of p of `fragsim percolation` (percolation_check_p), so that the test checks the
// analysis on the grid the command uses.
std::vector<double> grid() { return percolation_check_p(); }

constexpr int kWindowL[3] = {64, 128, 256};
constexpr int kScalingL[4] = {64, 128, 256, 512};
constexpr double kNu = 4.0 / 3.0;

/// A slope with its standard error and the chi^2 of its weighted fit.
struct SlopeFit {
  double value = 0.0, se = 0.0, chi2 = 0.0;
};

/// Weighted fit of log <q> against log L: y, sigma_y from the means and their errors.
SlopeFit slope_in_L(const std::vector<Mean>& q) {
  std::vector<double> x, y, s;
  for (std::size_t i = 0; i < q.size(); ++i) {
    x.push_back(std::log(static_cast<double>(kScalingL[i])));
    y.push_back(std::log(q[i].value));
    s.push_back(q[i].se / q[i].value);
  }
  const LineFit f = fit_line(x, y, s);
  return {f.slope, f.slope_se, f.chi2};
}

class PercolationAcceptance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (int i = 0; i < 3; ++i) {
      PercolationStudy st;
      st.L = kWindowL[i];
      st.p = grid();
      st.realisations = 100;
      st.seed = 2024;
      window_[i] = analyse(percolation_series(st));  // default AnalysisParams
      const SeriesAnalysis& a = window_[i];
      std::printf("L = %d: p_c = %.4f (bootstrap sd %.4f), tau = %.4f +- %.4f (n %zu), beta = %.4f +- %.4f (n %zu),"
                  " gamma = %.4f +- %.4f (bootstrap sd %.4f, n %zu)\n",
                  st.L, 1.0 - a.eta_c, a.eta_c_M2M1.boot_sd, a.tau.value, a.tau.se, a.tau.n(), a.beta.value, a.beta.se,
                  a.beta.n(), a.gamma.value, a.gamma.se, a.gamma.boot_sd, a.gamma.n());
    }
    std::vector<Mean> order, chi, cutoff;
    for (int L : kScalingL) {
      PercolationStudy st;
      st.L = L;
      st.p = {PercolationExact::p_c};
      st.realisations = 400;
      st.seed = 2025;
      const Series S = percolation_series(st);
      const PointSummary s = summarise(S.points.at(0));
      const double sites = static_cast<double>(L) * L;
      order.push_back(s.order);
      chi.push_back({s.M[2].value / sites, s.M[2].se / sites, s.M[2].n});
      std::vector<double> m32;
      for (const EventStats& e : S.points[0].events) m32.push_back(e.M[3] / e.M[2]);
      cutoff.push_back(mean_se(m32));
    }
    beta_nu_ = slope_in_L(order);
    gamma_nu_ = slope_in_L(chi);
    D_f_ = slope_in_L(cutoff);
    beta_nu_.value = -beta_nu_.value;
    std::printf("finite-size scaling at p_c, L = 64..512: beta/nu = %.4f +- %.4f (chi2 %.2f), gamma/nu = %.4f +- %.4f"
                " (chi2 %.2f), D_f = %.4f +- %.4f (chi2 %.2f)\n",
                beta_nu_.value, beta_nu_.se, beta_nu_.chi2, gamma_nu_.value, gamma_nu_.se, gamma_nu_.chi2, D_f_.value,
                D_f_.se, D_f_.chi2);
  }
  static const SeriesAnalysis& windows(int i) { return window_[i]; }
  static const SeriesAnalysis& L256() { return window_[2]; }
  static inline SlopeFit beta_nu_, gamma_nu_, D_f_;

 private:
  static inline SeriesAnalysis window_[3];
};

TEST_F(PercolationAcceptance, ThresholdFromTheMeanClusterSizePeak) {
  const SeriesAnalysis& a = L256();
  // No energies: eta_c comes from the maximum of <M_2 / M_1>.
  EXPECT_FALSE(a.eta_c_eps.fit.ok());
  EXPECT_EQ(a.eta_c_source, CriticalFrom::M2M1);
  EXPECT_TRUE(a.eta_c_M2M1.fit.vertex_inside);
  // The peak of a finite lattice is shifted from p_c by a fraction of its rounding width
  // L^(-3/4) = 0.016.
  EXPECT_NEAR(1.0 - a.eta_c, PercolationExact::p_c, 0.5 * std::pow(256.0, -0.75));
  EXPECT_GT(a.eta_c_M2M1.boot_sd, 0.0);
  EXPECT_LT(a.eta_c_M2M1.boot_sd, 0.005);
  EXPECT_NEAR(a.eta_c_M2M1.boot_mean, a.eta_c, 3.0 * a.eta_c_M2M1.boot_sd);
}

TEST_F(PercolationAcceptance, FiniteSizeScalingAtPcGivesTheExactRatios) {
  const double chi2_999 = 13.8;  // 0.999 quantile of chi^2 with 2 degrees of freedom
  const struct {
    const char* name;
    SlopeFit fit;
    double exact;
  } ratios[] = {{"beta/nu", beta_nu_, PercolationExact::beta / kNu},
                {"gamma/nu", gamma_nu_, PercolationExact::gamma / kNu},
                {"D_f", D_f_, 91.0 / 48.0}};
  for (const auto& r : ratios) {
    EXPECT_GT(r.fit.se, 0.0) << r.name;
    EXPECT_NEAR(r.fit.value, r.exact, 3.0 * r.fit.se) << r.name;
    EXPECT_LT(r.fit.chi2, chi2_999) << r.name;
  }
  // D_f = 2 - beta/nu (the largest cluster is a fractal of dimension D_f).
  EXPECT_DOUBLE_EQ(91.0 / 48.0, 2.0 - PercolationExact::beta / kNu);
}

TEST_F(PercolationAcceptance, ExponentsFromFiniteSizeScaling) {
  const Value beta{kNu * beta_nu_.value, kNu * beta_nu_.se}, gamma{kNu * gamma_nu_.value, kNu * gamma_nu_.se};
  // tau = 1 + d / D_f with d = 2; se from d tau / d D_f = -2 / D_f^2.
  const Value tau{1.0 + 2.0 / D_f_.value, 2.0 / (D_f_.value * D_f_.value) * D_f_.se};
  EXPECT_NEAR(beta.value, PercolationExact::beta, 3.0 * beta.se);
  EXPECT_NEAR(gamma.value, PercolationExact::gamma, 3.0 * gamma.se);
  EXPECT_NEAR(tau.value, PercolationExact::tau, 3.0 * tau.se);
  // The scaling relations: sigma from each pair within 3 propagated standard errors.
  const ScalingTable t = scaling_table(tau, beta, gamma);
  for (const ScalingRow& row : t.rows) {
    EXPECT_GT(row.sigma.se, 0.0) << pair_name(row.pair);
    EXPECT_NEAR(row.sigma.value, PercolationExact::sigma, 3.0 * row.sigma.se) << pair_name(row.pair);
  }
}

TEST_F(PercolationAcceptance, TauWithinItsErrorsAtEverySize) {
  EXPECT_DOUBLE_EQ(1.0 - L256().points[L256().tau_point].eta, 0.5);  // F at the grid point nearest p_c
  for (int i = 0; i < 3; ++i) {
    const SeriesAnalysis& a = windows(i);
    ASSERT_TRUE(a.tau.ok()) << "L = " << kWindowL[i];
    EXPECT_GE(a.tau.n(), 5u);
    double lo = a.tau.value, hi = a.tau.value;
    for (const TauWindow& w : a.tau_scan) {
      if (!w.fit.ok()) continue;
      lo = std::min(lo, w.fit.value);
      hi = std::max(hi, w.fit.value);
    }
    EXPECT_NEAR(a.tau.value, PercolationExact::tau, 3.0 * a.tau.se + 0.5 * (hi - lo)) << "L = " << kWindowL[i];
  }
}

TEST_F(PercolationAcceptance, BetaWithinItsErrorsAtEverySize) {
  for (int i = 0; i < 3; ++i) {
    const SeriesAnalysis& a = windows(i);
    ASSERT_TRUE(a.beta.ok()) << "L = " << kWindowL[i];
    EXPECT_GE(a.beta.n(), 5u);
    EXPECT_NEAR(a.beta.value, PercolationExact::beta, 3.0 * a.beta.se) << "L = " << kWindowL[i];
  }
}

TEST_F(PercolationAcceptance, GammaApproachesTheExactValueAsLGrows) {
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(windows(i).gamma.ok()) << "L = " << kWindowL[i];
    EXPECT_GE(windows(i).gamma.n(), 5u);
  }
  auto error = [](const ExponentFit& f) { return std::max(f.se, f.boot_sd); };
  for (int i = 0; i + 1 < 3; ++i) {
    const ExponentFit &small = windows(i).gamma, &large = windows(i + 1).gamma;
    const double shrink =
        std::fabs(small.value - PercolationExact::gamma) - std::fabs(large.value - PercolationExact::gamma);
    EXPECT_GT(shrink, 2.0 * std::hypot(error(small), error(large)))
        << "L = " << kWindowL[i] << ": " << small.value << ", L = " << kWindowL[i + 1] << ": " << large.value;
  }
}

TEST_F(PercolationAcceptance, MomentScatterFollowsGapScaling) {
  const SeriesAnalysis& a = L256();
  const double tau = PercolationExact::tau;
  for (const MomentScatter* m : {&a.scatter3, &a.scatter5}) {
    ASSERT_TRUE(m->fit.ok());
    // The near-critical events only: M_2 / M_1 above 0.1 of the largest.
    EXPECT_GE(m->fit.n(), 100u);
    EXPECT_LT(m->fit.n(), a.points.size() * 100u / 2u);
    // A finite event mixes the self-averaging sums of gap scaling, (1 + k - tau) / (3 - tau),
    // with sums dominated by its second-largest cluster (slope k / 2): the slope lies
    // between the two, and nearer gap scaling.
    const double gap = (1.0 + m->k - tau) / (3.0 - tau), single = 0.5 * m->k;
    EXPECT_GT(m->fit.value, single) << "k = " << m->k;
    EXPECT_LT(m->fit.value, gap) << "k = " << m->k;
    EXPECT_LT(std::fabs(m->fit.value - gap), std::fabs(m->fit.value - single)) << "k = " << m->k;
    // The prediction is computed from the fitted tau.
    EXPECT_NEAR(m->prediction, (1.0 + m->k - a.tau.value) / (3.0 - a.tau.value), 1e-12);
  }
}

}  // namespace
}  // namespace fragsim::analysis
