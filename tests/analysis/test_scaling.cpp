// Scaling relations (STUDY.md section 4): the derived exponents and their propagated
// errors against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/scaling.hpp"

namespace fragsim::analysis {
namespace {

// Inputs of the hand computation: tau = 2.05 +- 0.02, beta = 0.14 +- 0.01, gamma = 2.39 +- 0.05.
const Value kTau{2.05, 0.02}, kBeta{0.14, 0.01}, kGamma{2.39, 0.05};

TEST(Scaling, FromTauAndBeta) {
  const ScalingRow r = derive(ExponentPair::tau_beta, kTau, kBeta);
  // sigma = (tau - 2) / beta = 0.05 / 0.14 = 0.357143;
  // d/dtau = 1 / beta = 7.142857, d/dbeta = -(tau - 2) / beta^2 = -0.05 / 0.0196 = -2.551020;
  // se = sqrt((7.142857 * 0.02)^2 + (2.551020 * 0.01)^2) = sqrt(0.0204082 + 0.00065077) = 0.145117.
  EXPECT_NEAR(r.sigma.value, 0.357143, 1e-6);
  EXPECT_NEAR(r.sigma.se, 0.145117, 1e-6);
  // gamma = (3 - tau) beta / (tau - 2) = 0.95 * 0.14 / 0.05 = 2.66;
  // d/dtau = -beta / (tau - 2)^2 = -0.14 / 0.0025 = -56, d/dbeta = 0.95 / 0.05 = 19;
  // se = sqrt((56 * 0.02)^2 + (19 * 0.01)^2) = sqrt(1.2544 + 0.0361) = 1.136002.
  EXPECT_NEAR(r.gamma.value, 2.66, 1e-12);
  EXPECT_NEAR(r.gamma.se, 1.136002, 1e-6);
  // alpha = 2 - (tau - 1) beta / (tau - 2) = 2 - 1.05 * 0.14 / 0.05 = 2 - 2.94 = -0.94;
  // d/dtau = beta / (tau - 2)^2 = 56, d/dbeta = -(tau - 1) / (tau - 2) = -21;
  // se = sqrt((56 * 0.02)^2 + (21 * 0.01)^2) = sqrt(1.2544 + 0.0441) = 1.139517.
  EXPECT_NEAR(r.alpha.value, -0.94, 1e-12);
  EXPECT_NEAR(r.alpha.se, 1.139517, 1e-6);
  // The inputs are carried through.
  EXPECT_DOUBLE_EQ(r.tau.value, 2.05);
  EXPECT_DOUBLE_EQ(r.beta.se, 0.01);
  EXPECT_EQ(&r.derived(), &r.gamma);
}

TEST(Scaling, FromTauAndGamma) {
  const ScalingRow r = derive(ExponentPair::tau_gamma, kTau, kGamma);
  // sigma = (3 - tau) / gamma = 0.95 / 2.39 = 0.397490;
  // d/dtau = -1 / gamma = -0.418410, d/dgamma = -0.95 / 2.39^2 = -0.166314;
  // se = sqrt((0.418410 * 0.02)^2 + (0.166314 * 0.05)^2) = sqrt(7.00268e-5 + 6.91509e-5) = 0.0117973.
  EXPECT_NEAR(r.sigma.value, 0.397490, 1e-6);
  EXPECT_NEAR(r.sigma.se, 0.0117973, 1e-7);
  // beta = gamma (tau - 2) / (3 - tau) = 2.39 * 0.05 / 0.95 = 0.125789;
  // d/dtau = gamma / (3 - tau)^2 = 2.39 / 0.9025 = 2.648199, d/dgamma = 0.05 / 0.95 = 0.052632;
  // se = sqrt((2.648199 * 0.02)^2 + (0.052632 * 0.05)^2) = sqrt(0.00280533 + 6.9252e-6) = 0.0530293.
  EXPECT_NEAR(r.beta.value, 0.125789, 1e-6);
  EXPECT_NEAR(r.beta.se, 0.0530293, 1e-7);
  // alpha = 2 - (tau - 1) gamma / (3 - tau) = 2 - 1.05 * 2.39 / 0.95 = 2 - 2.641579 = -0.641579;
  // d/dtau = -2 gamma / (3 - tau)^2 = -5.296399, d/dgamma = -1.05 / 0.95 = -1.105263;
  // se = sqrt((5.296399 * 0.02)^2 + (1.105263 * 0.05)^2) = sqrt(0.0112212 + 0.0030540) = 0.119477.
  EXPECT_NEAR(r.alpha.value, -0.641579, 1e-6);
  EXPECT_NEAR(r.alpha.se, 0.119477, 1e-6);
  EXPECT_EQ(&r.derived(), &r.beta);
}

TEST(Scaling, FromBetaAndGamma) {
  const ScalingRow r = derive(ExponentPair::beta_gamma, kBeta, kGamma);
  // s = beta + gamma = 2.53. sigma = 1 / 2.53 = 0.395257;
  // d/dbeta = d/dgamma = -1 / s^2 = -0.156228;
  // se = 0.156228 * sqrt(0.01^2 + 0.05^2) = 0.156228 * 0.0509902 = 0.00796610.
  EXPECT_NEAR(r.sigma.value, 0.395257, 1e-6);
  EXPECT_NEAR(r.sigma.se, 0.00796610, 1e-8);
  // tau = 2 + beta / s = 2 + 0.14 / 2.53 = 2.055336;
  // d/dbeta = gamma / s^2 = 0.373385, d/dgamma = -beta / s^2 = -0.0218719;
  // se = sqrt((0.373385 * 0.01)^2 + (0.0218719 * 0.05)^2) = sqrt(1.39416e-5 + 1.19594e-6) = 0.00389071.
  EXPECT_NEAR(r.tau.value, 2.055336, 1e-6);
  EXPECT_NEAR(r.tau.se, 0.00389071, 1e-8);
  // alpha = 2 - (2 beta + gamma) = 2 - 2.67 = -0.67; se = sqrt(4 * 0.01^2 + 0.05^2) = 0.0538516.
  EXPECT_NEAR(r.alpha.value, -0.67, 1e-12);
  EXPECT_NEAR(r.alpha.se, 0.0538516, 1e-7);
  EXPECT_EQ(&r.derived(), &r.tau);
}

TEST(Scaling, TableRowsAndDeviations) {
  const ScalingTable t = scaling_table(kTau, kBeta, kGamma);
  EXPECT_EQ(t.rows[0].pair, ExponentPair::tau_beta);
  EXPECT_EQ(t.rows[1].pair, ExponentPair::tau_gamma);
  EXPECT_EQ(t.rows[2].pair, ExponentPair::beta_gamma);
  EXPECT_STREQ(pair_name(t.rows[1].pair), "tau, gamma");
  EXPECT_STREQ(derived_name(t.rows[1].pair), "beta");
  // Each row equals derive() of its pair.
  EXPECT_DOUBLE_EQ(t.rows[1].sigma.se, derive(ExponentPair::tau_gamma, kTau, kGamma).sigma.se);
  // Row (tau, beta): derived gamma 2.66 +- 1.136002 against measured 2.39 +- 0.05:
  // (2.66 - 2.39) / sqrt(1.136002^2 + 0.05^2) = 0.27 / 1.137102 = 0.237446.
  EXPECT_DOUBLE_EQ(t.rows[0].measured.value, 2.39);
  EXPECT_NEAR(t.rows[0].deviation, 0.237446, 1e-6);
  // Row (beta, gamma): derived tau 2.055336 +- 0.00389071 against 2.05 +- 0.02:
  // 0.0053360 / sqrt(0.00389071^2 + 0.02^2) = 0.0053360 / 0.0203749 = 0.261889.
  EXPECT_NEAR(t.rows[2].deviation, 0.261889, 1e-6);
}

TEST(Scaling, ExactPercolationExponentsAreConsistent) {
  // tau = 187/91, beta = 5/36, gamma = 43/18, sigma = 36/91: every pair gives the
  // third and sigma back; alpha = 2 - (2 beta + gamma) = 2 - 48/18 = -2/3.
  const Value tau{187.0 / 91.0, 0.0}, beta{5.0 / 36.0, 0.0}, gamma{43.0 / 18.0, 0.0};
  const ScalingTable t = scaling_table(tau, beta, gamma);
  for (const ScalingRow& r : t.rows) {
    EXPECT_NEAR(r.sigma.value, 36.0 / 91.0, 1e-12) << pair_name(r.pair);
    EXPECT_NEAR(r.alpha.value, -2.0 / 3.0, 1e-12) << pair_name(r.pair);
    EXPECT_NEAR(r.tau.value, tau.value, 1e-12);
    EXPECT_NEAR(r.beta.value, beta.value, 1e-12);
    EXPECT_NEAR(r.gamma.value, gamma.value, 1e-12);
    EXPECT_DOUBLE_EQ(r.sigma.se, 0.0);
  }
}

TEST(Scaling, UnknownErrorsGiveUnknownErrors) {
  const ScalingRow r = derive(ExponentPair::beta_gamma, Value{0.14, std::numeric_limits<double>::quiet_NaN()}, kGamma);
  EXPECT_NEAR(r.sigma.value, 1.0 / 2.53, 1e-12);
  EXPECT_TRUE(std::isnan(r.sigma.se));
}

}  // namespace
}  // namespace fragsim::analysis
