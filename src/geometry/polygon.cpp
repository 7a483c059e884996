// Exact mass properties of a simple polygon (MODEL.md section 1).
#include <stdexcept>

#include "geometry/geometry.hpp"

namespace fragsim {

// Shoelace sums for area, first and second moments. Vertices are taken relative to the
// first vertex so that cells far from the origin keep full precision (the parallel-axis
// shift J_o - A |c|^2 would otherwise cancel most digits). For clockwise input the area
// and the inertia come out negative; the centroid is correct either way.
PolygonMass polygon_mass(std::span<const Vec2> verts) {
  const std::size_t n = verts.size();
  if (n < 3) throw std::invalid_argument("polygon_mass: fewer than 3 vertices");
  const Vec2 o = verts[0];
  double a2 = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = verts[k] - o;
    const Vec2 q = verts[(k + 1) % n] - o;
    const double c = cross(p, q);
    a2 += c;
    sx += (p.x + q.x) * c;
    sy += (p.y + q.y) * c;
    sxx += (p.x * p.x + p.x * q.x + q.x * q.x) * c;  // 12 * integral of x^2
    syy += (p.y * p.y + p.y * q.y + q.y * q.y) * c;  // 12 * integral of y^2
  }
  if (a2 == 0.0) throw std::invalid_argument("polygon_mass: polygon of zero area");
  PolygonMass m;
  m.area = 0.5 * a2;
  const Vec2 c_local{sx / (3.0 * a2), sy / (3.0 * a2)};
  m.centroid = o + c_local;
  m.inertia = (sxx + syy) / 12.0 - m.area * dot(c_local, c_local);
  return m;
}

}  // namespace fragsim
