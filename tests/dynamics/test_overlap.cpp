// Tests of the contact narrow phase (MODEL.md section 4): convex_overlap and
// elastic_contact, against hand-computed cases and an independent brute-force
// intersection.
#include "dynamics/overlap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace fragsim {
namespace {

struct Poly {
  std::vector<double> x, y;
  double cx = 0.0, cy = 0.0;  // area centroid
  [[nodiscard]] int n() const { return static_cast<int>(x.size()); }
};

double poly_area(const Poly& p) {
  double a2 = 0.0;
  for (int k = 0; k < p.n(); ++k) {
    const int l = (k + 1) % p.n();
    a2 += p.x[k] * p.y[l] - p.x[l] * p.y[k];
  }
  return 0.5 * a2;
}

void set_centroid(Poly& p) {
  double a2 = 0.0, sx = 0.0, sy = 0.0;
  for (int k = 0; k < p.n(); ++k) {
    const int l = (k + 1) % p.n();
    const double c = p.x[k] * p.y[l] - p.x[l] * p.y[k];
    a2 += c;
    sx += c * (p.x[k] + p.x[l]);
    sy += c * (p.y[k] + p.y[l]);
  }
  p.cx = sx / (3.0 * a2);
  p.cy = sy / (3.0 * a2);
}

Poly make_poly(std::vector<double> x, std::vector<double> y) {
  Poly p;
  p.x = std::move(x);
  p.y = std::move(y);
  set_centroid(p);
  return p;
}

// Axis-aligned rectangle [x0, x1] x [y0, y1], counter-clockwise.
Poly rect(double x0, double y0, double x1, double y1) {
  return make_poly({x0, x1, x1, x0}, {y0, y0, y1, y1});
}

// Regular n-gon of circumradius r centred at (cx, cy), first vertex at angle phi.
Poly regular(int n, double r, double cx, double cy, double phi = 0.0) {
  Poly p;
  for (int k = 0; k < n; ++k) {
    const double t = phi + 2.0 * std::numbers::pi * k / n;
    p.x.push_back(cx + r * std::cos(t));
    p.y.push_back(cy + r * std::sin(t));
  }
  set_centroid(p);
  return p;
}

bool overlap(const Poly& i, const Poly& j, Overlap& ov) {
  return convex_overlap(i.x.data(), i.y.data(), i.n(), i.cx, i.cy, j.x.data(), j.y.data(), j.n(),
                        j.cx, j.cy, ov);
}

// ---- Independent brute force: the intersection polygon's vertices are the
// vertices of each polygon inside the other plus the proper edge-edge crossings;
// sort them by angle around their mean and apply the shoelace formula.

bool inside(const Poly& p, double x, double y) {
  for (int k = 0; k < p.n(); ++k) {
    const int l = (k + 1) % p.n();
    const double c = (p.x[l] - p.x[k]) * (y - p.y[k]) - (p.y[l] - p.y[k]) * (x - p.x[k]);
    if (c < 0.0) return false;
  }
  return true;
}

struct Reference {
  double area = 0.0, cx = 0.0, cy = 0.0;
  std::vector<double> crossx, crossy;  // proper crossings of the two boundaries
};

Reference brute_force(const Poly& a, const Poly& b) {
  Reference r;
  std::vector<double> px, py;
  for (int k = 0; k < a.n(); ++k)
    if (inside(b, a.x[k], a.y[k])) px.push_back(a.x[k]), py.push_back(a.y[k]);
  for (int k = 0; k < b.n(); ++k)
    if (inside(a, b.x[k], b.y[k])) px.push_back(b.x[k]), py.push_back(b.y[k]);
  for (int k = 0; k < a.n(); ++k) {
    const int k1 = (k + 1) % a.n();
    const double ex = a.x[k1] - a.x[k], ey = a.y[k1] - a.y[k];
    for (int m = 0; m < b.n(); ++m) {
      const int m1 = (m + 1) % b.n();
      const double fx = b.x[m1] - b.x[m], fy = b.y[m1] - b.y[m];
      const double den = ex * fy - ey * fx;
      if (den == 0.0) continue;
      const double gx = b.x[m] - a.x[k], gy = b.y[m] - a.y[k];
      const double t = (gx * fy - gy * fx) / den;
      const double u = (gx * ey - gy * ex) / den;
      if (t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0) {
        px.push_back(a.x[k] + t * ex);
        py.push_back(a.y[k] + t * ey);
        r.crossx.push_back(px.back());
        r.crossy.push_back(py.back());
      }
    }
  }
  const int n = static_cast<int>(px.size());
  if (n < 3) return r;
  double mx = 0.0, my = 0.0;
  for (int k = 0; k < n; ++k) mx += px[k], my += py[k];
  mx /= n;
  my /= n;
  std::vector<int> idx(n);
  for (int k = 0; k < n; ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(), [&](int u, int v) {
    return std::atan2(py[u] - my, px[u] - mx) < std::atan2(py[v] - my, px[v] - mx);
  });
  Poly q;  // relative to the mean point, for accuracy away from the origin
  for (int k : idx) q.x.push_back(px[k] - mx), q.y.push_back(py[k] - my);
  r.area = poly_area(q);
  if (r.area > 0.0) {
    set_centroid(q);
    r.cx = mx + q.cx;
    r.cy = my + q.cy;
  }
  return r;
}

// Random convex polygon: n points at random angles on a circle, sorted.
Poly random_poly(std::mt19937_64& rng, int n, double r, double cx, double cy) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * std::numbers::pi);
  std::vector<double> t(n);
  for (auto& v : t) v = ang(rng);
  std::sort(t.begin(), t.end());
  Poly p;
  for (double v : t) {
    p.x.push_back(cx + r * std::cos(v));
    p.y.push_back(cy + r * std::sin(v));
  }
  set_centroid(p);
  return p;
}

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// ---------------------------------------------------------------------------

TEST(ConvexOverlap, SquaresSideBySide) {
  const double d = 0.125;
  const Poly i = rect(0.0, 0.0, 1.0, 1.0);
  const Poly j = rect(1.0 - d, 0.0, 2.0 - d, 1.0);
  Overlap ov;
  ASSERT_TRUE(overlap(i, j, ov));
  EXPECT_NEAR(ov.area, d, 1e-15);
  EXPECT_NEAR(ov.cx, 1.0 - d / 2, 1e-15);
  EXPECT_NEAR(ov.cy, 0.5, 1e-15);
  EXPECT_NEAR(ov.nx, 1.0, 1e-15);
  EXPECT_NEAR(ov.ny, 0.0, 1e-15);
  EXPECT_NEAR(ov.chord, 1.0, 1e-15);
  EXPECT_NEAR(ov.delta, d, 1e-15);

  const double yh = 3.0e9, inv_Lc = 1.7;
  const ContactForce f = elastic_contact(ov, i.cx, i.cy, j.cx, j.cy, yh, inv_Lc);
  EXPECT_NEAR(f.fn, yh * d * inv_Lc, 1e-6);
  EXPECT_GT(f.fx, 0.0);  // j is pushed away from i, along +x
  EXPECT_NEAR(f.fx, yh * d * inv_Lc, 1e-6);
  EXPECT_NEAR(f.fy, 0.0, 1e-6);
  EXPECT_NEAR(f.tq_i, 0.0, 1e-6);  // centred: the force passes through both centroids
  EXPECT_NEAR(f.tq_j, 0.0, 1e-6);
  EXPECT_NEAR(f.energy, 0.5 * f.fn * d, 1e-6);
}

TEST(ConvexOverlap, OffsetStripTorque) {
  // j is a tall rectangle whose centroid sits 0.5 above the overlap strip; the
  // +x force on j acts below its centroid: counter-clockwise torque +0.5 F_n.
  const double d = 0.25;
  const Poly i = rect(0.0, 0.0, 1.0, 1.0);         // c_i = (0.5, 0.5)
  const Poly j = rect(1.0 - d, -1.0, 2.0 - d, 3.0); // c_j = (1.5 - d, 1)
  Overlap ov;
  ASSERT_TRUE(overlap(i, j, ov));
  EXPECT_NEAR(ov.area, d, 1e-15);
  EXPECT_NEAR(ov.cx, 1.0 - d / 2, 1e-15);
  EXPECT_NEAR(ov.cy, 0.5, 1e-15);
  EXPECT_NEAR(ov.nx, 1.0, 1e-15);
  EXPECT_NEAR(ov.ny, 0.0, 1e-15);
  EXPECT_NEAR(ov.chord, 1.0, 1e-15);
  EXPECT_NEAR(ov.delta, d, 1e-15);
  const ContactForce f = elastic_contact(ov, i.cx, i.cy, j.cx, j.cy, 2.0, 0.5);
  EXPECT_NEAR(f.fn, d, 1e-15);
  EXPECT_NEAR(f.tq_j, 0.5 * d, 1e-15);
  EXPECT_NEAR(f.tq_i, 0.0, 1e-15);

  // Swapped roles: now i is the tall one; the -x force on i acts below its
  // centroid: torque (0, -0.5) x (-F_n, 0) = -0.5 F_n.
  Overlap sw;
  ASSERT_TRUE(overlap(j, i, sw));
  const ContactForce g = elastic_contact(sw, j.cx, j.cy, i.cx, i.cy, 2.0, 0.5);
  EXPECT_NEAR(g.fx, -d, 1e-15);
  EXPECT_NEAR(g.tq_i, 0.5 * d, 1e-15);  // same body, same torque
  EXPECT_NEAR(g.tq_j, 0.0, 1e-15);
}

TEST(ConvexOverlap, CornerOverlap) {
  // j shifted by (1 - d, 0.3): overlap [1-d, 1] x [0.3, 1]; the boundaries cross
  // at (1, 0.3) and (1 - d, 1).
  const double d = 0.2, h = 0.7;
  const Poly i = rect(0.0, 0.0, 1.0, 1.0);
  const Poly j = rect(1.0 - d, 0.3, 2.0 - d, 1.3);
  Overlap ov;
  ASSERT_TRUE(overlap(i, j, ov));
  const double L = std::sqrt(d * d + h * h);
  EXPECT_NEAR(ov.area, d * h, 1e-15);
  EXPECT_NEAR(ov.cx, 1.0 - d / 2, 1e-15);
  EXPECT_NEAR(ov.cy, 0.65, 1e-15);
  EXPECT_NEAR(ov.chord, L, 1e-15);
  EXPECT_NEAR(ov.nx, h / L, 1e-15);
  EXPECT_NEAR(ov.ny, d / L, 1e-15);
  EXPECT_NEAR(ov.delta, d * h / L, 1e-15);
  const ContactForce f = elastic_contact(ov, i.cx, i.cy, j.cx, j.cy, 1.0, 1.0);
  const double fn = d * h, fx = fn * h / L, fy = fn * d / L;
  // C - c_i = (0.5 - d/2, 0.15), F_i = -F; C - c_j = (-0.5 + d/2, -0.15), F_j = F.
  EXPECT_NEAR(f.tq_i, -((0.5 - d / 2) * fy - 0.15 * fx), 1e-15);
  EXPECT_NEAR(f.tq_j, (-0.5 + d / 2) * fy + 0.15 * fx, 1e-15);
  // Numerically: (F_n / L) (-0.4 * 0.2 + 0.15 * 0.7) = +0.0048: the moment of
  // the x component about c_j wins, counter-clockwise.
  EXPECT_GT(f.tq_j, 0.0);
  EXPECT_NEAR(f.tq_j, 0.14 / std::sqrt(0.53) * 0.025, 1e-15);
}

TEST(ConvexOverlap, SwapSymmetry) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Poly i = random_poly(rng, 6, 1.0, 0.0, 0.0);
    const Poly j = random_poly(rng, 6, 1.0, 1.2 * u(rng), 1.2 * u(rng));
    Overlap a, b;
    const bool hit_a = overlap(i, j, a);
    const bool hit_b = overlap(j, i, b);
    ASSERT_EQ(hit_a, hit_b) << "trial " << trial;
    if (!hit_a) continue;
    ++checked;
    EXPECT_NEAR(a.area, b.area, 1e-13);
    EXPECT_NEAR(a.cx, b.cx, 1e-13);
    EXPECT_NEAR(a.cy, b.cy, 1e-13);
    // The two orders compute the crossing points by different intersections,
    // so a short chord carries a relative round-off of about eps / chord into
    // the normal and into delta = area / chord.
    const double tol_n = 1e-12 + (a.chord > 0.0 ? 1e-14 / a.chord : 0.0);
    EXPECT_NEAR(a.nx, -b.nx, tol_n);
    EXPECT_NEAR(a.ny, -b.ny, tol_n);
    EXPECT_NEAR(a.chord, b.chord, 1e-12);
    EXPECT_NEAR(a.delta, b.delta, 1e-12 * (1.0 + a.delta));
    const ContactForce fa = elastic_contact(a, i.cx, i.cy, j.cx, j.cy, 1.0, 1.0);
    const ContactForce fb = elastic_contact(b, j.cx, j.cy, i.cx, i.cy, 1.0, 1.0);
    EXPECT_NEAR(fa.fx, -fb.fx, 1e-12);
    EXPECT_NEAR(fa.fy, -fb.fy, 1e-12);
    EXPECT_NEAR(fa.tq_i, fb.tq_j, 1e-12);
    EXPECT_NEAR(fa.tq_j, fb.tq_i, 1e-12);
  }
  EXPECT_GT(checked, 100);
}

TEST(ConvexOverlap, SeparatedGivesFalse) {
  const Poly i = rect(0.0, 0.0, 1.0, 1.0);
  const Poly j = rect(1.01, 0.2, 2.01, 1.2);  // gap of 0.01 along x
  Overlap ov;
  ov.area = 99.0;
  EXPECT_FALSE(overlap(i, j, ov));
  EXPECT_EQ(ov.area, 0.0);
  EXPECT_FALSE(overlap(j, i, ov));
  // Diagonal gap, where the closest features are corners.
  const Poly h1 = regular(6, 1.0, 0.0, 0.0);
  const Poly h2 = regular(6, 1.0, 2.01, 0.0);  // vertex to vertex, gap 0.01
  EXPECT_FALSE(overlap(h1, h2, ov));
  EXPECT_FALSE(overlap(h2, h1, ov));
}

TEST(ConvexOverlap, SharedEdgeGivesFalse) {
  const Poly i = rect(0.0, 0.0, 1.0, 1.0);
  const Poly j = rect(1.0, 0.0, 2.0, 1.0);
  Overlap ov;
  EXPECT_FALSE(overlap(i, j, ov));
  EXPECT_FALSE(overlap(j, i, ov));
  EXPECT_EQ(ov.area, 0.0);
  // Shared edge that is not the separating axis picked from the centroids: a
  // unit square under a long quadrilateral that shares the square's top edge.
  // The centroid direction is nearly horizontal, so both axes tried are vertical
  // edges that do not separate, and the clipping must find the zero area.
  const Poly sq = rect(0.0, 0.0, 1.0, 1.0);
  const Poly quad = make_poly({0.0, 1.0, 40.0, 0.0}, {1.0, 1.0, 2.0, 2.0});
  EXPECT_FALSE(overlap(sq, quad, ov));
  EXPECT_FALSE(overlap(quad, sq, ov));
  // Corner touching corner.
  const Poly c = rect(1.0, 1.0, 2.0, 2.0);
  EXPECT_FALSE(overlap(i, c, ov));
  EXPECT_FALSE(overlap(c, i, ov));
  // Two hexagons of a honeycomb sharing an edge bitwise: h2 is the neighbour
  // across h1's edge 5 -> 0, whose edge 2 -> 3 is that edge reversed.
  const Poly h1 = regular(6, 1.0, 0.0, 0.0, std::numbers::pi / 6);
  Poly h2 = regular(6, 1.0, std::sqrt(3.0), 0.0, std::numbers::pi / 6);
  h2.x[2] = h1.x[0], h2.y[2] = h1.y[0];
  h2.x[3] = h1.x[5], h2.y[3] = h1.y[5];
  set_centroid(h2);
  EXPECT_FALSE(overlap(h1, h2, ov));
  EXPECT_FALSE(overlap(h2, h1, ov));
}

TEST(ConvexOverlap, RoundOffTouchingGivesFalse) {
  // Neighbours whose shared edge agrees only to round-off, as after rotating
  // each polygon's own vertices into the world frame: the sliver of overlap is
  // below 1e-14 of the polygon area, so there is no contact.
  for (int k = 0; k < 20; ++k) {
    const double phi = 0.1 + 0.3 * k;
    const double c = std::cos(phi), s = std::sin(phi);
    const double r3 = std::sqrt(3.0);
    const Poly h1 = regular(6, 1.0, 5.0, -3.0, std::numbers::pi / 6 + phi);
    const Poly h2 = regular(6, 1.0, 5.0 + r3 * c, -3.0 + r3 * s, std::numbers::pi / 6 + phi);
    Overlap ov;
    EXPECT_FALSE(overlap(h1, h2, ov)) << "k " << k << " area " << ov.area;
    EXPECT_FALSE(overlap(h2, h1, ov)) << "k " << k << " area " << ov.area;
  }
}

TEST(ConvexOverlap, RoundOffTouchingOffAxisGivesFalse) {
  // As above, but the shared edge is not the one the SAT picks for j (the
  // quadrilateral of SharedEdgeGivesFalse, rotated so that the shared vertices
  // differ by round-off): the clip runs on and the area threshold decides.
  const Poly sq = rect(0.0, 0.0, 1.0, 1.0);
  const Poly quad = make_poly({0.0, 1.0, 40.0, 0.0}, {1.0, 1.0, 2.0, 2.0});
  int n_rot = 0;
  for (int k = 0; k < 40; ++k) {
    const double phi = 0.05 + 0.157 * k;
    const double c = std::cos(phi), s = std::sin(phi);
    // One rigid motion, evaluated per body as the simulation does: the body's
    // reference point moved, plus its own vertices relative to that point
    // rotated. Different reference points round the shared vertices differently.
    auto place = [&](const Poly& p, double ox, double oy) {
      Poly q = p;
      const double px = 3.0 + (c * ox - s * oy), py = -2.0 + (s * ox + c * oy);
      for (int m = 0; m < p.n(); ++m) {
        const double x = p.x[m] - ox, y = p.y[m] - oy;
        q.x[m] = px + (c * x - s * y);
        q.y[m] = py + (s * x + c * y);
      }
      set_centroid(q);
      return q;
    };
    const Poly a = place(sq, 0.5, 0.5);
    const Poly b = place(quad, 10.0, 1.5);
    n_rot += (a.x[3] != b.x[0] || a.y[3] != b.y[0]);
    Overlap ov;
    EXPECT_FALSE(overlap(a, b, ov)) << "k " << k << " area " << ov.area;
    EXPECT_FALSE(overlap(b, a, ov)) << "k " << k << " area " << ov.area;
  }
  EXPECT_GT(n_rot, 20);  // the shared vertices do differ by round-off
}

TEST(ConvexOverlap, ThinOverlapThreshold) {
  // The no-contact threshold is 1e-14 of the smaller area: a real but thin
  // overlap is kept (and exact), a round-off sized one is not.
  const Poly i = rect(0.0, 0.0, 1.0, 1.0);
  Overlap ov;
  for (double d : {1e-6, 1e-10, 1e-12}) {
    const Poly j = rect(1.0 - d, 0.0, 2.0 - d, 1.0);
    ASSERT_TRUE(overlap(i, j, ov)) << "d " << d;
    EXPECT_NEAR(ov.area, d, 1e-15) << "d " << d;
    EXPECT_NEAR(ov.nx, 1.0, 1e-15);
    ASSERT_TRUE(overlap(j, i, ov)) << "d " << d;
    EXPECT_NEAR(ov.area, d, 1e-15) << "d " << d;
  }
  for (double d : {1e-15, 2e-16}) {
    const Poly j = rect(1.0 - d, 0.0, 2.0 - d, 1.0);
    EXPECT_FALSE(overlap(i, j, ov)) << "d " << d;
    EXPECT_FALSE(overlap(j, i, ov)) << "d " << d;
  }
  // Rotated and far from the origin, through the clipping rather than the SAT.
  const double c = std::cos(0.3), s = std::sin(0.3);
  auto place = [&](Poly p) {
    for (int k = 0; k < p.n(); ++k) {
      const double x = p.x[k], y = p.y[k];
      p.x[k] = 40.0 + c * x - s * y;
      p.y[k] = -7.0 + s * x + c * y;
    }
    set_centroid(p);
    return p;
  };
  const Poly ir = place(i);
  const Poly jr = place(rect(1.0 - 1e-9, 0.2, 2.0 - 1e-9, 1.2));
  ASSERT_TRUE(overlap(ir, jr, ov));
  EXPECT_NEAR(ov.area, 0.8e-9, 1e-14);
}

TEST(ConvexOverlap, ContainmentIsDegenerate) {
  const Poly big = regular(6, 2.0, 0.0, 0.0);
  const Poly small = regular(4, 0.3, 0.4, 0.3, 0.2);
  Overlap ov;
  ASSERT_TRUE(overlap(big, small, ov));
  const double a = poly_area(small);
  EXPECT_NEAR(ov.area, a, 1e-15);
  EXPECT_NEAR(ov.cx, small.cx, 1e-15);
  EXPECT_NEAR(ov.cy, small.cy, 1e-15);
  const double dn = std::hypot(small.cx - big.cx, small.cy - big.cy);
  EXPECT_NEAR(ov.nx, (small.cx - big.cx) / dn, 1e-15);
  EXPECT_NEAR(ov.ny, (small.cy - big.cy) / dn, 1e-15);
  EXPECT_EQ(ov.chord, 0.0);
  EXPECT_NEAR(ov.delta, std::sqrt(a), 1e-15);
  // The other way round: i inside j.
  ASSERT_TRUE(overlap(small, big, ov));
  EXPECT_NEAR(ov.area, a, 1e-15);
  EXPECT_NEAR(ov.nx, -(small.cx - big.cx) / dn, 1e-15);
  EXPECT_EQ(ov.chord, 0.0);
  EXPECT_NEAR(ov.delta, std::sqrt(a), 1e-15);
  // Concentric: the direction falls back to (1, 0).
  const Poly conc = regular(5, 0.5, big.cx, big.cy);
  Overlap oc;
  ASSERT_TRUE(convex_overlap(big.x.data(), big.y.data(), big.n(), 0.0, 0.0, conc.x.data(),
                             conc.y.data(), conc.n(), 0.0, 0.0, oc));
  EXPECT_EQ(oc.nx, 1.0);
  EXPECT_EQ(oc.ny, 0.0);
}

TEST(ConvexOverlap, MoreThanTwoCrossingsIsDegenerate) {
  // Star of David: triangle and its inverted copy cross in six points.
  const Poly up = regular(3, 1.0, 0.0, 0.0, std::numbers::pi / 2);
  const Poly down = regular(3, 1.0, 0.05, 0.02, -std::numbers::pi / 2);
  Overlap ov;
  ASSERT_TRUE(overlap(up, down, ov));
  const Reference ref = brute_force(up, down);
  ASSERT_EQ(ref.crossx.size(), 6u);
  EXPECT_NEAR(ov.area, ref.area, 1e-14);
  EXPECT_EQ(ov.chord, 0.0);
  EXPECT_NEAR(ov.delta, std::sqrt(ov.area), 1e-15);
  const double dn = std::hypot(down.cx - up.cx, down.cy - up.cy);
  EXPECT_NEAR(ov.nx, (down.cx - up.cx) / dn, 1e-14);
  EXPECT_NEAR(ov.ny, (down.cy - up.cy) / dn, 1e-14);
}

TEST(ConvexOverlap, TriangleHexagonGolden) {
  // Hexagon j of circumradius 1 at the origin with a vertex at (1, 0). The
  // triangle i has its left edge on x = 3/4 and cuts off the hexagon's tip: the
  // hexagon edges x = 1 - |y|/sqrt(3) meet x = 3/4 at y = +-sqrt(3)/4, so
  //   overlap = triangle (3/4, -sqrt3/4), (1, 0), (3/4, sqrt3/4)
  //   area = 1/2 * sqrt3/2 * 1/4 = sqrt3/16,  C = (5/6, 0),
  //   chord = sqrt3/2,  delta = area / chord = 1/8.
  // c_i = (3/2, -1/3), c_j = (0, 0): normal (-1, 0).
  const Poly tri = make_poly({0.75, 3.0, 0.75}, {-2.0, -1.0, 2.0});
  const Poly hex = regular(6, 1.0, 0.0, 0.0);
  ASSERT_NEAR(tri.cx, 1.5, 1e-15);
  ASSERT_NEAR(tri.cy, -1.0 / 3.0, 1e-15);
  const double s3 = std::sqrt(3.0);
  Overlap ov;
  ASSERT_TRUE(convex_overlap(tri.x.data(), tri.y.data(), 3, 1.5, -1.0 / 3.0, hex.x.data(),
                             hex.y.data(), 6, 0.0, 0.0, ov));
  EXPECT_NEAR(ov.area, s3 / 16.0, 1e-15);
  EXPECT_NEAR(ov.cx, 5.0 / 6.0, 1e-15);
  EXPECT_NEAR(ov.cy, 0.0, 1e-15);
  EXPECT_NEAR(ov.nx, -1.0, 1e-15);
  EXPECT_NEAR(ov.ny, 0.0, 1e-15);
  EXPECT_NEAR(ov.chord, s3 / 2.0, 1e-15);
  EXPECT_NEAR(ov.delta, 0.125, 1e-15);
  // yh = 2, 1/L_c = 1/2: F_n = sqrt3/16. F_i = (+F_n, 0) at C; C - c_i =
  // (-2/3, 1/3): tq_i = (-2/3)(0) - (1/3)(F_n) = -F_n/3. C - c_j = (5/6, 0) is
  // parallel to F_j: tq_j = 0. U_c = F_n / 16.
  const ContactForce f = elastic_contact(ov, 1.5, -1.0 / 3.0, 0.0, 0.0, 2.0, 0.5);
  const double fn = s3 / 16.0;
  EXPECT_NEAR(f.fn, fn, 1e-15);
  EXPECT_NEAR(f.fx, -fn, 1e-15);
  EXPECT_NEAR(f.fy, 0.0, 1e-15);
  EXPECT_NEAR(f.tq_i, -fn / 3.0, 1e-15);
  EXPECT_NEAR(f.tq_j, 0.0, 1e-15);
  EXPECT_NEAR(f.energy, fn / 16.0, 1e-15);
}

TEST(ConvexOverlap, RandomAgainstBruteForce) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> nv(3, 10);
  std::uniform_real_distribution<double> rad(0.3, 1.5);
  int n_two = 0, n_degen = 0, n_none = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double ri = rad(rng), rj = rad(rng);
    const Poly i = random_poly(rng, nv(rng), ri, 5.0 * u(rng), 5.0 * u(rng));
    const double reach = ri + rj;
    const Poly j = random_poly(rng, nv(rng), rj, i.cx + reach * u(rng), i.cy + reach * u(rng));
    const Reference ref = brute_force(i, j);
    const double amin = std::min(poly_area(i), poly_area(j));
    Overlap ov;
    const bool hit = overlap(i, j, ov);
    if (ref.area <= 1e-12 * amin) {
      EXPECT_FALSE(hit && ov.area > 1e-12 * amin) << "trial " << trial;
      ++n_none;
      continue;
    }
    ASSERT_TRUE(hit) << "trial " << trial;
    // Round-off scales with the polygon size, not with the overlap: a sliver's
    // centroid is only as good as (size^2 * eps) / area.
    const double size2 = reach * reach;
    EXPECT_NEAR(ov.area, ref.area, 1e-14 * size2) << "trial " << trial;
    const double tol_c = 1e-14 * reach * (1.0 + size2 / ref.area);
    EXPECT_NEAR(ov.cx, ref.cx, tol_c) << "trial " << trial;
    EXPECT_NEAR(ov.cy, ref.cy, tol_c) << "trial " << trial;
    EXPECT_NEAR(std::hypot(ov.nx, ov.ny), 1.0, 1e-14);
    if (ref.crossx.size() == 2) {
      ++n_two;
      const double qx = ref.crossx[1] - ref.crossx[0], qy = ref.crossy[1] - ref.crossy[0];
      const double chord = std::hypot(qx, qy);
      EXPECT_NEAR(ov.chord, chord, 1e-10) << "trial " << trial;
      // Perpendicular to the chord, pointing from i to j.
      EXPECT_NEAR(ov.nx * qx + ov.ny * qy, 0.0, 1e-10 * chord) << "trial " << trial;
      EXPECT_GT(ov.nx * (j.cx - i.cx) + ov.ny * (j.cy - i.cy), 0.0) << "trial " << trial;
      EXPECT_NEAR(ov.delta, ref.area / chord, 1e-10 * (1.0 + ref.area / chord))
          << "trial " << trial;
    } else {
      ++n_degen;
      EXPECT_EQ(ov.chord, 0.0) << "trial " << trial << " crossings " << ref.crossx.size();
      const double dn = std::hypot(j.cx - i.cx, j.cy - i.cy);
      EXPECT_NEAR(ov.nx, (j.cx - i.cx) / dn, 1e-14) << "trial " << trial;
      EXPECT_NEAR(ov.ny, (j.cy - i.cy) / dn, 1e-14) << "trial " << trial;
      EXPECT_NEAR(ov.delta, std::sqrt(ov.area), 1e-15) << "trial " << trial;
    }
  }
  // The sample exercises every branch.
  EXPECT_GT(n_two, 500);
  EXPECT_GT(n_degen, 50);
  EXPECT_GT(n_none, 200);
}

TEST(ConvexOverlap, MonteCarloArea) {
  // A second, fully independent check of the area and centroid: uniform points
  // in the bounding box counted inside both polygons.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Poly i = random_poly(rng, 7, 1.0, 0.0, 0.0);
  const Poly j = random_poly(rng, 6, 0.8, 0.9, 0.4);
  Overlap ov;
  ASSERT_TRUE(overlap(i, j, ov));
  const double x0 = -1.0, x1 = 1.0, y0 = -1.0, y1 = 1.0;  // i lies in its circle's box
  const int N = 2000000;
  int hits = 0;
  double sx = 0.0, sy = 0.0;
  for (int k = 0; k < N; ++k) {
    const double x = x0 + (x1 - x0) * u(rng), y = y0 + (y1 - y0) * u(rng);
    if (inside(i, x, y) && inside(j, x, y)) ++hits, sx += x, sy += y;
  }
  const double box = (x1 - x0) * (y1 - y0);
  const double p = static_cast<double>(hits) / N;
  const double mc = box * p;
  const double sigma = box * std::sqrt(p * (1.0 - p) / N);
  EXPECT_NEAR(ov.area, mc, 5.0 * sigma);
  EXPECT_NEAR(ov.cx, sx / hits, 5e-3);
  EXPECT_NEAR(ov.cy, sy / hits, 5e-3);
}

TEST(ElasticContact, ForceAndTorqueBalance) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    // Far from the origin, so that the lever arms are large.
    const Poly i = random_poly(rng, 6, 1.0, 30.0 + u(rng), -20.0 + u(rng));
    const Poly j = random_poly(rng, 6, 1.0, i.cx + 1.5 * u(rng), i.cy + 1.5 * u(rng));
    Overlap ov;
    if (!overlap(i, j, ov)) continue;
    ++checked;
    const ContactForce f = elastic_contact(ov, i.cx, i.cy, j.cx, j.cy, 3.0e9, 0.9);
    // The force and torque on i, from the pair taken the other way round (i as the "j" of
    // the swapped pair): Newton's third law, F_i = -F_j at the same point, and the torque
    // on i of the first evaluation.
    Overlap sw;
    ASSERT_TRUE(overlap(j, i, sw)) << "trial " << trial;
    const ContactForce g = elastic_contact(sw, j.cx, j.cy, i.cx, i.cy, 3.0e9, 0.9);
    const double fix = g.fx, fiy = g.fy;
    EXPECT_NEAR(fix, -f.fx, 1e-10 * f.fn) << "trial " << trial;
    EXPECT_NEAR(fiy, -f.fy, 1e-10 * f.fn) << "trial " << trial;
    EXPECT_NEAR(g.tq_j, f.tq_i, 1e-10 * f.fn * (1.0 + std::hypot(ov.cx - i.cx, ov.cy - i.cy))) << "trial " << trial;
    EXPECT_NEAR(g.tq_i, f.tq_j, 1e-10 * f.fn * (1.0 + std::hypot(ov.cx - j.cx, ov.cy - j.cy))) << "trial " << trial;
    // The torque on i is that of F_i at the overlap centroid: (C - c_i) x F_i.
    EXPECT_NEAR(f.tq_i, cross2(ov.cx - i.cx, ov.cy - i.cy, fix, fiy), 1e-10 * f.fn) << "trial " << trial;
    EXPECT_NEAR(std::hypot(f.fx, f.fy), f.fn, 1e-14 * f.fn);
    const double total = cross2(i.cx, i.cy, fix, fiy) + cross2(j.cx, j.cy, f.fx, f.fy) +
                         f.tq_i + f.tq_j;
    const double scale = (std::hypot(i.cx, i.cy) + std::hypot(j.cx, j.cy)) * f.fn;
    EXPECT_NEAR(total, 0.0, 1e-12 * scale) << "trial " << trial;
    EXPECT_NEAR(f.energy, 0.5 * f.fn * ov.delta, 1e-15 * f.energy);
  }
  EXPECT_GT(checked, 100);
}

TEST(ConvexOverlap, TranslationInvariance) {
  // Round-off must not grow with the distance to the origin beyond what the
  // coordinates themselves carry.
  const Poly i = regular(6, 1.0, 0.0, 0.0, 0.1);
  const Poly j = regular(6, 1.0, 1.7, 0.3, 0.4);
  Overlap a;
  ASSERT_TRUE(overlap(i, j, a));
  const double X = 1000.0, Y = -700.0;
  Poly it = i, jt = j;
  for (auto& v : it.x) v += X;
  for (auto& v : it.y) v += Y;
  for (auto& v : jt.x) v += X;
  for (auto& v : jt.y) v += Y;
  it.cx += X, it.cy += Y, jt.cx += X, jt.cy += Y;
  Overlap b;
  ASSERT_TRUE(overlap(it, jt, b));
  EXPECT_NEAR(b.area, a.area, 1e-11 * a.area);
  EXPECT_NEAR(b.cx - X, a.cx, 1e-11);
  EXPECT_NEAR(b.cy - Y, a.cy, 1e-11);
  EXPECT_NEAR(b.nx, a.nx, 1e-10);
  EXPECT_NEAR(b.ny, a.ny, 1e-10);
  EXPECT_NEAR(b.chord, a.chord, 1e-10);
}

}  // namespace
}  // namespace fragsim
