// The contact law as the World applies it (MODEL.md section 4): the pair's length scales
// 1 / L_c = (1/r_i + 1/r_j) / 2 with r_k = sqrt(A_k / pi), l_ij = the shared edge floored at
// l_0 / 4 or l_0 = the mean shared edge, and Coulomb friction bounded by mu F_n. Hand-made
// scenes of rectangles whose overlaps and gradients are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

TEST(ContactInWorld, LengthScalesOfThePair) {
  // Body A: two 0.7 x 0.5 cm cells (one beam, w = 0.5); body C: two 0.7 x 0.05 cm cells far
  // away (one beam, w = 0.05); body B: one free 0.4 cm square. l_0 = (0.5 + 0.05) / 2 = 0.275;
  // A's pair has l = 0.5, C's has l = max(0.05, l_0 / 4 = 0.06875) = 0.06875, any other pair l_0.
  const BodyGeometry a = scenes::rect_row(2, 0.7, 0.5), c = scenes::rect_row(2, 0.7, 0.05);
  const BodyGeometry b = scenes::square_row(1, 0.4);
  // B's left face 0.025 cm inside A's right cell, its height [0.05, 0.45] inside A's [0, 0.5]:
  // the overlap is the rectangle [1.375, 1.4] x [0.05, 0.45], A = 0.025 * 0.4 = 0.01 cm^2.
  const BodyPlacement p[] = {{&a, {0.0, 0.0}, {0.0, 0.0}}, {&b, {1.375, 0.05}, {0.0, 0.0}}, {&c, {0.0, 10.0}, {0.0, 0.0}}};
  const MaterialDef m = scenes::scaled_material();
  World w(p, m);
  EXPECT_NEAR(w.contact.l_0, 0.275, 1e-15);
  EXPECT_NEAR(w.inv_l(0, 1), 1.0 / 0.5, 1e-12);
  EXPECT_NEAR(w.inv_l(3, 4), 1.0 / 0.06875, 1e-12);
  EXPECT_NEAR(w.inv_l(1, 2), 1.0 / 0.275, 1e-12);
  EXPECT_NEAR(w.inv_l(0, 3), 1.0 / 0.275, 1e-12);
  w.compute_forces();
  ASSERT_EQ(w.contacts.size(), 1u);
  EXPECT_EQ(w.contacts[0], (std::pair<std::uint32_t, std::uint32_t>{1, 2}));
  // r_i = sqrt(0.35 / pi) (A's cell), r_j = sqrt(0.16 / pi) (B): 1 / L_c = (1/r_i + 1/r_j) / 2,
  // U_c = Y_p h A^2 / (2 L_c l_0) with Y_p h = 4e9 * 0.3 = 1.2e9 dyn/cm.
  const double r_i = std::sqrt(0.35 / std::numbers::pi), r_j = std::sqrt(0.16 / std::numbers::pi);
  const double inv_Lc = 0.5 * (1.0 / r_i + 1.0 / r_j);
  const double A = 0.01, yh = 1.2e9, l = 0.275;
  const double U = yh * A * A * inv_Lc / (2.0 * l);
  EXPECT_NEAR(w.U_contacts, U, 1e-9 * U);
  // dA/dx_j = -0.4 (B moving right leaves A's cell), dA/dy_j = 0: the force on B is
  // U_c' 0.4 along +x with U_c' = Y_p h A / (L_c l_0); A's cell gets the opposite. Both act
  // along the line through the centroids (y = 0.25): no torque.
  const double F = yh * A * inv_Lc / l * 0.4;
  EXPECT_NEAR(w.poly.fx[2], F, 1e-9 * F);
  EXPECT_NEAR(w.poly.fy[2], 0.0, 1e-9 * F);
  EXPECT_NEAR(w.poly.fx[1], -F, 1e-9 * F);
  EXPECT_NEAR(w.poly.tq[2], 0.0, 1e-9 * F);
  EXPECT_NEAR(w.poly.tq[1], 0.0, 1e-9 * F);
  EXPECT_EQ(w.poly.fx[0], 0.0);  // the beam is at rest and cell 0 touches nothing
}

/// Two free squares, i of side 0.5 cm at the origin, j of side 0.3 cm at (0.49, 0.1): j's left
/// face 0.01 cm inside i, over the height [0.1, 0.4] inside i's [0, 0.5]. j moves with
/// (vn, vt) relative to i (vn < 0: approaching). The elastic force on j is along +x (normal),
/// friction along y.
struct SlidingPair {
  double fx = 0.0, fy = 0.0, elastic = 0.0;
};
SlidingPair sliding_pair(double mu, double gamma_n, double vn, double vt) {
  static const BodyGeometry big = scenes::square_row(1, 0.5), small = scenes::square_row(1, 0.3);
  MaterialDef m = scenes::scaled_material();
  m.mu = mu;
  m.gamma_n = gamma_n;
  const BodyPlacement p[] = {{&big, {0.0, 0.0}, {0.0, 0.0}}, {&small, {0.49, 0.1}, {vn, vt}}};
  World w(p, m);
  w.set_dt(0.1 * w.dt_estimate());
  w.compute_forces();
  SlidingPair r;
  r.fx = w.poly.fx[1];
  r.fy = w.poly.fy[1];
  // The elastic part alone, by hand: A = 0.01 * 0.3, dA/dx_j = -0.3, F = Y_p h A / (L_c l_0) * 0.3
  // with 1 / L_c = (1 / r_i + 1 / r_j) / 2, r = sqrt(A_k / pi), and l_0 = 1 cm (no beams, no
  // mean shared edge).
  const double A = 0.003;
  const double inv_Lc = 0.5 * (1.0 / std::sqrt(0.25 / std::numbers::pi) + 1.0 / std::sqrt(0.09 / std::numbers::pi));
  r.elastic = 1.2e9 * A * inv_Lc / 1.0 * 0.3;
  EXPECT_EQ(w.contacts.size(), 1u);
  return r;
}

TEST(ContactInWorld, FrictionIsBoundedByMuTimesTheNormalForce) {
  const double mu = 0.3;
  // Without friction and damping the force on j is the elastic one, along the normal.
  const SlidingPair e = sliding_pair(0.0, 0.0, 0.0, 500.0);
  EXPECT_NEAR(e.fx, e.elastic, 1e-9 * e.elastic);
  EXPECT_NEAR(e.fy, 0.0, 1e-12 * e.elastic);
  // Slipping fast (far above v_slip = 1 cm/s): full Coulomb friction mu F_n, against the slip.
  for (const double vt : {500.0, -2000.0, 1e5}) {
    const SlidingPair s = sliding_pair(mu, 0.0, 0.0, vt);
    EXPECT_NEAR(s.fx, e.elastic, 1e-9 * e.elastic) << vt;
    EXPECT_NEAR(std::fabs(s.fy), mu * s.fx, 1e-12 * s.fx) << vt;
    EXPECT_LT(s.fy * vt, 0.0) << vt;
  }
  // At any slip speed, slow (regularised, viscous) or fast, |F_t| <= mu F_n, against the slip.
  for (const double vt : {1e-3, 0.1, 0.7, 3.0, 30.0, 300.0, 3e3, 3e4}) {
    const SlidingPair s = sliding_pair(mu, 0.0, 0.0, vt);
    EXPECT_LE(std::fabs(s.fy), mu * s.fx * (1.0 + 1e-12)) << vt;
    EXPECT_LT(s.fy, 0.0) << vt;
  }
  // Approaching with normal damping: F_n is the whole normal force, elastic plus damping,
  // and the friction of a fast slip is mu times it.
  const SlidingPair d = sliding_pair(mu, 2e4, -50.0, 1e4);
  EXPECT_GT(d.fx, e.elastic * (1.0 + 1e-9));
  EXPECT_NEAR(std::fabs(d.fy), mu * d.fx, 1e-12 * d.fx);
}

}  // namespace
}  // namespace fragsim
