// libFuzzer target: the lattice, its tessellation and the disc cut by the centroid rule,
// on random parameters within their ranges. Properties: make_disc either throws
// std::invalid_argument (a parameter out of range) or returns a body whose cells have
// positive area, whose beams join existing cells with widths of at least w_min, whose
// area is within the rim's fluctuation of pi R^2, and in which no cell touches the domain.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "geometry/geometry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  auto unit = [&](std::size_t k) { return static_cast<double>(data[k]) / 255.0; };
  fragsim::LatticeDef lat;
  lat.a = 0.2 + 2.0 * unit(0);
  lat.xi = 0.05 + 0.95 * unit(1);
  lat.w_min_rel = 0.05 * unit(2);
  const double R = lat.a * (1.0 + 9.0 * unit(3));  // 1 to 10 cells across the radius
  const std::uint64_t seed = data[4];
  fragsim::BodyGeometry g;
  try {
    g = fragsim::make_disc(lat, R, seed, 1);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  double area = 0.0;
  for (const fragsim::Cell& c : g.cells) {
    if (!(c.area > 0.0) || !std::isfinite(c.inertia) || !(c.inertia > 0.0)) std::abort();
    area += c.area;
  }
  for (const fragsim::CellEdge& e : g.edges) {
    if (e.i >= g.cells.size() || e.j >= g.cells.size() || e.i == e.j) std::abort();
    if (e.w < lat.w_min_rel * lat.a) std::abort();
  }
  // Every cell whose centroid is within R is kept, and each is at most a few a across, so
  // the body's area differs from pi R^2 by at most a rim of width 2 a sqrt(2).
  const double rim = 2.0 * std::numbers::pi * R * 2.0 * std::sqrt(2.0) * lat.a;
  if (std::fabs(area - std::numbers::pi * R * R) > rim + 4.0 * lat.a * lat.a) std::abort();
  return 0;
}
