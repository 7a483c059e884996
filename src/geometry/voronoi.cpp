// Voronoi cells of the lattice sites, clipped to a box, as the dual of CGAL's Delaunay
// triangulation (MODEL.md section 1).
//
// Clipping: every site is mirrored across each of the four sides of the box. The bisector
// of a site and its own image is that side, and for a point x of the box an image t' of
// any site t is never closer than t itself, so the Voronoi cell of an original site in the
// augmented set is exactly its Voronoi cell clipped to the box. Those cells are bounded,
// hence every face incident to an original site is finite and its circumcentre is a cell
// vertex.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry/geometry.hpp"

namespace fragsim {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fb = CGAL::Triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
using FaceHandle = Delaunay::Face_handle;
using VertexHandle = Delaunay::Vertex_handle;

// Points of the augmented set are numbered image * n + site: image 0 is the site itself,
// images 1..4 its mirrors across the left, right, bottom and top sides.
enum Image : std::uint32_t { kOriginal = 0, kLeft = 1, kRight = 2, kBottom = 3, kTop = 4, kImages = 5 };

Vec2 mirror(Vec2 s, const Box& b, std::uint32_t image) {
  switch (image) {
    case kLeft: return {2.0 * b.x0 - s.x, s.y};
    case kRight: return {2.0 * b.x1 - s.x, s.y};
    case kBottom: return {s.x, 2.0 * b.y0 - s.y};
    case kTop: return {s.x, 2.0 * b.y1 - s.y};
    default: return s;
  }
}

void check_input(std::span<const Vec2> sites, const Box& box) {
  if (!(box.x1 > box.x0 && box.y1 > box.y0)) throw std::invalid_argument("voronoi_in_box: empty box");
  if (sites.size() > std::numeric_limits<std::uint32_t>::max() / kImages)
    throw std::invalid_argument("voronoi_in_box: too many sites");
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const Vec2 s = sites[k];
    // Strictly inside: a site on a side would coincide with its own mirror image.
    if (!(s.x > box.x0 && s.x < box.x1 && s.y > box.y0 && s.y < box.y1))
      throw std::invalid_argument("voronoi_in_box: site " + std::to_string(k) + " is not inside the box");
  }
}

Delaunay triangulate(std::span<const Vec2> sites, const Box& box) {
  const auto n = static_cast<std::uint32_t>(sites.size());
  std::vector<std::pair<K::Point_2, std::uint32_t>> pts;
  pts.reserve(std::size_t{kImages} * n);
  for (std::uint32_t image = 0; image < kImages; ++image)
    for (std::uint32_t k = 0; k < n; ++k) {
      const Vec2 p = mirror(sites[k], box, image);
      pts.emplace_back(K::Point_2(p.x, p.y), image * n + k);
    }
  Delaunay dt(pts.begin(), pts.end());
  // Images never coincide with each other or with a site, so a lost vertex is a repeated site.
  if (dt.number_of_vertices() != pts.size())
    throw std::invalid_argument("voronoi_in_box: two sites coincide");
  return dt;
}

Vec2 to_vec(const K::Point_2& p) { return {p.x(), p.y()}; }

Vec2 circumcentre(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = b - a, v = c - a;
  const double d = 2.0 * cross(u, v);
  const double uu = dot(u, u), vv = dot(v, v);
  return {a.x + (v.y * uu - u.y * vv) / d, a.y + (u.x * vv - v.x * uu) / d};
}

// A face through a site and its own mirror image has its circumcentre on that side of the
// box; set the coordinate exactly so that cells end precisely on the box.
Vec2 snap_to_box(Vec2 p, const std::uint32_t (&idx)[3], std::uint32_t n, const Box& box) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      if (idx[a] / n != kOriginal || idx[b] % n != idx[a] % n) continue;
      switch (idx[b] / n) {
        case kLeft: p.x = box.x0; break;
        case kRight: p.x = box.x1; break;
        case kBottom: p.y = box.y0; break;
        case kTop: p.y = box.y1; break;
        default: break;
      }
    }
  return p;
}

// Voronoi vertex of a finite face. Always computed from the face's own vertex order, so
// every cell and every edge that uses the face gets bit-identical coordinates.
Vec2 voronoi_vertex(FaceHandle f, std::uint32_t n, const Box& box) {
  const std::uint32_t idx[3] = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
  const Vec2 c = circumcentre(to_vec(f->vertex(0)->point()), to_vec(f->vertex(1)->point()),
                              to_vec(f->vertex(2)->point()));
  return snap_to_box(c, idx, n, box);
}

double dist(Vec2 a, Vec2 b) { return norm(b - a); }

// Co-circular points give several faces with the same circumcentre up to rounding; keep
// one vertex of each such run, including across the wrap-around. They occur at every box
// side (sites s, t and their images s', t' across a side always lie on one circle) and at
// the nearly square quadruples of a lattice with small disorder.
void merge_close(std::vector<Vec2>& v, double tol) {
  std::vector<Vec2> out;
  out.reserve(v.size());
  for (const Vec2 p : v)
    if (out.empty() || dist(out.back(), p) >= tol) out.push_back(p);
  while (out.size() > 1 && dist(out.back(), out.front()) < tol) out.pop_back();
  v = std::move(out);
}

double signed_area2(const std::vector<Vec2>& v) {
  double a2 = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) a2 += cross(v[k], v[(k + 1) % v.size()]);
  return a2;
}

// Guards the construction: a Voronoi cell is convex, so any reflex corner beyond rounding
// (tolerance `tol2`, an area) means a broken triangulation, not a property of the lattice.
void check_cell(std::vector<Vec2>& v, double tol2, std::uint32_t site) {
  const auto fail = [site](const std::string& what) {
    throw std::runtime_error("voronoi_in_box: cell " + std::to_string(site) + " " + what);
  };
  if (v.size() < 3) fail("has fewer than 3 vertices");
  if (v.size() > static_cast<std::size_t>(kMaxPolyVerts))
    fail("has " + std::to_string(v.size()) + " vertices, more than kMaxPolyVerts");
  if (signed_area2(v) < 0.0) std::reverse(v.begin(), v.end());
  const std::size_t m = v.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Vec2 e1 = v[(k + 1) % m] - v[k], e2 = v[(k + 2) % m] - v[(k + 1) % m];
    if (cross(e1, e2) < -tol2) fail("is not convex");
  }
}

Cell make_cell(const Delaunay& dt, VertexHandle vh, std::uint32_t n, Vec2 site, const Box& box,
               double tol) {
  Cell cell;
  cell.site = site;
  auto fc = dt.incident_faces(vh);  // counter-clockwise around the site
  const auto done = fc;
  do {
    if (dt.is_infinite(fc)) throw std::runtime_error("voronoi_in_box: unbounded cell");
    cell.verts.push_back(voronoi_vertex(fc, n, box));
  } while (++fc != done);
  merge_close(cell.verts, tol);
  const double size = std::max(box.x1 - box.x0, box.y1 - box.y0);
  check_cell(cell.verts, tol * size, vh->info());
  const PolygonMass pm = polygon_mass(cell.verts);
  cell.centroid = pm.centroid;
  cell.area = pm.area;
  cell.inertia = pm.inertia;
  return cell;
}

// The dual of each Delaunay edge between two original sites is their shared edge: the
// segment between the circumcentres of the two faces on either side.
std::vector<CellEdge> shared_edges(const Delaunay& dt, std::uint32_t n, const Box& box, double tol) {
  std::vector<CellEdge> edges;
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const FaceHandle f = e->first;
    const int i = e->second;
    std::uint32_t a = f->vertex(Delaunay::cw(i))->info();
    std::uint32_t b = f->vertex(Delaunay::ccw(i))->info();
    if (a >= n || b >= n) continue;  // at least one end is a mirror image
    const FaceHandle g = f->neighbor(i);
    if (dt.is_infinite(f) || dt.is_infinite(g)) throw std::runtime_error("voronoi_in_box: unbounded edge");
    const Vec2 p = voronoi_vertex(f, n, box), q = voronoi_vertex(g, n, box);
    const double w = dist(p, q);
    if (w < tol) continue;  // same merge rule as the cell vertices: the cells only touch
    if (a > b) std::swap(a, b);
    edges.push_back(CellEdge{a, b, w, p, q});
  }
  std::sort(edges.begin(), edges.end(),
            [](const CellEdge& x, const CellEdge& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  return edges;
}

}  // namespace

Tessellation voronoi_in_box(std::span<const Vec2> sites, const Box& box) {
  check_input(sites, box);
  const Delaunay dt = triangulate(sites, box);
  const auto n = static_cast<std::uint32_t>(sites.size());
  const double tol = 1e-12 * std::max(box.x1 - box.x0, box.y1 - box.y0);

  std::vector<VertexHandle> handle(n);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() < n) handle[v->info()] = v;

  Tessellation t;
  t.box = box;
  t.cells.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) t.cells.push_back(make_cell(dt, handle[k], n, sites[k], box, tol));
  t.edges = shared_edges(dt, n, box, tol);
  return t;
}

}  // namespace fragsim
