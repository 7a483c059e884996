// Bond percolation on finite square lattices: the analysis code's acceptance test
// (STUDY.md section 7). The analysis runs with its default windows, unchanged; only the
// lattice sizes and the grid of p are chosen here.
#include <gtest/gtest.h>

#include <cstdlib>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "analysis/percolation.hpp"
#include "analysis/scaling.hpp"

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
// Lattices L = 256 (the measurement) and L = 128 (the direction of the finite-size
// drift), 100 realisations at each of 23 values of p, 0.5 +- {0, 0.005, 0.01, 0.015,
// 0.02, 0.03, 0.04, 0.055, 0.075, 0.1, 0.13, 0.17}: about 6 s on one core (Release).
//
// Why the tolerances. With open boundaries the finite-size corrections are surface
// terms of order xi / L, not exponentially small ones, and xi ~ 0.5 |p - p_c|^(-4/3)
// reaches L / 10 already at |p - p_c| ~ 0.05 for L = 256. The default windows
// t = |x - x_c| / x_c in [0.04, 0.40] (|p - p_c| in [0.02, 0.2]) therefore mix points
// rounded by the finite size (near p_c) with points carrying corrections to scaling
// (far from it). Measured while writing this test (fits with the defaults; window
// scans at L = 256 and 512 as the reference):
// - p_c: the maximum of <M_2 / M_1> lies 0.0005 from 1/2 (bootstrap sd 0.0007); its
//   finite-size shift is a fraction of the rounding width L^(-3/4) = 0.016: tolerance
//   0.5 L^(-3/4) = 0.008.
// - tau = 2.019 +- 0.004 (L = 256; 2.02 at L = 512): the local slope of F falls slowly
//   inside the window as its upper end nears the cut-off bump (s_xi ~ L^(91/48));
//   window scans move it by +-0.03. Tolerance 0.06 (3 %).
// - beta = 0.123 +- 0.010 (L = 256): M_max / M_tot saturates at 1 far from p_c (local
//   slopes fall from 0.14 to 0.07 across the window) and the boundary lowers it near
//   p_c; L = 128 gives 0.123 too, L = 512 0.110. Tolerance 0.04 (30 %).
// - gamma = 2.03 +- 0.03 (L = 256): the boundary caps M_2 / M_1 near p_c, so the
//   effective exponent rises with L towards 43/18 = 2.39 (1.72 at L = 128, 2.16 at
//   L = 512; local slopes reach 2.2 at |p - p_c| ~ 0.1). Tolerance 0.5 (20 %), and it
//   must rise from L = 128 to L = 256.
// - mu_k / mu_2 from single events: 1.93 and 3.64 (L = 512 alike) against
//   (1 + k - tau) / (3 - tau) = 2.06 and 4.17. A finite event mixes the self-averaging
//   sums of gap scaling with sums dominated by its second-largest cluster (slope
//   k / 2: 1.5 and 2.5). Tolerance 0.2 and 0.7 (10 and 17 %), and the slopes must lie
//   nearer gap scaling than the single-cluster limit.

std::vector<double> grid() {
  std::vector<double> p;
  for (double d : {0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.055, 0.075, 0.1, 0.13, 0.17}) {
    p.push_back(0.5 + d);
    if (d > 0.0) p.push_back(0.5 - d);
  }
  return p;
}

class PercolationAcceptance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (int i = 0; i < 2; ++i) {
      PercolationStudy st;
      st.L = i == 0 ? 256 : 128;
      st.p = grid();
      st.realisations = 100;
      st.seed = 2024;
      result_[i] = analyse(percolation_series(st));  // default AnalysisParams
    }
    const SeriesAnalysis& a = result_[0];
    if (std::getenv("FRAGSIM_TAU_PROBE")) {
      PercolationStudy st;
      st.L = 256;
      st.p = grid();
      st.realisations = 100;
      st.seed = 2024;
      const Series S = percolation_series(st);
      const GridPoint& g = S.points[a.tau_point];
      std::vector<double> m32, mx;
      for (const EventStats& e : g.events) {
        m32.push_back(e.M[3] / e.M[2]);
        mx.push_back(e.M_max);
      }
      std::printf("probe: M3/M2 %.1f, M_max %.1f\n", mean_se(m32).value, mean_se(mx).value);
      for (double hi : {50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0, 6400.0}) {
        for (double lo : {2.0, 4.0, 8.0}) {
          const ExponentFit f = fit_tau(a.F_c, lo, hi, AnalysisParams{});
          std::printf("probe: [%g, %g] tau %.3f +- %.3f n %zu\n", lo, hi, f.value, f.se, f.n());
        }
      }
    }
    std::printf("L = 256: p_c = %.4f (bootstrap sd %.4f), tau = %.4f +- %.4f (n %zu), beta = %.4f +- %.4f (n %zu),"
                " gamma = %.4f +- %.4f (n %zu), mu3/mu2 = %.4f +- %.4f, mu5/mu2 = %.4f +- %.4f (n %zu);"
                " L = 128: gamma = %.4f +- %.4f, beta = %.4f +- %.4f\n",
                1.0 - a.eta_c, a.eta_c_size.boot_sd, a.tau.value, a.tau.se, a.tau.n(), a.beta.value, a.beta.se,
                a.beta.n(), a.gamma.value, a.gamma.se, a.gamma.n(), a.scatter3.fit.value, a.scatter3.fit.se,
                a.scatter5.fit.value, a.scatter5.fit.se, a.scatter3.fit.n(), result_[1].gamma.value,
                result_[1].gamma.se, result_[1].beta.value, result_[1].beta.se);
  }
  static const SeriesAnalysis& L256() { return result_[0]; }
  static const SeriesAnalysis& L128() { return result_[1]; }

 private:
  static inline SeriesAnalysis result_[2];
};

TEST_F(PercolationAcceptance, ThresholdFromTheMeanClusterSizePeak) {
  const SeriesAnalysis& a = L256();
  // No energies: eta_c comes from the maximum of <M_2 / M_1>.
  EXPECT_FALSE(a.eta_c_eps.fit.ok());
  EXPECT_EQ(a.eta_c_source, CriticalFrom::mean_size);
  EXPECT_TRUE(a.eta_c_size.fit.vertex_inside);
  EXPECT_NEAR(1.0 - a.eta_c, PercolationExact::p_c, 0.5 * std::pow(256.0, -0.75));
  EXPECT_GT(a.eta_c_size.boot_sd, 0.0);
  EXPECT_LT(a.eta_c_size.boot_sd, 0.005);
  EXPECT_NEAR(a.eta_c_size.boot_mean, a.eta_c, 3.0 * a.eta_c_size.boot_sd);
}

TEST_F(PercolationAcceptance, Tau) {
  const SeriesAnalysis& a = L256();
  EXPECT_DOUBLE_EQ(1.0 - a.points[a.tau_point].eta, 0.5);  // F at the grid point nearest p_c
  ASSERT_TRUE(a.tau.ok());
  EXPECT_GE(a.tau.n(), 5u);
  EXPECT_NEAR(a.tau.value, PercolationExact::tau, 0.06);
}

TEST_F(PercolationAcceptance, Beta) {
  const SeriesAnalysis& a = L256();
  ASSERT_TRUE(a.beta.ok());
  EXPECT_GE(a.beta.n(), 5u);
  EXPECT_NEAR(a.beta.value, PercolationExact::beta, 0.04);
}

TEST_F(PercolationAcceptance, GammaAndItsFiniteSizeDrift) {
  const SeriesAnalysis& a = L256();
  ASSERT_TRUE(a.gamma.ok());
  EXPECT_GE(a.gamma.n(), 5u);
  EXPECT_NEAR(a.gamma.value, PercolationExact::gamma, 0.5);
  EXPECT_GT(a.gamma.value, L128().gamma.value);
}

TEST_F(PercolationAcceptance, MomentScatterFollowsGapScaling) {
  const SeriesAnalysis& a = L256();
  const double tau = PercolationExact::tau;
  for (const MomentScatter* m : {&a.scatter3, &a.scatter5}) {
    ASSERT_TRUE(m->fit.ok());
    // The near-critical events only: M_2 / M_1 above 0.1 of the largest.
    EXPECT_GE(m->fit.n(), 100u);
    EXPECT_LT(m->fit.n(), a.points.size() * 100u / 2u);
    const double gap = (1.0 + m->k - tau) / (3.0 - tau), single = 0.5 * m->k;
    // Between the single-cluster limit and gap scaling, and nearer the latter.
    EXPECT_GT(m->fit.value, single) << "k = " << m->k;
    EXPECT_LT(m->fit.value, gap) << "k = " << m->k;
    EXPECT_LT(std::fabs(m->fit.value - gap), std::fabs(m->fit.value - single)) << "k = " << m->k;
    // The prediction is computed from the fitted tau.
    EXPECT_NEAR(m->prediction, (1.0 + m->k - a.tau.value) / (3.0 - a.tau.value), 1e-12);
  }
}

TEST_F(PercolationAcceptance, ScalingRelationGivesSigma) {
  // sigma = 1 / (beta + gamma): with the tolerances above |d sigma| <= sigma^2 (0.04 + 0.5)
  // = 0.085 around 36/91 = 0.396.
  const SeriesAnalysis& a = L256();
  const ScalingTable t = scaling_table({a.tau.value, a.tau.se}, {a.beta.value, a.beta.se}, {a.gamma.value, a.gamma.se});
  EXPECT_NEAR(t.rows[2].sigma.value, PercolationExact::sigma, 0.085);
  EXPECT_GT(t.rows[2].sigma.se, 0.0);
}

}  // namespace
}  // namespace fragsim::analysis
