// The refinement rule shared by the study and its percolation twin
// (src/analysis/refine_window.hpp), and the twin itself (percolation_twin.hpp): the grid
// carried over, the refinement inside the window, and the same result for the same spec.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/percolation_twin.hpp"
#include "analysis/refine_window.hpp"

namespace fragsim::analysis {
namespace {

// Estimates 0.50 +- 0.02 and 0.56 +- 0.01 span [0.48, 0.57]; widened by 0.02: [0.46, 0.59].
// The lattice 0.02 k inside it: 0.46 ... 0.58 (k = 23 ... 29); the grid holds 0.5 (k = 25),
// so 6 are added. With max_points = 3, the 3 nearest the span's centre 0.525: 0.52, 0.54,
// 0.56 (distances 0.005, 0.015, 0.035; then 0.48 at 0.045).
TEST(RefineWindow, ByHand) {
  const TransitionEstimate est[2] = {{0.50, 0.02}, {0.56, 0.01}};
  const std::vector<double> grid{0.4, 0.5, 0.55, 0.6};
  const RefineWindow w = refine_window(est, 0.02, 0.02, 0.1, 1.5, grid, 25);
  ASSERT_TRUE(w.ok);
  EXPECT_NEAR(w.lo, 0.46, 1e-12);
  EXPECT_NEAR(w.hi, 0.59, 1e-12);
  EXPECT_NEAR(w.centre, 0.525, 1e-12);
  EXPECT_EQ(w.added, (std::vector<int>{23, 24, 26, 27, 28, 29}));
  EXPECT_EQ(w.present, (std::vector<double>{0.5}));
  const RefineWindow t = refine_window(est, 0.02, 0.02, 0.1, 1.5, grid, 3);
  EXPECT_EQ(t.added, (std::vector<int>{26, 27, 28}));
  EXPECT_EQ(t.candidates, 6u);
  // Clipped to the grid's range, and nothing without an estimate.
  const RefineWindow c = refine_window(est, 0.02, 0.02, 0.1, 0.52, grid, 25);
  EXPECT_NEAR(c.hi, 0.52, 1e-12);
  EXPECT_EQ(c.added, (std::vector<int>{23, 24, 26}));
  const TransitionEstimate none[1] = {{kNaN, kNaN}};
  EXPECT_FALSE(refine_window(none, 0.02, 0.02, 0.1, 1.5, grid, 25).ok);
  EXPECT_EQ(lattice_value(31, 0.02), 0.62);
}

TEST(PercolationTwin, TheStudysGridCarriedOverToX) {
  EXPECT_EQ(twin_side(1257.0), 35);
  EXPECT_EQ(twin_side(0.0), 2);
  const TwinSpec t = twin_spec(35, {0.1, 0.6, 1.0, 1.2, 1.5}, {3, 8, 4, 3, 3}, 0.02, 0.02, 10, 2, 25, 0.6, 7);
  // x = eta * 0.5 / 0.6; x = 1.0 (eta = 1.2) and beyond are not probabilities.
  ASSERT_EQ(t.x.size(), 3u);
  EXPECT_NEAR(t.x[0], 0.1 / 1.2, 1e-15);
  EXPECT_NEAR(t.x[1], 0.5, 1e-15);
  EXPECT_EQ(t.n, (std::vector<int>{3, 8, 4}));
  EXPECT_NEAR(t.spacing, 0.02 / 1.2, 1e-15);
  EXPECT_EQ(t.seed, 7u);
}

TEST(PercolationTwin, RefinesAroundItsOwnEstimateAndRepeatsBitForBit) {
  TwinSpec s;
  s.L = 24;
  for (int i = 0; i <= 8; ++i) {
    s.x.push_back(0.3 + 0.05 * i);
    s.n.push_back(20);
  }
  s.spacing = 0.01;
  s.half_width = 0.01;
  s.n_refine = 20;
  s.rounds = 2;
  AnalysisParams p;
  p.bootstrap_replicates = 50;
  const TwinResult a = percolation_twin(s, p);
  ASSERT_FALSE(a.rounds.empty());
  std::size_t added = 0;
  for (const TwinRound& r : a.rounds) {
    ASSERT_TRUE(r.window.ok);
    EXPECT_LE(r.window.lo, r.x_c);
    EXPECT_GE(r.window.hi, r.x_c);
    for (double x : r.added) {
      EXPECT_GE(x, r.window.lo - 1e-12);
      EXPECT_LE(x, r.window.hi + 1e-12);
      EXPECT_NEAR(x / 0.01, std::round(x / 0.01), 1e-6) << "on the lattice";
    }
    added += r.added.size();
  }
  EXPECT_GT(added, 0u);
  EXPECT_EQ(a.analysis.points.size(), s.x.size() + added);
  // The transition of bond percolation on an open 24 x 24 lattice lies near x = 1/2.
  EXPECT_NEAR(a.analysis.eta_c, 0.5, 0.08);
  EXPECT_TRUE(std::isfinite(a.analysis.gamma.value)) << "gamma is measured on this grid";
  const TwinResult b = percolation_twin(s, p);
  auto same = [](double u, double v) { return (std::isnan(u) && std::isnan(v)) || u == v; };
  EXPECT_TRUE(same(b.analysis.eta_c, a.analysis.eta_c));
  EXPECT_TRUE(same(b.analysis.gamma.value, a.analysis.gamma.value));
  EXPECT_TRUE(same(b.analysis.beta.value, a.analysis.beta.value));
  EXPECT_TRUE(same(b.tau.fit.value, a.tau.fit.value));
  EXPECT_TRUE(same(b.analysis.eta_c_M2M1.boot_sd, a.analysis.eta_c_M2M1.boot_sd));
  ASSERT_EQ(twin_curves({a, b}).size(), 2u);
  EXPECT_EQ(twin_curves({a}).front().eta.size(), a.analysis.points.size());
}

}  // namespace
}  // namespace fragsim::analysis
