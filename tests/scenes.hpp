#pragma once
// Scenes written once and used by the tests and the benchmarks alike.
#include <cmath>
#include <memory>
#include <vector>

#include "base/random.hpp"
#include "dynamics/world.hpp"
#include "geometry/geometry.hpp"

namespace fragsim::scenes {

/// A row of n rectangles of length dx along x and height dy, glued by beams on the shared
/// edges (hand-made, no Voronoi): cells [k dx, (k+1) dx] x [0, dy]. Beams have L0 = dx and
/// w = dy, so that a scene with dx != dy != 1 tells L0 from w from 1.
inline BodyGeometry rect_row(int n, double dx, double dy) {
  BodyGeometry g;
  for (int k = 0; k < n; ++k) {
    Cell c;
    const double x0 = k * dx;
    c.verts = {{x0, 0.0}, {x0 + dx, 0.0}, {x0 + dx, dy}, {x0, dy}};
    c.site = {x0 + 0.5 * dx, 0.5 * dy};
    const PolygonMass pm = polygon_mass(c.verts);
    c.centroid = pm.centroid;
    c.area = pm.area;
    c.inertia = pm.inertia;
    g.cells.push_back(c);
    if (k > 0) {
      CellEdge e;
      e.i = static_cast<std::uint32_t>(k - 1);
      e.j = static_cast<std::uint32_t>(k);
      e.w = dy;
      e.p = {x0, 0.0};
      e.q = {x0, dy};
      g.edges.push_back(e);
    }
  }
  return g;
}

/// A row of n unit-free squares of side a along x, glued by beams on shared edges
/// (hand-made, no Voronoi): cells [k a, (k+1) a] x [0, a].
inline BodyGeometry square_row(int n, double a = 1.0) { return rect_row(n, a, a); }

/// The non-unit scene of the physics tests: rho = 2.5 g/cm^3, h = 0.3 cm, Y_p = 4e9 dyn/cm^2
/// (distinct from Y_b = 6e9), so that a dropped rho, h or Y_p, or Y_b for Y_p, changes the
/// result. Used with rect_row(n, 0.7, 0.5) (L0 = 0.7 cm, w = 0.5 cm) or a lattice of a = 0.5 cm.
inline MaterialDef scaled_material(MaterialDef m = {}) {
  m.rho = 2.5;
  m.h = 0.3;
  m.Y_b = 6.0e9;
  m.nu_b = 0.2;
  m.Y_p = 4.0e9;
  return m;
}

/// A material whose beams never break.
inline MaterialDef unbreakable(MaterialDef m = {}) {
  m.t_eps = 1e9;
  m.t_theta_deg = 1e9;
  return m;
}

/// Random velocities of every polygon: uniform in +-v (unit: cm/s) and +-omega (unit: 1/s),
/// on top of a common drift (vx, vy) and spin omega0 about the origin.
inline void randomise_velocities(World& w, double v, double omega, std::uint64_t seed, double vx0 = 0.0,
                                 double vy0 = 0.0, double omega0 = 0.0) {
  Rng rng(seed, Stream::test_velocities);
  Polygons& P = w.poly;
  for (std::size_t k = 0; k < P.size(); ++k) {
    P.vx[k] = vx0 - omega0 * P.y[k] + rng.uniform(-v, v);
    P.vy[k] = vy0 + omega0 * P.x[k] + rng.uniform(-v, v);
    P.w[k] = omega0 + rng.uniform(-omega, omega);
  }
}

/// Total energy of the mechanical state: kinetic + beams + contacts (+ released + dissipated).
inline double total_energy(const World& w) {
  return w.kinetic_energy() + w.U_beams + w.U_contacts + w.E_R + w.E_diss();
}

struct Momenta {
  double px = 0.0, py = 0.0, L = 0.0;  ///< linear (g cm/s) and angular about the origin (g cm^2/s)
  double scale_p = 0.0, scale_L = 0.0; ///< sums of magnitudes, for relative comparisons
};
/// Momenta of the polygons k for which keep(k) holds (all of them by default).
template <class Keep>
inline Momenta momenta(const World& w, Keep keep) {
  const Polygons& P = w.poly;
  Momenta m;
  for (std::size_t k = 0; k < P.size(); ++k) {
    if (!keep(k)) continue;
    m.px += P.m[k] * P.vx[k];
    m.py += P.m[k] * P.vy[k];
    const double l = P.m[k] * (P.x[k] * P.vy[k] - P.y[k] * P.vx[k]) + P.J[k] * P.w[k];
    m.L += l;
    m.scale_p += P.m[k] * std::hypot(P.vx[k], P.vy[k]);
    m.scale_L += std::fabs(P.m[k] * (P.x[k] * P.vy[k] - P.y[k] * P.vx[k])) + std::fabs(P.J[k] * P.w[k]);
  }
  return m;
}
inline Momenta momenta(const World& w) {
  return momenta(w, [](std::size_t) { return true; });
}

}  // namespace fragsim::scenes
