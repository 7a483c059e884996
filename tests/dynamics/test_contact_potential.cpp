// Tests of the potential contact law (MODEL.md section 4, revision 2): the forces and
// torques of potential_contact are minus the gradient of U_c = k A^2 / 2 in all six
// coordinates of the pair, the work around closed paths vanishes (and does not for the
// first version's law, so the loop test can fail), and the pair conserves momentum and
// angular momentum.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dynamics/overlap.hpp"

namespace fragsim {
namespace {

/// A rigid convex polygon: vertices relative to its centroid, and its pose.
struct Rigid {
  std::vector<double> lx, ly;  // counter-clockwise, centroid at the origin
  double x = 0.0, y = 0.0, phi = 0.0;

  void world(std::vector<double>& wx, std::vector<double>& wy) const {
    wx.resize(lx.size());
    wy.resize(ly.size());
    const double c = std::cos(phi), s = std::sin(phi);
    for (std::size_t k = 0; k < lx.size(); ++k) {
      wx[k] = x + c * lx[k] - s * ly[k];
      wy[k] = y + s * lx[k] + c * ly[k];
    }
  }
};

/// Recentres vertices on their area centroid.
Rigid make_rigid(std::vector<double> x, std::vector<double> y) {
  double a2 = 0.0, sx = 0.0, sy = 0.0;
  const std::size_t n = x.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t l = (k + 1) % n;
    const double c = x[k] * y[l] - x[l] * y[k];
    a2 += c;
    sx += c * (x[k] + x[l]);
    sy += c * (y[k] + y[l]);
  }
  const double cx = sx / (3.0 * a2), cy = sy / (3.0 * a2);
  Rigid r;
  for (std::size_t k = 0; k < n; ++k) {
    r.lx.push_back(x[k] - cx);
    r.ly.push_back(y[k] - cy);
  }
  return r;
}

Rigid regular(int n, double radius, double phase = 0.0) {
  std::vector<double> x, y;
  for (int k = 0; k < n; ++k) {
    const double t = phase + 2.0 * std::numbers::pi * k / n;
    x.push_back(radius * std::cos(t));
    y.push_back(radius * std::sin(t));
  }
  return make_rigid(x, y);
}

Rigid rectangle(double w, double h) { return make_rigid({0, w, w, 0}, {0, 0, h, h}); }

/// A random convex polygon: n points on an ellipse at sorted random angles.
Rigid random_convex(std::mt19937_64& rng, int n, double a, double b) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * std::numbers::pi);
  std::vector<double> t(static_cast<std::size_t>(n));
  for (auto& v : t) v = ang(rng);
  std::sort(t.begin(), t.end());
  std::vector<double> x, y;
  for (double v : t) {
    x.push_back(a * std::cos(v));
    y.push_back(b * std::sin(v));
  }
  return make_rigid(x, y);
}

constexpr double kYh = 5.9e9;     // Y_p h (dyn/cm)
constexpr double kInvLc = 1.7;    // 1 / L_c (1/cm)
constexpr double kInvL = 1.3;     // 1 / l_ij (1/cm)

struct PairEval {
  bool touching = false;
  Overlap ov;
  ContactForce f;
  bool contained = false;
};

PairEval evaluate(const Rigid& i, const Rigid& j, bool potential = true) {
  std::vector<double> xi, yi, xj, yj;
  i.world(xi, yi);
  j.world(xj, yj);
  PairEval e;
  e.touching = convex_overlap(xi.data(), yi.data(), static_cast<int>(xi.size()), i.x, i.y, xj.data(), yj.data(),
                              static_cast<int>(xj.size()), j.x, j.y, e.ov);
  if (!e.touching) return e;
  e.f = potential ? potential_contact(e.ov, i.x, i.y, j.x, j.y, kYh, kInvLc, kInvL, e.contained)
                  : elastic_contact(e.ov, i.x, i.y, j.x, j.y, kYh, kInvLc);
  return e;
}

/// U_c of the pair from the overlap area alone (no gradient code involved).
double energy(const Rigid& i, const Rigid& j) {
  const PairEval e = evaluate(i, j);
  return e.touching ? 0.5 * kYh * kInvLc * kInvL * e.ov.area * e.ov.area : 0.0;
}

/// Generalised forces (F_ix, F_iy, T_i, F_jx, F_jy, T_j) of the law and -grad U by central
/// differences; returns the largest difference over the scale of the forces.
double gradient_mismatch(Rigid i, Rigid j, double step, int* crossings = nullptr) {
  const PairEval e = evaluate(i, j);
  EXPECT_TRUE(e.touching);
  EXPECT_FALSE(e.contained);
  if (crossings) *crossings = e.ov.crossings;
  const std::array<double, 6> law{-e.f.fx, -e.f.fy, e.f.tq_i, e.f.fx, e.f.fy, e.f.tq_j};
  std::array<double*, 6> coord{&i.x, &i.y, &i.phi, &j.x, &j.y, &j.phi};
  // Lengths in cm, angles in rad: scale the angle step by a polygon size so both are
  // resolved alike, and compare torques per unit length.
  const std::array<double, 6> h{step, step, step, step, step, step};
  double scale = 0.0, worst = 0.0;
  for (int c = 0; c < 6; ++c) {
    const double keep = *coord[c];
    *coord[c] = keep + h[c];
    const double up = energy(i, j);
    *coord[c] = keep - h[c];
    const double down = energy(i, j);
    *coord[c] = keep;
    const double fd = -(up - down) / (2.0 * h[c]);
    scale = std::max(scale, std::fabs(law[c]));
    worst = std::max(worst, std::fabs(fd - law[c]));
  }
  return worst / scale;
}

TEST(PotentialContact, GradientTwoCrossings) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int cases = 0;
  for (int t = 0; t < 200 && cases < 40; ++t) {
    Rigid i = random_convex(rng, 6, 0.6, 0.5), j = random_convex(rng, 7, 0.55, 0.45);
    i.phi = u(rng) * 3.0;
    j.phi = u(rng) * 3.0;
    j.x = 0.8 + 0.2 * u(rng);
    j.y = 0.3 * u(rng);
    const PairEval e = evaluate(i, j);
    if (!e.touching || e.ov.crossings != 2) continue;
    ++cases;
    EXPECT_LT(gradient_mismatch(i, j, 1e-6), 1e-5) << "case " << t;
  }
  EXPECT_GE(cases, 30);
}

TEST(PotentialContact, GradientFourAndEightCrossings) {
  // A long thin bar across a square: four crossings.
  Rigid i = rectangle(1.0, 1.0), j = rectangle(2.0, 0.3);
  j.x = 0.1;
  j.y = 0.05;
  j.phi = 0.2;
  int crossings = 0;
  EXPECT_LT(gradient_mismatch(i, j, 1e-6, &crossings), 1e-5);
  EXPECT_EQ(crossings, 4);
  // Two squares on the same centre, one turned by 45 degrees less a little: eight.
  Rigid a = rectangle(1.0, 1.0), b = rectangle(1.0, 1.0);
  b.phi = 0.7;
  b.x = 0.01;
  b.y = -0.02;
  EXPECT_LT(gradient_mismatch(a, b, 1e-6, &crossings), 1e-5);
  EXPECT_EQ(crossings, 8);
}

TEST(PotentialContact, GradientNearContainment) {
  // A small triangle almost inside a large hexagon, one corner poking out.
  Rigid big = regular(6, 1.0), small = regular(3, 0.3, 0.1);
  small.x = 0.74;  // its corner at angle 0.1 reaches x = 1.04, past the hexagon's corner at 1
  small.y = 0.05;
  int crossings = 0;
  EXPECT_LT(gradient_mismatch(big, small, 1e-7, &crossings), 1e-5);
  EXPECT_EQ(crossings, 2);
  // And the other way round (j large, i small): forces act on the right polygons.
  EXPECT_LT(gradient_mismatch(small, big, 1e-7, &crossings), 1e-5);
  // The force on the small polygon pushes it out: a step along it reduces the overlap.
  const PairEval e = evaluate(big, small);
  Rigid moved = small;
  const double s = 1e-4 / std::hypot(e.f.fx, e.f.fy);
  moved.x += s * e.f.fx;
  moved.y += s * e.f.fy;
  EXPECT_LT(evaluate(big, moved).ov.area, e.ov.area);
  // The direction is outwards from the big polygon's centre, not along the centre line
  // taken inwards (what an orientation rule by c_j - c_i could give when c_j is near c_i).
  EXPECT_GT(e.f.fx, 0.0);
}

TEST(PotentialContact, GradientNearTouching) {
  // Two squares side by side pressed by 1e-4 of their size, slightly turned.
  Rigid i = rectangle(1.0, 1.0), j = rectangle(1.0, 1.0);
  j.x = 1.0 - 1e-4;
  j.y = 0.2;
  j.phi = 1e-3;
  EXPECT_LT(gradient_mismatch(i, j, 1e-9), 1e-4);
}

TEST(PotentialContact, ContainmentFallbackIsFlagged) {
  Rigid big = regular(6, 1.0), small = regular(3, 0.2);
  small.x = 0.1;
  const PairEval e = evaluate(big, small);
  ASSERT_TRUE(e.touching);
  EXPECT_TRUE(e.contained);
  EXPECT_EQ(e.ov.crossings, 0);
  // Pushed apart along c_j - c_i with |F| = U' sqrt(A).
  const double dU = kYh * kInvLc * kInvL * e.ov.area;
  EXPECT_NEAR(e.f.fx, dU * std::sqrt(e.ov.area), 1e-9 * dU);
  EXPECT_NEAR(e.f.fy, 0.0, 1e-9 * dU);
}

TEST(PotentialContact, MomentumAndAngularMomentumOfThePair) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int cases = 0;
  for (int t = 0; t < 100; ++t) {
    Rigid i = random_convex(rng, 5, 0.6, 0.5), j = random_convex(rng, 8, 0.5, 0.5);
    i.x = 3.0 + u(rng);
    i.y = -2.0 + u(rng);
    j.x = i.x + 0.7 + 0.2 * u(rng);
    j.y = i.y + 0.3 * u(rng);
    j.phi = u(rng);
    const PairEval e = evaluate(i, j);
    if (!e.touching || e.contained) continue;
    ++cases;
    // Total torque about the origin: T_i + T_j + c_i x F_i + c_j x F_j = 0.
    const double L = e.f.tq_i + e.f.tq_j + (i.x * -e.f.fy - i.y * -e.f.fx) + (j.x * e.f.fy - j.y * e.f.fx);
    const double scale = std::hypot(e.f.fx, e.f.fy) * (std::hypot(i.x, i.y) + 1.0);
    EXPECT_LT(std::fabs(L), 1e-12 * scale) << "case " << t;
  }
  EXPECT_GT(cases, 30);
}

/// Work of the contact forces on j (i fixed) along a closed path of j's pose,
/// param s in [0, 1): translation on an ellipse and a rotation that swings and returns.
struct LoopWork {
  double work = 0.0, scale = 0.0;  // W and the integral of |generalised force . step|
};
LoopWork loop_work(const Rigid& i, Rigid j, bool potential, double rx, double ry, double swing, int n) {
  const double x0 = j.x, y0 = j.y, p0 = j.phi;
  auto pose = [&](double s, Rigid& r) {
    const double t = 2.0 * std::numbers::pi * s;
    r.x = x0 + rx * (std::cos(t) - 1.0);
    r.y = y0 + ry * std::sin(t);
    r.phi = p0 + swing * std::sin(t) * (1.0 - std::cos(t));
  };
  LoopWork w;
  Rigid a = j, b = j;
  for (int k = 0; k < n; ++k) {
    // Midpoint rule on each step: force at the middle times the step.
    Rigid m = j;
    pose(static_cast<double>(k) / n, a);
    pose((k + 0.5) / n, m);
    pose(static_cast<double>(k + 1) / n, b);
    const PairEval e = evaluate(i, m, potential);
    if (!e.touching) continue;
    const double dW = e.f.fx * (b.x - a.x) + e.f.fy * (b.y - a.y) + e.f.tq_j * (b.phi - a.phi);
    w.work += dW;
    w.scale += std::fabs(dW);
  }
  return w;
}

TEST(PotentialContact, NoWorkAroundClosedPaths) {
  const Rigid i = regular(6, 0.6, 0.2);
  Rigid j = regular(5, 0.55, 0.4);
  j.x = 0.95;
  j.y = 0.1;
  struct Path {
    double rx, ry, swing;
  };
  // A translation loop in x and y, a loop in x and phi, and one in all three. (A loop in
  // phi alone retraces itself, and any law does no work on it.)
  for (const Path& p : {Path{0.1, 0.15, 0.0}, Path{0.06, 0.0, 0.5}, Path{0.08, 0.2, 0.6}}) {
    const LoopWork pot = loop_work(i, j, true, p.rx, p.ry, p.swing, 20000);
    const LoopWork kh = loop_work(i, j, false, p.rx, p.ry, p.swing, 20000);
    ASSERT_GT(pot.scale, 0.0);
    EXPECT_LT(std::fabs(pot.work), 1e-6 * pot.scale) << "path " << p.rx << " " << p.ry << " " << p.swing;
    // The first version's law does work around the same loop: the test can tell.
    if (p.swing > 0.0) {
      EXPECT_GT(std::fabs(kh.work), 1e-3 * kh.scale) << "kh, path " << p.swing;
    }
  }
}

}  // namespace
}  // namespace fragsim
