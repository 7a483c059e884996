#pragma once
// Geometry: the random lattice, its Voronoi cells (by CGAL), exact polygon mass
// properties and bodies cut from the lattice by the centroid rule (MODEL.md 1).
#include <cstdint>
#include <span>
#include <vector>

#include "fragsim/base/params.hpp"
#include "fragsim/base/vec2.hpp"

namespace fragsim {

/// Upper bound on the vertex count of one polygon (Voronoi cells of the lattice have
/// far fewer; the tessellation checks this bound, and the contact law's buffers use it).
inline constexpr int kMaxPolyVerts = 24;

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< corners (unit: cm)
};

/// Exact area, centroid and polar second moment of area of a simple polygon.
struct PolygonMass {
  double area = 0.0;      ///< (unit: cm^2), > 0 for counter-clockwise vertices
  Vec2 centroid;          ///< (unit: cm)
  double inertia = 0.0;   ///< polar second moment of area about the centroid (unit: cm^4)
};
PolygonMass polygon_mass(std::span<const Vec2> verts);

/// One convex Voronoi cell, vertices counter-clockwise, no repeated vertex.
struct Cell {
  std::vector<Vec2> verts;  ///< (unit: cm)
  Vec2 site;                ///< the lattice site that generated the cell (unit: cm)
  Vec2 centroid;            ///< (unit: cm)
  double area = 0.0;        ///< (unit: cm^2)
  double inertia = 0.0;     ///< polar second moment about the centroid (unit: cm^4)
};

/// An edge shared by two cells, i < j.
struct CellEdge {
  std::uint32_t i = 0, j = 0;
  double w = 0.0;  ///< edge length (unit: cm)
  Vec2 p, q;       ///< end points (unit: cm)
};

/// Voronoi cells of sites clipped to a box, and every shared edge of positive length.
struct Tessellation {
  Box box;
  std::vector<Cell> cells;       ///< cells[k] belongs to sites[k]
  std::vector<CellEdge> edges;   ///< each neighbouring pair once, i < j, sorted by (i, j)
};

/// One site per square cell of side a in an nx x ny block whose lower-left corner is
/// `origin`; each site uniform in the centred sub-square of side xi * a. Row-major order
/// (index = iy * nx + ix).
std::vector<Vec2> lattice_sites(int nx, int ny, double a, double xi, Vec2 origin,
                                std::uint64_t seed, std::uint64_t stream);

/// Voronoi diagram of the sites (CGAL Delaunay triangulation, dual), clipped to `box`
/// exactly (sites mirrored across the four sides). Every site must lie inside the box.
Tessellation voronoi_in_box(std::span<const Vec2> sites, const Box& box);

/// A body: the cells kept by the centroid rule and the beams between them.
struct BodyGeometry {
  std::vector<Cell> cells;       ///< kept cells, in lattice order
  std::vector<CellEdge> edges;   ///< shared edges with w >= w_min, re-indexed to `cells`, i < j, sorted
  std::uint32_t dropped_short_edges = 0;  ///< shared edges shorter than w_min (no beam)
};

/// Keeps the cells whose centroid lies within R of `centre`.
BodyGeometry cut_disc(const Tessellation& t, Vec2 centre, double R, double w_min);
/// Keeps the cells whose centroid lies inside `box`.
BodyGeometry cut_rectangle(const Tessellation& t, const Box& box, double w_min);

/// A disc of radius R centred at the origin, cut from its own lattice whose domain holds
/// the disc plus at least two (here three) cells of margin. Reproducible from (seed, stream).
BodyGeometry make_disc(const LatticeDef& lattice, double R, std::uint64_t seed, std::uint64_t stream);
/// A rectangle [0, Lx] x [0, Ly] (lower-left corner at the origin), cut the same way.
BodyGeometry make_rectangle(const LatticeDef& lattice, double Lx, double Ly, std::uint64_t seed,
                            std::uint64_t stream);

}  // namespace fragsim
