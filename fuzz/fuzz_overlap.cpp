// libFuzzer target: convex_overlap and the contact laws on two random convex polygons.
// The bytes set each polygon's centre, size, vertex count and vertex angles (sorted, so
// the polygon is convex and counter-clockwise). Properties:
// - the overlap area lies between 0 and the smaller polygon's area, and is the same with
//   i and j swapped;
// - both contact laws give finite forces and a non-negative energy;
// - swapping i and j gives the opposite potential force (the force on a is minus the force
//   on b: equal and opposite);
// - the torques balance the force's moment about the origin (angular momentum).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dynamics/overlap.hpp"
#include "geometry/geometry.hpp"

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  /// The next byte as a number in [0, 1]; 0.5 once the input is used up.
  double unit() {
    if (n == 0) return 0.5;
    --n;
    return static_cast<double>(*p++) / 255.0;
  }
};

struct Poly {
  std::vector<double> x, y;
  double cx = 0.0, cy = 0.0, area = 0.0;
};

/// `shift` moves the polygon off the byte grid: two polygons drawn from the same bytes
/// would otherwise share vertices exactly, where the overlap area has a kink and its
/// gradient is only one-sided (each evaluation order returns a valid one-sided derivative,
/// which differ; docs/RELIABILITY.md). In a run such exact coincidences have measure zero.
Poly make_poly(Reader& r, double shift) {
  const double ox = 4.0 * r.unit() - 2.0 + shift, oy = 4.0 * r.unit() - 2.0 + 0.5 * shift;
  const double radius = 0.05 + 2.0 * r.unit();
  const int nv = 3 + static_cast<int>(r.unit() * 9.0);  // 3 to 12 vertices
  std::vector<double> ang(static_cast<std::size_t>(nv));
  for (double& a : ang) a = 2.0 * std::numbers::pi * r.unit();
  std::sort(ang.begin(), ang.end());
  ang.erase(std::unique(ang.begin(), ang.end(), [](double a, double b) { return b - a < 1e-3; }), ang.end());
  Poly P;
  std::vector<fragsim::Vec2> v;
  for (double a : ang) v.push_back({ox + radius * std::cos(a), oy + radius * std::sin(a)});
  if (v.size() < 3) return P;
  // Points on a circle in angle order form a convex polygon; drop degenerate ones
  // (polygon_mass refuses a zero area, as documented).
  fragsim::PolygonMass m;
  try {
    m = fragsim::polygon_mass(v);
  } catch (const std::invalid_argument&) {
    return P;
  }
  if (!(m.area > 1e-6 * radius * radius)) return P;
  for (const auto& q : v) {
    P.x.push_back(q.x);
    P.y.push_back(q.y);
  }
  P.cx = m.centroid.x;
  P.cy = m.centroid.y;
  P.area = m.area;
  return P;
}

bool finite(const fragsim::ContactForce& f) {
  return std::isfinite(f.fx) && std::isfinite(f.fy) && std::isfinite(f.tq_i) && std::isfinite(f.tq_j) &&
         std::isfinite(f.fn) && std::isfinite(f.energy);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  const Poly a = make_poly(r, 0.0), b = make_poly(r, 1.234567e-5 * std::numbers::sqrt2);
  if (a.x.empty() || b.x.empty()) return 0;
  const int na = static_cast<int>(a.x.size()), nb = static_cast<int>(b.x.size());
  fragsim::Overlap ab, ba;
  const bool hit_ab = fragsim::convex_overlap(a.x.data(), a.y.data(), na, a.cx, a.cy, b.x.data(), b.y.data(), nb,
                                              b.cx, b.cy, ab);
  const bool hit_ba = fragsim::convex_overlap(b.x.data(), b.y.data(), nb, b.cx, b.cy, a.x.data(), a.y.data(), na,
                                              a.cx, a.cy, ba);
  const double small = std::min(a.area, b.area), tol = 1e-9 * (a.area + b.area);
  if (hit_ab != hit_ba && std::max(ab.area, ba.area) > tol) std::abort();
  if (!hit_ab) return 0;
  if (!(ab.area >= -tol && ab.area <= small + tol)) std::abort();
  if (std::fabs(ab.area - ba.area) > tol) std::abort();
  const double yh = 1e10, inv_Lc = 1.0, inv_l = 1.0;
  bool contained = false;
  const fragsim::ContactForce f = fragsim::potential_contact(ab, a.cx, a.cy, b.cx, b.cy, yh, inv_Lc, inv_l, contained);
  const fragsim::ContactForce e = fragsim::elastic_contact(ab, a.cx, a.cy, b.cx, b.cy, yh, inv_Lc);
  if (!finite(f) || !finite(e)) std::abort();
  if (!(f.energy >= 0.0)) std::abort();
  if (!contained) {
    // f.fx is the force on b (j of the first call), g.fx the force on a (j of the swapped one).
    const fragsim::ContactForce g =
        fragsim::potential_contact(ba, b.cx, b.cy, a.cx, a.cy, yh, inv_Lc, inv_l, contained);
    const double scale = std::max({std::fabs(f.fx), std::fabs(f.fy), 1e-300}) * 1e-6 + 1e-9 * yh * small;
    if (std::fabs(f.fx + g.fx) > scale || std::fabs(f.fy + g.fy) > scale) std::abort();
    // Angular momentum about the origin: the moments of F_j at c_j, of -F_j at c_i, and the
    // torques about the centroids add up to zero.
    const double total = (b.cx * f.fy - b.cy * f.fx) - (a.cx * f.fy - a.cy * f.fx) + f.tq_i + f.tq_j;
    const double tscale = (std::hypot(f.fx, f.fy) + 1e-300) * (std::hypot(a.cx, a.cy) + std::hypot(b.cx, b.cy) + 4.0);
    if (std::fabs(total) > 1e-6 * tscale + 1e-9 * yh * small) std::abort();
  }
  return 0;
}
