// The finite-size summary across sizes (src/analysis/critical.hpp): the summary recovering
// the exponents of synthetic scaling data.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/critical.hpp"

namespace fragsim::analysis {
namespace {

PointSummary point(double eta, double y, double se) {
  PointSummary q;
  q.eta = eta;
  q.M2M1.value = y;
  q.M2M1.se = se;
  return q;
}

// < M_2 / M_1 > = R^a (0.3 + exp(-x^2)), x = (eta - eta_c(R)) R^b, eta_c(R) = 0.4 exactly
// (no shift), a = 1.2, b = 0.75, 2 % errors, no noise: the summary finds a and b from the
// collapse and extrapolates eta_c with b.
TEST(CriticalSummary, ExponentsOfSyntheticScalingData) {
  std::vector<Series> series;
  std::vector<SeriesAnalysis> an;
  for (double R : {20.0, 30.0, 40.0}) {
    Series s;
    s.R = R;
    series.push_back(s);
    SeriesAnalysis a;
    a.R = R;
    a.eta_c = 0.4;
    a.eta_c_source = CriticalFrom::M2M1;
    a.eta_c_M2M1.boot_sd = 0.01;
    for (int i = 0; i <= 128; ++i) {
      const double eta = 0.08 + 0.005 * i;
      const double x = (eta - 0.4) * std::pow(R, 0.75);
      const double y = std::pow(R, 1.2) * (0.3 + std::exp(-x * x));
      a.points.push_back(point(eta, y, 0.02 * y));
    }
    an.push_back(a);
  }
  CriticalParams c;
  const CriticalSummary s = critical_summary(series, an, AnalysisParams{}, c);
  ASSERT_EQ(s.sizes.size(), 3u);
  ASSERT_TRUE(s.collapse.ok()) << s.collapse.reason;
  EXPECT_NEAR(s.collapse.a.value, 1.2, 0.05);
  EXPECT_NEAR(s.collapse.b.value, 0.75, 0.05);
  EXPECT_NEAR(s.collapse.eta_c.value, 0.4, 0.005);
  // eta_c(R) does not move: the extrapolation gives 0.4.
  ASSERT_TRUE(s.eta_inf.ok()) << s.eta_inf.reason;
  EXPECT_NEAR(s.eta_inf.eta_inf.value, 0.4, 1e-9);
  // No events: tau pooled over no point, and the summary says so rather than inventing one.
  for (const SizeSummary& z : s.sizes) {
    ASSERT_EQ(z.tau.size(), c.tau_pool_widths.size());
    EXPECT_EQ(z.tau.front().points, 0u);
    EXPECT_FALSE(z.tau.front().fit.ok());
    EXPECT_NE(z.tau.front().reason.find("no event lies within 0.02 of eta_c = 0.4"), std::string::npos)
        << z.tau.front().reason;
  }
}

}  // namespace
}  // namespace fragsim::analysis
