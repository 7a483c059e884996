// The random lattice and the bodies cut from it by the centroid rule (MODEL.md section 1).
#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/random.hpp"
#include "geometry/geometry.hpp"

namespace fragsim {
namespace {

void check_lattice(const LatticeDef& l) {
  if (!(l.a > 0.0)) throw std::invalid_argument("lattice: a must be > 0");
  if (!(l.xi > 0.0 && l.xi <= 1.0)) throw std::invalid_argument("lattice: xi must be in (0, 1]");
  if (!(l.w_min_rel >= 0.0)) throw std::invalid_argument("lattice: w_min_rel must be >= 0");
}

// Keeps the cells for which `keep(centroid)` holds. The old-to-new index map is
// increasing, so edges sorted by (i, j) stay sorted after re-indexing.
template <class Keep>
BodyGeometry cut(const Tessellation& t, double w_min, Keep keep) {
  constexpr auto kDropped = static_cast<std::uint32_t>(-1);
  std::vector<std::uint32_t> new_index(t.cells.size(), kDropped);
  BodyGeometry body;
  for (std::size_t k = 0; k < t.cells.size(); ++k) {
    if (!keep(t.cells[k].centroid)) continue;
    new_index[k] = static_cast<std::uint32_t>(body.cells.size());
    body.cells.push_back(t.cells[k]);
  }
  for (const CellEdge& e : t.edges) {
    if (new_index[e.i] == kDropped || new_index[e.j] == kDropped) continue;
    if (e.w < w_min) {  // a point contact: no beam (MODEL.md section 1)
      ++body.dropped_short_edges;
      continue;
    }
    CellEdge kept = e;
    kept.i = new_index[e.i];
    kept.j = new_index[e.j];
    body.edges.push_back(kept);
  }
  return body;
}

// MODEL.md asks for a margin so that the body's surface is the centroid rule's, never the
// domain's clipping; a kept cell with a vertex on the box means the margin was too small.
void check_margin(const BodyGeometry& body, const Box& box) {
  for (const Cell& c : body.cells)
    for (const Vec2 v : c.verts)
      if (v.x <= box.x0 || v.x >= box.x1 || v.y <= box.y0 || v.y >= box.y1)
        throw std::logic_error("body: a kept cell touches the lattice domain");
}

// Lattice of nx x ny cells from `origin`, tessellated inside its own domain.
Tessellation lattice_tessellation(const LatticeDef& l, int nx, int ny, Vec2 origin, std::uint64_t seed,
                                  std::uint64_t stream) {
  const std::vector<Vec2> sites = lattice_sites(nx, ny, l.a, l.xi, origin, seed, stream);
  const Box box{origin.x, origin.y, origin.x + nx * l.a, origin.y + ny * l.a};
  return voronoi_in_box(sites, box);
}

}  // namespace

std::vector<Vec2> lattice_sites(int nx, int ny, double a, double xi, Vec2 origin, std::uint64_t seed,
                                std::uint64_t stream) {
  if (nx <= 0 || ny <= 0) throw std::invalid_argument("lattice_sites: nx and ny must be > 0");
  if (!(a > 0.0)) throw std::invalid_argument("lattice_sites: a must be > 0");
  if (!(xi > 0.0 && xi <= 1.0)) throw std::invalid_argument("lattice_sites: xi must be in (0, 1]");
  Rng rng(seed, static_cast<Stream>(stream));
  std::vector<Vec2> sites;
  sites.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      // Draw x before y: the order is part of the reproducibility contract.
      const double ux = rng.uniform();
      const double uy = rng.uniform();
      sites.push_back({origin.x + (ix + 0.5) * a + (ux - 0.5) * xi * a,
                       origin.y + (iy + 0.5) * a + (uy - 0.5) * xi * a});
    }
  return sites;
}

BodyGeometry cut_disc(const Tessellation& t, Vec2 centre, double R, double w_min) {
  return cut(t, w_min, [centre, R](Vec2 c) { return dot(c - centre, c - centre) <= R * R; });
}

BodyGeometry cut_rectangle(const Tessellation& t, const Box& box, double w_min) {
  return cut(t, w_min,
             [&box](Vec2 c) { return c.x >= box.x0 && c.x <= box.x1 && c.y >= box.y0 && c.y <= box.y1; });
}

BodyGeometry make_disc(const LatticeDef& lattice, double R, std::uint64_t seed, std::uint64_t stream) {
  check_lattice(lattice);
  if (!(R > 0.0)) throw std::invalid_argument("make_disc: R must be > 0");
  // Three cells of margin on each side of the disc's bounding square.
  const int n = static_cast<int>(std::ceil(2.0 * R / lattice.a)) + 6;
  const double half = 0.5 * n * lattice.a;
  const Tessellation t = lattice_tessellation(lattice, n, n, {-half, -half}, seed, stream);
  BodyGeometry body = cut_disc(t, {0.0, 0.0}, R, lattice.w_min_rel * lattice.a);
  check_margin(body, t.box);
  return body;
}

BodyGeometry make_rectangle(const LatticeDef& lattice, double Lx, double Ly, std::uint64_t seed,
                            std::uint64_t stream) {
  check_lattice(lattice);
  if (!(Lx > 0.0 && Ly > 0.0)) throw std::invalid_argument("make_rectangle: Lx and Ly must be > 0");
  const double a = lattice.a;
  // Domain [-3a, Lx + 3a] x [-3a, Ly + 3a], extended up and right to whole cells.
  const int nx = static_cast<int>(std::ceil(Lx / a)) + 6;
  const int ny = static_cast<int>(std::ceil(Ly / a)) + 6;
  const Tessellation t = lattice_tessellation(lattice, nx, ny, {-3.0 * a, -3.0 * a}, seed, stream);
  BodyGeometry body = cut_rectangle(t, Box{0.0, 0.0, Lx, Ly}, lattice.w_min_rel * a);
  check_margin(body, t.box);
  return body;
}

}  // namespace fragsim
