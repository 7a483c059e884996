// The beam law of MODEL.md section 2: gradients, golden values, zero net force and torque.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/random.hpp"
#include "dynamics/beam.hpp"

namespace fragsim {
namespace {

// A beam of rest length 1 cm, width 0.5 cm, thickness 1 cm, Y_b = 1e10, nu_b = 0.2.
// By hand: S = 0.5, I = 1/96, G = Y / 2.4, Phi = 12 Y I / (G S L0^2) = 0.6,
// k_a = 5e9, k_s = 6 Y I / (1.6) = 3.90625e8, k_q = 2 Y I = 2.0833333e8.
BeamConst golden_beam(bool euler_bernoulli = false) {
  BeamConst c = beam_constants(1.0, 0.5, 1.0, 1e10, 1e10 / 2.4, euler_bernoulli);
  return c;
}

struct Dofs {
  double xi, yi, pi, xj, yj, pj;
};

double energy(const Dofs& d, const BeamConst& c) { return eval_beam(d.xj - d.xi, d.yj - d.yi, d.pi, d.pj, c).U; }

TEST(BeamLaw, StiffnessesMatchHandValues) {
  const BeamConst c = golden_beam();
  EXPECT_DOUBLE_EQ(c.k_a, 5e9);
  EXPECT_NEAR(c.k_s, 3.90625e8, 1e-6 * 3.9e8);
  EXPECT_NEAR(c.k_q, 2.0e10 / 96.0, 1e-6 * 2e8);
  const BeamConst eb = golden_beam(true);
  EXPECT_NEAR(eb.k_s, 6.0e10 / 96.0, 1e-6 * 6e8);  // Phi = 0
}

TEST(BeamLaw, StiffnessesOfANonUnitBeamMatchHandValues) {
  // L0 = 0.7 cm, w = 0.5 cm, h = 0.3 cm, Y_b = 6e9, G_b = 2.5e9 (nu_b = 0.2). By hand:
  // S = w h = 0.15, I = h w^3 / 12 = 0.003125, k_a = Y_b S / L0 = 9e8 / 0.7,
  // Phi = 12 Y_b I / (G_b S L0^2) = 0.09 / 0.0735 = 60 / 49,
  // k_s = 6 Y_b I / (L0 (1 + Phi)) = 1.125e8 * 49 / (0.7 * 109), k_q = 2 Y_b I / L0 = 3.75e7 / 0.7.
  const BeamConst c = beam_constants(0.7, 0.5, 0.3, 6e9, 2.5e9, false);
  EXPECT_DOUBLE_EQ(c.L0, 0.7);
  EXPECT_NEAR(c.k_a, 9e8 / 0.7, 1e-13 * 9e8 / 0.7);
  EXPECT_NEAR(c.k_s, 1.125e8 * 49.0 / (0.7 * 109.0), 1e-13 * 1.125e8);
  EXPECT_NEAR(c.k_q, 3.75e7 / 0.7, 1e-13 * 3.75e7);
  const BeamConst eb = beam_constants(0.7, 0.5, 0.3, 6e9, 2.5e9, true);
  EXPECT_NEAR(eb.k_s, 1.125e8 / 0.7, 1e-13 * 1.125e8);  // Phi = 0
  EXPECT_NEAR(eb.k_q, c.k_q, 1e-13 * c.k_q);
  // Stretch by 1 %: U = k_a (0.007)^2 / 2 = 31500 erg, N = 9e6 dyn.
  const BeamEval e = eval_beam(0.707, 0.0, 0.0, 0.0, c);
  EXPECT_NEAR(e.eps, 0.01, 1e-13);
  EXPECT_NEAR(e.U, 31500.0, 1e-9 * 31500.0);
  EXPECT_NEAR(e.fx_i, 9e6, 1e-9 * 9e6);
}

TEST(BeamLaw, GoldenPureStretch) {
  BeamConst c = golden_beam();
  c.alpha0 = 0.0;
  const BeamEval e = eval_beam(1.01, 0.0, 0.0, 0.0, c);
  EXPECT_NEAR(e.eps, 0.01, 1e-14);
  EXPECT_NEAR(e.U, 0.5 * 5e9 * 1e-4, 1e-6);   // 2.5e5 erg
  EXPECT_NEAR(e.fx_i, 5e7, 1e-3);            // tension pulls i towards j
  EXPECT_NEAR(e.fy_i, 0.0, 1e-6);
  EXPECT_NEAR(e.T_i, 0.0, 1e-9);
  EXPECT_NEAR(e.T_j, 0.0, 1e-9);
}

TEST(BeamLaw, GoldenPureBendingSymmetric) {
  // Both ends rotated by the same angle: s = theta, q = 0; M_i = M_j = k_s theta.
  const BeamConst c = golden_beam();
  const double th = 0.01;
  const BeamEval e = eval_beam(1.0, 0.0, th, th, c);
  EXPECT_NEAR(e.theta_i, th, 1e-15);
  EXPECT_NEAR(e.theta_j, th, 1e-15);
  EXPECT_NEAR(e.U, 3.90625e8 * th * th, 1e-6);           // 3.90625e4 erg
  EXPECT_NEAR(e.T_i, -3.90625e6, 1e-3);
  EXPECT_NEAR(e.T_j, -3.90625e6, 1e-3);
  // V = (M_i + M_j) / L = 7.8125e6; F_i = -V n with n = (0, 1).
  EXPECT_NEAR(e.fx_i, 0.0, 1e-6);
  EXPECT_NEAR(e.fy_i, -7.8125e6, 1e-3);
}

TEST(BeamLaw, GoldenPureBendingAntisymmetric) {
  // Opposite end rotations: s = 0, q = theta; M_i = -M_j = k_q theta, no shear force.
  const BeamConst c = golden_beam();
  const double th = 0.02;
  const BeamEval e = eval_beam(1.0, 0.0, th, -th, c);
  EXPECT_NEAR(e.U, (2.0e10 / 96.0) * th * th, 1e-6);
  EXPECT_NEAR(e.T_i, -(2.0e10 / 96.0) * th, 1e-3);
  EXPECT_NEAR(e.T_j, (2.0e10 / 96.0) * th, 1e-3);
  EXPECT_NEAR(e.fy_i, 0.0, 1e-6);
}

TEST(BeamLaw, GoldenMixedState) {
  // Chord along +y (alpha0 = pi/2), stretched by 2 %, then the chord turned by 0.01 rad
  // with the polygons turned by 0.03 and -0.01: theta_i = 0.02, theta_j = -0.02.
  BeamConst c = golden_beam();
  c.alpha0 = std::numbers::pi / 2;
  const double L = 1.02, a = std::numbers::pi / 2 + 0.01;
  const BeamEval e = eval_beam(L * std::cos(a), L * std::sin(a), 0.03, -0.01, c);
  EXPECT_NEAR(e.theta_i, 0.02, 1e-12);
  EXPECT_NEAR(e.theta_j, -0.02, 1e-12);
  // U = k_a (0.02)^2 / 2 + k_s * 0 + k_q * 0.02^2 = 1e6 + 83333.33 erg.
  EXPECT_NEAR(e.U, 1.0e6 + (2.0e10 / 96.0) * 4e-4, 1e-4);
  // N = 1e8 along e; M_i = k_q 0.02, M_j = -k_q 0.02: V = 0.
  EXPECT_NEAR(e.fx_i, 1e8 * std::cos(a), 1e-2);
  EXPECT_NEAR(e.fy_i, 1e8 * std::sin(a), 1e-2);
  EXPECT_NEAR(e.T_i, -(2.0e10 / 96.0) * 0.02, 1e-4);
}

TEST(BeamLaw, ForcesAreMinusGradientOfEnergy) {
  BeamConst c = golden_beam();
  Rng rng(7, Stream::test_velocities);
  for (int trial = 0; trial < 200; ++trial) {
    c.alpha0 = rng.uniform(-3.0, 3.0);
    c.phi_i0 = rng.uniform(-1.0, 1.0);
    c.phi_j0 = rng.uniform(-1.0, 1.0);
    const double L = 1.0 + rng.uniform(-0.03, 0.03), a = c.alpha0 + rng.uniform(-0.05, 0.05);
    Dofs d{rng.uniform(-5, 5), rng.uniform(-5, 5), c.phi_i0 + rng.uniform(-0.06, 0.06), 0, 0,
           c.phi_j0 + rng.uniform(-0.06, 0.06)};
    d.xj = d.xi + L * std::cos(a);
    d.yj = d.yi + L * std::sin(a);
    const BeamEval e = eval_beam(d.xj - d.xi, d.yj - d.yi, d.pi, d.pj, c);
    const double analytic[6] = {e.fx_i, e.fy_i, e.T_i, -e.fx_i, -e.fy_i, e.T_j};
    double* dof[6] = {&d.xi, &d.yi, &d.pi, &d.xj, &d.yj, &d.pj};
    double fscale = 0.0;
    for (double v : analytic) fscale = std::max(fscale, std::fabs(v));
    for (int k = 0; k < 6; ++k) {
      const double h = 1e-7, x0 = *dof[k];
      *dof[k] = x0 + h;
      const double up = energy(d, c);
      *dof[k] = x0 - h;
      const double um = energy(d, c);
      *dof[k] = x0;
      const double fd = -(up - um) / (2 * h);
      EXPECT_NEAR(analytic[k], fd, 1e-6 * fscale) << "trial " << trial << " dof " << k;
    }
  }
}

TEST(BeamLaw, NetForceAndTorqueVanish) {
  BeamConst c = golden_beam();
  Rng rng(11, Stream::test_velocities);
  for (int trial = 0; trial < 200; ++trial) {
    c.alpha0 = rng.uniform(-3.0, 3.0);
    const double xi = rng.uniform(-10, 10), yi = rng.uniform(-10, 10);
    const double L = 1.0 + rng.uniform(-0.05, 0.05), a = c.alpha0 + rng.uniform(-0.1, 0.1);
    const double xj = xi + L * std::cos(a), yj = yi + L * std::sin(a);
    const BeamEval e = eval_beam(xj - xi, yj - yi, rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), c);
    // F_j = -F_i by construction; the torque about the origin must vanish too.
    const double torque = (xi * e.fy_i - yi * e.fx_i) + (xj * -e.fy_i - yj * -e.fx_i) + e.T_i + e.T_j;
    const double scale = std::fabs(e.T_i) + std::fabs(e.T_j) + 10.0 * std::hypot(e.fx_i, e.fy_i);
    EXPECT_NEAR(torque, 0.0, 1e-12 * scale);
  }
}

TEST(BeamLaw, RotationsAreWrappedAndRigidMotionIsFree) {
  // A rigid rotation of the whole beam by any angle, even several turns, stores no energy.
  BeamConst c = golden_beam();
  for (double turn : {0.3, 3.0, -7.5, 20.0}) {
    const BeamEval e = eval_beam(std::cos(turn), std::sin(turn), turn, turn, c);
    EXPECT_NEAR(e.U, 0.0, 1e-12 * c.k_a);
    EXPECT_NEAR(e.theta_i, 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(wrap_angle(std::numbers::pi), std::numbers::pi);
  EXPECT_DOUBLE_EQ(wrap_angle(-std::numbers::pi), std::numbers::pi);
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-15);
}

}  // namespace
}  // namespace fragsim
