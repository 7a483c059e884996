// Geometry: polygon mass properties, the clipped Voronoi tessellation, and bodies cut
// from the random lattice (MODEL.md section 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/random.hpp"
#include "geometry/geometry.hpp"

namespace fragsim {
namespace {

constexpr auto kStreamA = static_cast<std::uint64_t>(Stream::lattice_body_A);
constexpr auto kStreamB = static_cast<std::uint64_t>(Stream::lattice_body_B);

// ---------------------------------------------------------------- helpers

bool near(Vec2 a, Vec2 b, double tol) { return norm(a - b) <= tol; }

double signed_area(const std::vector<Vec2>& v) {
  double a2 = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) a2 += cross(v[k], v[(k + 1) % v.size()]);
  return 0.5 * a2;
}

// Counter-clockwise and convex: every turn is a left turn (up to rounding), no repeated vertex.
void expect_ccw_convex(const std::vector<Vec2>& v, double scale) {
  ASSERT_GE(v.size(), 3u);
  EXPECT_GT(signed_area(v), 0.0);
  const std::size_t m = v.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % m], c = v[(k + 2) % m];
    EXPECT_GT(norm(b - a), 1e-12 * scale) << "repeated vertex";
    EXPECT_GE(cross(b - a, c - b), -1e-12 * scale * scale) << "reflex corner at vertex " << k + 1;
  }
}

// Index of the vertex of `v` within `tol` of p, or -1.
int find_vertex(const std::vector<Vec2>& v, Vec2 p, double tol) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (near(v[k], p, tol)) return static_cast<int>(k);
  return -1;
}

double perimeter(const std::vector<Vec2>& v) {
  double s = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) s += norm(v[(k + 1) % v.size()] - v[k]);
  return s;
}

std::vector<Vec2> random_points(int n, const Box& b, std::uint64_t seed) {
  Rng rng(seed, Stream::test_velocities);
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const double x = rng.uniform(b.x0, b.x1);
    const double y = rng.uniform(b.y0, b.y1);
    p.push_back({x, y});
  }
  return p;
}

void expect_edges_sorted_unique(const std::vector<CellEdge>& edges, std::size_t ncells) {
  for (std::size_t k = 0; k < edges.size(); ++k) {
    EXPECT_LT(edges[k].i, edges[k].j);
    EXPECT_LT(edges[k].j, ncells);
    if (k > 0) {
      const CellEdge& p = edges[k - 1];
      const bool increasing = p.i < edges[k].i || (p.i == edges[k].i && p.j < edges[k].j);
      EXPECT_TRUE(increasing) << "edges not sorted or repeated at " << k;
    }
  }
}

std::vector<int> beams_per_cell(const BodyGeometry& b) {
  std::vector<int> count(b.cells.size(), 0);
  for (const CellEdge& e : b.edges) {
    ++count[e.i];
    ++count[e.j];
  }
  return count;
}

// ---------------------------------------------------------------- polygon_mass

TEST(PolygonMass, UnitSquare) {
  const std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const PolygonMass m = polygon_mass(sq);
  EXPECT_NEAR(m.area, 1.0, 1e-15);
  EXPECT_NEAR(m.centroid.x, 0.5, 1e-15);
  EXPECT_NEAR(m.centroid.y, 0.5, 1e-15);
  EXPECT_NEAR(m.inertia, 1.0 / 6.0, 1e-15);
}

TEST(PolygonMass, TwoByOneRectangle) {
  // Polar moment of a w x h rectangle about its centre: A (w^2 + h^2) / 12 = 2 * 5 / 12.
  const std::vector<Vec2> r{{1, 2}, {3, 2}, {3, 3}, {1, 3}};
  const PolygonMass m = polygon_mass(r);
  EXPECT_NEAR(m.area, 2.0, 1e-14);
  EXPECT_NEAR(m.centroid.x, 2.0, 1e-14);
  EXPECT_NEAR(m.centroid.y, 2.5, 1e-14);
  EXPECT_NEAR(m.inertia, 5.0 / 6.0, 1e-14);
}

TEST(PolygonMass, RightTriangle) {
  // Legs b = 3 on x, h = 4 on y: centroid (b/3, h/3), polar moment b h (b^2 + h^2) / 36.
  const std::vector<Vec2> t{{0, 0}, {3, 0}, {0, 4}};
  const PolygonMass m = polygon_mass(t);
  EXPECT_NEAR(m.area, 6.0, 1e-14);
  EXPECT_NEAR(m.centroid.x, 1.0, 1e-14);
  EXPECT_NEAR(m.centroid.y, 4.0 / 3.0, 1e-14);
  EXPECT_NEAR(m.inertia, 25.0 / 3.0, 1e-13);
}

TEST(PolygonMass, TranslationInvariantFarFromOrigin) {
  const Vec2 shift{1.0e4, -3.0e4};
  const std::vector<Vec2> t{shift + Vec2{0, 0}, shift + Vec2{3, 0}, shift + Vec2{0, 4}};
  const PolygonMass m = polygon_mass(t);
  EXPECT_NEAR(m.area, 6.0, 1e-10);
  EXPECT_NEAR(m.centroid.x, shift.x + 1.0, 1e-10);
  EXPECT_NEAR(m.centroid.y, shift.y + 4.0 / 3.0, 1e-10);
  EXPECT_NEAR(m.inertia, 25.0 / 3.0, 1e-9);
}

TEST(PolygonMass, ClockwiseGivesNegativeAreaSameCentroid) {
  const std::vector<Vec2> cw{{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  const PolygonMass m = polygon_mass(cw);
  EXPECT_NEAR(m.area, -1.0, 1e-15);
  EXPECT_NEAR(m.centroid.x, 0.5, 1e-15);
  EXPECT_NEAR(m.centroid.y, 0.5, 1e-15);
}

TEST(PolygonMass, RejectsDegenerateInput) {
  const std::vector<Vec2> two{{0, 0}, {1, 0}};
  EXPECT_THROW(polygon_mass(two), std::invalid_argument);
  const std::vector<Vec2> line{{0, 0}, {1, 0}, {2, 0}};
  EXPECT_THROW(polygon_mass(line), std::invalid_argument);
}

// ---------------------------------------------------------------- voronoi_in_box

// Every property a clipped Voronoi tessellation of a box must have.
void expect_valid_tessellation(const Tessellation& t, std::size_t nsites) {
  const Box& b = t.box;
  const double size = std::max(b.x1 - b.x0, b.y1 - b.y0);
  const double box_area = (b.x1 - b.x0) * (b.y1 - b.y0);
  ASSERT_EQ(t.cells.size(), nsites);

  double area = 0.0, cell_perimeters = 0.0;
  for (const Cell& c : t.cells) {
    expect_ccw_convex(c.verts, size);
    const PolygonMass m = polygon_mass(c.verts);
    EXPECT_DOUBLE_EQ(c.area, m.area);
    EXPECT_GT(c.inertia, 0.0);
    for (const Vec2 v : c.verts) {  // clipped exactly: nothing outside the box
      EXPECT_GE(v.x, b.x0);
      EXPECT_LE(v.x, b.x1);
      EXPECT_GE(v.y, b.y0);
      EXPECT_LE(v.y, b.y1);
    }
    area += c.area;
    cell_perimeters += perimeter(c.verts);
  }
  EXPECT_NEAR(area, box_area, 1e-12 * box_area);
  expect_edges_sorted_unique(t.edges, t.cells.size());

  // Each shared edge is an edge of both cells: its end points are consecutive vertices
  // of cell i in one order and of cell j in the other.
  double shared = 0.0;
  for (const CellEdge& e : t.edges) {
    EXPECT_GT(e.w, 0.0);
    EXPECT_NEAR(e.w, norm(e.q - e.p), 1e-15 * size);
    shared += e.w;
    for (const std::uint32_t c : {e.i, e.j}) {
      const auto& v = t.cells[c].verts;
      const int kp = find_vertex(v, e.p, 1e-9);
      const int kq = find_vertex(v, e.q, 1e-9);
      ASSERT_GE(kp, 0) << "edge " << e.i << "-" << e.j << " end p not a vertex of cell " << c;
      ASSERT_GE(kq, 0) << "edge " << e.i << "-" << e.j << " end q not a vertex of cell " << c;
      const int m = static_cast<int>(v.size());
      EXPECT_TRUE((kp + 1) % m == kq || (kq + 1) % m == kp) << "not a side of cell " << c;
    }
  }
  // And nothing else is shared: the cell perimeters are the shared edges counted twice
  // plus the perimeter of the box.
  const double box_perimeter = 2.0 * ((b.x1 - b.x0) + (b.y1 - b.y0));
  EXPECT_NEAR(cell_perimeters, 2.0 * shared + box_perimeter, 1e-9 * cell_perimeters);
}

TEST(Voronoi, LatticeInBox) {
  const std::vector<Vec2> sites = lattice_sites(10, 8, 1.0, 1.0, {0, 0}, 7, kStreamA);
  const Tessellation t = voronoi_in_box(sites, Box{0, 0, 10, 8});
  expect_valid_tessellation(t, sites.size());
  for (std::size_t k = 0; k < sites.size(); ++k) EXPECT_EQ(t.cells[k].site.x, sites[k].x);
}

TEST(Voronoi, UniformPointsInOffsetRectangle) {
  const Box box{-3.5, 2.0, 4.0, 5.25};
  const std::vector<Vec2> sites = random_points(300, box, 11);
  const Tessellation t = voronoi_in_box(sites, box);
  expect_valid_tessellation(t, sites.size());
}

TEST(Voronoi, EachCellHoldsItsSiteAndNoOtherSiteIsCloser) {
  const Box box{0, 0, 6, 6};
  const std::vector<Vec2> sites = lattice_sites(6, 6, 1.0, 1.0, {0, 0}, 3, kStreamA);
  const Tessellation t = voronoi_in_box(sites, box);
  for (std::size_t k = 0; k < sites.size(); ++k) {
    // Every vertex of cell k is at least as close to site k as to any other site.
    for (const Vec2 v : t.cells[k].verts) {
      const double dk = norm(v - sites[k]);
      for (const Vec2 s : sites) EXPECT_LE(dk, norm(v - s) + 1e-12);
    }
  }
}

TEST(Voronoi, ClippingPutsVerticesExactlyOnTheBox) {
  const Box box{0, 0, 5, 5};
  const Tessellation t = voronoi_in_box(lattice_sites(5, 5, 1.0, 1.0, {0, 0}, 5, kStreamA), box);
  // The corner cell (site 0) contains the corner (0, 0) as an exact vertex.
  EXPECT_GE(find_vertex(t.cells[0].verts, {0, 0}, 0.0), 0);
  EXPECT_GE(find_vertex(t.cells[24].verts, {5, 5}, 0.0), 0);
}

TEST(Voronoi, SingleSiteIsTheBox) {
  const std::vector<Vec2> one{{0.3, 0.6}};
  const Tessellation t = voronoi_in_box(one, Box{0, 0, 2, 1});
  ASSERT_EQ(t.cells.size(), 1u);
  EXPECT_EQ(t.cells[0].verts.size(), 4u);
  EXPECT_NEAR(t.cells[0].area, 2.0, 1e-14);
  EXPECT_TRUE(t.edges.empty());
}

TEST(Voronoi, ExactSquareGridHasNoDiagonalEdges) {
  // Exactly co-circular quadruples: the two circumcentres of each quadruple coincide up
  // to rounding, so no zero-length diagonal edge nor repeated vertex may appear.
  std::vector<Vec2> sites;
  for (int iy = 0; iy < 6; ++iy)
    for (int ix = 0; ix < 6; ++ix) sites.push_back({ix + 0.5, iy + 0.5});
  const Tessellation t = voronoi_in_box(sites, Box{0, 0, 6, 6});
  expect_valid_tessellation(t, sites.size());
  EXPECT_EQ(t.edges.size(), 2u * 6u * 5u);
  for (const Cell& c : t.cells) {
    EXPECT_EQ(c.verts.size(), 4u);
    EXPECT_NEAR(c.area, 1.0, 1e-12);
  }
}

TEST(Voronoi, RejectsSitesOutsideTheBox) {
  const Box box{0, 0, 1, 1};
  EXPECT_THROW(voronoi_in_box(std::vector<Vec2>{{0.5, 0.5}, {1.5, 0.5}}, box), std::invalid_argument);
  EXPECT_THROW(voronoi_in_box(std::vector<Vec2>{{0.5, -0.1}}, box), std::invalid_argument);
  EXPECT_THROW(voronoi_in_box(std::vector<Vec2>{{0.0, 0.5}}, box), std::invalid_argument);  // on a side
  EXPECT_THROW(voronoi_in_box(std::vector<Vec2>{{0.5, 0.5}, {0.5, 0.5}}, box), std::invalid_argument);
}

TEST(Voronoi, RejectsCellsWithTooManyVertices) {
  // A site ringed by 30 others has a 30-gon cell, above kMaxPolyVerts = 24.
  std::vector<Vec2> sites{{0, 0}};
  for (int k = 0; k < 30; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / 30.0;
    sites.push_back({std::cos(phi), std::sin(phi)});
  }
  EXPECT_THROW(voronoi_in_box(sites, Box{-2, -2, 2, 2}), std::runtime_error);
}

// ---------------------------------------------------------------- lattice

TEST(Lattice, SitesInTheirSubSquaresRowMajor) {
  const double a = 2.0, xi = 0.5;
  const Vec2 o{-3, 1};
  const std::vector<Vec2> s = lattice_sites(4, 3, a, xi, o, 9, kStreamA);
  ASSERT_EQ(s.size(), 12u);
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 4; ++ix) {
      const Vec2 centre{o.x + (ix + 0.5) * a, o.y + (iy + 0.5) * a};
      const Vec2 p = s[static_cast<std::size_t>(iy * 4 + ix)];
      EXPECT_LE(std::abs(p.x - centre.x), 0.5 * xi * a);
      EXPECT_LE(std::abs(p.y - centre.y), 0.5 * xi * a);
    }
}

TEST(Lattice, DrawsXThenYFromTheStream) {
  Rng rng(9, Stream::lattice_body_A);
  const double ux = rng.uniform(), uy = rng.uniform();
  const std::vector<Vec2> s = lattice_sites(1, 1, 1.0, 1.0, {0, 0}, 9, kStreamA);
  EXPECT_EQ(s[0].x, 0.5 + (ux - 0.5));
  EXPECT_EQ(s[0].y, 0.5 + (uy - 0.5));
}

TEST(Lattice, SameSeedSameLatticeOtherSeedOrStreamOther) {
  const auto s1 = lattice_sites(5, 5, 1.0, 1.0, {0, 0}, 42, kStreamA);
  const auto s2 = lattice_sites(5, 5, 1.0, 1.0, {0, 0}, 42, kStreamA);
  const auto s3 = lattice_sites(5, 5, 1.0, 1.0, {0, 0}, 43, kStreamA);
  const auto s4 = lattice_sites(5, 5, 1.0, 1.0, {0, 0}, 42, kStreamB);
  int differ3 = 0, differ4 = 0;
  for (std::size_t k = 0; k < s1.size(); ++k) {
    EXPECT_EQ(s1[k].x, s2[k].x);
    EXPECT_EQ(s1[k].y, s2[k].y);
    differ3 += s1[k].x != s3[k].x;
    differ4 += s1[k].x != s4[k].x;
  }
  EXPECT_EQ(differ3, 25);
  EXPECT_EQ(differ4, 25);
}

TEST(Lattice, RejectsBadArguments) {
  EXPECT_THROW(lattice_sites(0, 3, 1.0, 1.0, {0, 0}, 1, kStreamA), std::invalid_argument);
  EXPECT_THROW(lattice_sites(3, 3, 0.0, 1.0, {0, 0}, 1, kStreamA), std::invalid_argument);
  EXPECT_THROW(lattice_sites(3, 3, 1.0, 0.0, {0, 0}, 1, kStreamA), std::invalid_argument);
  EXPECT_THROW(lattice_sites(3, 3, 1.0, 1.5, {0, 0}, 1, kStreamA), std::invalid_argument);
}

// Counts, per cell of the block, the edges of w >= w_min and the lattice-like ones (w > a / 2).
struct BeamCounts {
  std::vector<int> beams, long_edges;
};
BeamCounts near_square_block(double xi, std::uint64_t seed) {
  LatticeDef l;
  l.xi = xi;
  const Tessellation t = voronoi_in_box(lattice_sites(12, 12, l.a, l.xi, {0, 0}, seed, kStreamA),
                                        Box{0, 0, 12, 12});
  for (const Cell& c : t.cells) EXPECT_NEAR(c.area, 1.0, 0.01);
  // The 6 x 6 block in the middle.
  const BodyGeometry b = cut_rectangle(t, Box{3, 3, 9, 9}, l.w_min_rel * l.a);
  EXPECT_EQ(b.cells.size(), 36u);
  BeamCounts n{beams_per_cell(b), std::vector<int>(b.cells.size(), 0)};
  for (const CellEdge& e : b.edges) {
    if (e.w > 0.5 * l.a) {
      EXPECT_NEAR(e.w, l.a, 0.01 * l.a);
      ++n.long_edges[e.i];
      ++n.long_edges[e.j];
    } else {
      // The diagonal edge of a nearly co-circular quadruple shrinks with the disorder.
      EXPECT_LT(e.w, 3.0 * xi * l.a);
    }
  }
  return n;
}

// Cells 0..35 of the block are row-major 6 x 6; the inner 4 x 4 have all four neighbours.
bool inner_of_block(std::size_t k) { return k % 6 != 0 && k % 6 != 5 && k / 6 != 0 && k / 6 != 5; }

TEST(Lattice, NearSquareLatticeHasSquareCells) {
  // xi = 1e-3: areas within 1% of a^2 and four lattice-like edges per inner cell. The
  // diagonal edges of the nearly co-circular quadruples are real Voronoi edges of length
  // up to about 2.2 xi a, so some of them exceed w_min = 1e-3 a and carry a beam.
  const BeamCounts n = near_square_block(1e-3, 5);
  for (std::size_t k = 0; k < n.beams.size(); ++k) {
    if (inner_of_block(k)) {
      EXPECT_EQ(n.long_edges[k], 4) << "cell " << k;
    }
    EXPECT_LE(n.long_edges[k], 4);
  }
}

TEST(Lattice, NearSquareLatticeHasFourBeamsPerInnerCell) {
  // xi = 1e-4: every diagonal edge is below w_min, so inner cells have exactly 4 beams.
  const BeamCounts n = near_square_block(1e-4, 5);
  for (std::size_t k = 0; k < n.beams.size(); ++k) {
    if (inner_of_block(k)) {
      EXPECT_EQ(n.beams[k], 4) << "cell " << k;
    }
    EXPECT_LE(n.beams[k], 4);
  }
}

// ---------------------------------------------------------------- cutting bodies

TEST(Cut, DiscKeepsCellsByCentroidAndReindexesEdges) {
  const Tessellation t = voronoi_in_box(lattice_sites(12, 12, 1.0, 1.0, {0, 0}, 2, kStreamA),
                                        Box{0, 0, 12, 12});
  const Vec2 centre{6, 6};
  const double R = 4.0, w_min = 0.05;
  const BodyGeometry b = cut_disc(t, centre, R, w_min);

  std::vector<int> new_index(t.cells.size(), -1);
  int kept = 0;
  for (std::size_t k = 0; k < t.cells.size(); ++k)
    if (norm(t.cells[k].centroid - centre) <= R) new_index[k] = kept++;
  ASSERT_EQ(b.cells.size(), static_cast<std::size_t>(kept));

  std::size_t inner = 0, short_edges = 0;
  for (const CellEdge& e : t.edges) {
    if (new_index[e.i] < 0 || new_index[e.j] < 0) continue;
    ++inner;
    short_edges += e.w < w_min;
  }
  EXPECT_EQ(b.edges.size() + b.dropped_short_edges, inner);
  EXPECT_EQ(b.dropped_short_edges, short_edges);
  expect_edges_sorted_unique(b.edges, b.cells.size());
  for (const CellEdge& e : b.edges) {
    EXPECT_GE(e.w, w_min);
    // Re-indexed edges still join cells whose boundaries hold the edge.
    EXPECT_GE(find_vertex(b.cells[e.i].verts, e.p, 1e-9), 0);
    EXPECT_GE(find_vertex(b.cells[e.j].verts, e.q, 1e-9), 0);
  }
}

TEST(Body, DiscOfRadiusTen) {
  LatticeDef l;
  const double R = 10.0;
  const BodyGeometry b = make_disc(l, R, 1, kStreamA);
  double area = 0.0;
  for (const Cell& c : b.cells) {
    EXPECT_LE(norm(c.centroid), R);
    expect_ccw_convex(c.verts, 2.0 * R);
    area += c.area;
  }
  EXPECT_NEAR(area, std::numbers::pi * R * R, 0.05 * std::numbers::pi * R * R);
  expect_edges_sorted_unique(b.edges, b.cells.size());
  for (const CellEdge& e : b.edges) EXPECT_GE(e.w, l.w_min_rel * l.a);
  const double per_cell = static_cast<double>(b.edges.size()) / static_cast<double>(b.cells.size());
  EXPECT_GT(per_cell, 2.5);
  EXPECT_LT(per_cell, 3.1);
  // Every cell is bonded to the body.
  for (const int n : beams_per_cell(b)) EXPECT_GE(n, 1);
}

TEST(Body, DiscIsReproducibleAndStreamsDiffer) {
  LatticeDef l;
  const BodyGeometry a1 = make_disc(l, 5.0, 17, kStreamA);
  const BodyGeometry a2 = make_disc(l, 5.0, 17, kStreamA);
  const BodyGeometry b1 = make_disc(l, 5.0, 17, kStreamB);
  ASSERT_EQ(a1.cells.size(), a2.cells.size());
  ASSERT_EQ(a1.edges.size(), a2.edges.size());
  for (std::size_t k = 0; k < a1.cells.size(); ++k) {
    ASSERT_EQ(a1.cells[k].verts.size(), a2.cells[k].verts.size());
    for (std::size_t v = 0; v < a1.cells[k].verts.size(); ++v) {
      EXPECT_EQ(a1.cells[k].verts[v].x, a2.cells[k].verts[v].x);
      EXPECT_EQ(a1.cells[k].verts[v].y, a2.cells[k].verts[v].y);
    }
  }
  for (std::size_t k = 0; k < a1.edges.size(); ++k) EXPECT_EQ(a1.edges[k].w, a2.edges[k].w);
  const std::size_t n = std::min(a1.cells.size(), b1.cells.size());
  int same = 0;
  for (std::size_t k = 0; k < n; ++k) same += a1.cells[k].site.x == b1.cells[k].site.x;
  EXPECT_EQ(same, 0);
}

TEST(Body, NearSquareDiscInteriorCellsHaveFourBeams) {
  LatticeDef l;
  l.xi = 1e-4;  // small enough that every diagonal edge is below w_min (see above)
  const double R = 6.0;
  const BodyGeometry b = make_disc(l, R, 3, kStreamA);
  const std::vector<int> beams = beams_per_cell(b);
  for (std::size_t k = 0; k < b.cells.size(); ++k) {
    EXPECT_NEAR(b.cells[k].area, 1.0, 0.01);
    EXPECT_LE(beams[k], 4);
    if (norm(b.cells[k].centroid) < R - 1.5) {
      EXPECT_EQ(beams[k], 4);
    }
  }
}

TEST(Body, RectangleByCentroidRule) {
  LatticeDef l;
  l.a = 0.5;
  const double Lx = 8.0, Ly = 3.0;
  const BodyGeometry b = make_rectangle(l, Lx, Ly, 4, kStreamA);
  double area = 0.0;
  for (const Cell& c : b.cells) {
    EXPECT_GE(c.centroid.x, 0.0);
    EXPECT_LE(c.centroid.x, Lx);
    EXPECT_GE(c.centroid.y, 0.0);
    EXPECT_LE(c.centroid.y, Ly);
    area += c.area;
  }
  EXPECT_NEAR(area, Lx * Ly, 0.1 * Lx * Ly);
  expect_edges_sorted_unique(b.edges, b.cells.size());
  for (const CellEdge& e : b.edges) EXPECT_GE(e.w, l.w_min_rel * l.a);
}

/// Every kept cell of `body`, cut from the tessellation of `sites` in `box`, is the cell of
/// its site in the same tessellation without the box's clipping (here: in a box larger by
/// 10 cells on each side), so no kept cell touches the domain edge.
void expect_untouched_by_the_domain(const std::vector<Vec2>& sites, const Box& box, const BodyGeometry& body, double a) {
  const Tessellation wide = voronoi_in_box(sites, Box{box.x0 - 10 * a, box.y0 - 10 * a, box.x1 + 10 * a, box.y1 + 10 * a});
  std::size_t matched = 0;
  for (const Cell& c : body.cells) {
    for (const Vec2 v : c.verts) {
      EXPECT_GT(std::min({v.x - box.x0, box.x1 - v.x, v.y - box.y0, box.y1 - v.y}), 0.0) << "kept vertex on the domain";
    }
    for (const Cell& u : wide.cells) {
      if (u.site.x != c.site.x || u.site.y != c.site.y) continue;
      ++matched;
      ASSERT_EQ(u.verts.size(), c.verts.size()) << "kept cell clipped by the domain";
      for (const Vec2 v : c.verts) EXPECT_GE(find_vertex(u.verts, v, 1e-9 * a), 0) << "kept cell clipped by the domain";
    }
  }
  EXPECT_EQ(matched, body.cells.size());
}

TEST(Body, DomainMarginKeepsEveryKeptCellAwayFromTheDomainEdge) {
  // MODEL.md section 1: the lattice domain holds the body plus a margin of at least two
  // cells, so the body's surface is the centroid rule's, never the domain's clipping. The
  // domain of make_disc / make_rectangle is rebuilt here (geometry.hpp: three cells of margin
  // on each side of the body's bounding box); the body cut from it is the one they return,
  // its margin is at least 2 a, and every kept cell is a whole Voronoi cell.
  struct DiscCase {
    double R, a, xi;
    std::uint64_t seed;
  };
  for (const DiscCase& k : {DiscCase{3.0, 0.5, 1.0, 1}, DiscCase{4.3, 0.7, 1.0, 2}, DiscCase{2.05, 0.25, 0.5, 3},
                            DiscCase{5.0, 1.0, 1.0, 4}}) {
    SCOPED_TRACE("disc R = " + std::to_string(k.R) + ", a = " + std::to_string(k.a));
    LatticeDef l;
    l.a = k.a;
    l.xi = k.xi;
    const int n = static_cast<int>(std::ceil(2.0 * k.R / k.a)) + 6;
    const double half = 0.5 * n * k.a;
    EXPECT_GE(half - k.R, 2.0 * k.a);
    const std::vector<Vec2> sites = lattice_sites(n, n, k.a, k.xi, {-half, -half}, k.seed, kStreamA);
    const Box box{-half, -half, half, half};
    const BodyGeometry mine = cut_disc(voronoi_in_box(sites, box), {0, 0}, k.R, l.w_min_rel * k.a);
    const BodyGeometry b = make_disc(l, k.R, k.seed, kStreamA);
    ASSERT_EQ(b.cells.size(), mine.cells.size());
    for (std::size_t c = 0; c < b.cells.size(); ++c) {
      EXPECT_EQ(b.cells[c].site.x, mine.cells[c].site.x);
      EXPECT_EQ(b.cells[c].site.y, mine.cells[c].site.y);
    }
    expect_untouched_by_the_domain(sites, box, b, k.a);
  }
  LatticeDef l;
  l.a = 0.5;
  const double Lx = 4.2, Ly = 1.3, a = l.a;
  const int nx = static_cast<int>(std::ceil(Lx / a)) + 6, ny = static_cast<int>(std::ceil(Ly / a)) + 6;
  const Box box{-3 * a, -3 * a, -3 * a + nx * a, -3 * a + ny * a};
  EXPECT_GE(std::min(-box.x0, -box.y0), 2.0 * a);
  EXPECT_GE(std::min(box.x1 - Lx, box.y1 - Ly), 2.0 * a);
  const std::vector<Vec2> sites = lattice_sites(nx, ny, a, l.xi, {box.x0, box.y0}, 6, kStreamB);
  const BodyGeometry mine = cut_rectangle(voronoi_in_box(sites, box), Box{0, 0, Lx, Ly}, l.w_min_rel * a);
  const BodyGeometry b = make_rectangle(l, Lx, Ly, 6, kStreamB);
  ASSERT_EQ(b.cells.size(), mine.cells.size());
  for (std::size_t c = 0; c < b.cells.size(); ++c) EXPECT_EQ(b.cells[c].site.x, mine.cells[c].site.x);
  expect_untouched_by_the_domain(sites, box, b, a);
}

TEST(Body, RejectsBadArguments) {
  LatticeDef l;
  EXPECT_THROW(make_disc(l, 0.0, 1, kStreamA), std::invalid_argument);
  EXPECT_THROW(make_rectangle(l, 1.0, -1.0, 1, kStreamA), std::invalid_argument);
  l.xi = 0.0;
  EXPECT_THROW(make_disc(l, 3.0, 1, kStreamA), std::invalid_argument);
}

}  // namespace
}  // namespace fragsim
