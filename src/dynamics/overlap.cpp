// Narrow phase of the contact law (MODEL.md section 4).
//
// convex_overlap is the hottest function of the simulator: it runs for every
// candidate pair of every step. It is allocation-free (fixed stack buffers), has
// no library calls before the final normal, and one division per crossing point.
//
// Stages:
//  1. Separating-axis rejection, one axis per polygon: the edge of i whose unit
//     outward normal points most towards c_j, and the same for j. Vertices on the
//     edge line count as separated (>= 0), so polygons that share an edge exactly
//     are rejected here whenever the shared edge is the one chosen.
//  2. Sutherland-Hodgman clipping of i by the half-planes of j's edges, starting
//     with the edge the SAT chose for j (it faces i, so for a slight overlap it
//     cuts i to a sliver at once; the SAT has already computed its sides). Lines
//     that cannot reach i's circumscribed disc are skipped unseen, lines that
//     leave every vertex inside are skipped without copying, and a line that
//     leaves nothing strictly inside ends the computation (zero area).
//     Neighbours touching up to round-off stop after the first line (bound on
//     the area of the strip it leaves).
//  3. Area and centroid of the clip polygon (shoelace, relative to its first
//     vertex to keep the round-off independent of the distance to the origin).
//     Overlaps of at most kRelTiny times the smaller polygon's area are touching
//     neighbours, not contacts.
//  4. Crossing points: every edge of the clip polygon carries the polygon it
//     lies on (i or j). A vertex whose incoming and outgoing edges come from
//     different polygons is a point where the two boundaries cross; vertices of
//     i inside j and of j inside i have both edges from the same polygon.
//     Collinear overlapping edges (squares side by side) are handled too: the
//     shared part keeps the tag of i, so its ends are the crossings.
//
// Measured choices (bench/bench_overlap.cpp): branches are kept where the
// hardware predicts them better than a select costs (the crossing test in the
// clip loop; a branch-free version with a division per vertex was slower), and
// made branch-free where they are coin flips (the SAT edge choice, edge tags).
#include "dynamics/overlap.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace fragsim {

namespace {

// Clipping a convex polygon by one half-plane adds at most one vertex, so the
// clip polygon has at most ni + nj <= 2 kMaxPolyVerts vertices. If round-off
// broke convexity a step could add up to n / 2; the buffers hold twice the
// convex bound and a guard in the clipping loop keeps that case in bounds.
constexpr int kMaxClipVerts = 2 * kMaxPolyVerts + 4;
constexpr int kBuf = 2 * kMaxClipVerts;

constexpr double kInf = std::numeric_limits<double>::infinity();

// No contact when the overlap area is at most this fraction of the smaller
// polygon's area: touching neighbours give slivers of round-off size.
constexpr double kRelTiny = 1e-14;

// Edge tags: the polygon the edge leaving a vertex of the clip polygon lies on.
constexpr unsigned char kEdgeOfJ = 0;
constexpr unsigned char kEdgeOfI = 1;

struct OnesTable {
  unsigned char v[kBuf];
  constexpr OnesTable() : v{} {
    for (auto& t : v) t = kEdgeOfI;
  }
};
// Tags of the unclipped polygon i: every edge is an edge of i.
constexpr OnesTable kAllEdgesOfI{};

/// Result of the separating-axis test of one polygon's edges against the other
/// polygon's vertices.
struct SatAxis {
  int to = -1;      ///< the chosen edge runs from vertex to - 1 to vertex to; -1: separated
  double lo = 0.0;  ///< with sides stored: least side of b's vertices for that edge's line
  double hi = 0.0;  ///< with sides stored: greatest side
};

/// The edge of a whose unit outward normal has the largest dot product with
/// (dx, dy), and whether all vertices of b lie on its outer side (>= 0).
///
/// The unit outward normals of a convex polygon turn monotonically, and (dx, dy)
/// lies in the normal cone of a's support vertex in that direction, so the best
/// edge is one of the two edges at the support vertex: a running maximum (short
/// dependency chain) plus one comparison, instead of an argmax over ratios.
/// For a counter-clockwise polygon the outward normal of edge a -> b is
/// (ey, -ex); comparing s/|e| without a square root, s|s|/|e|^2 is monotone in
/// s/|e| and the comparison is cross-multiplied.
///
/// With kStoreSides, side[m] receives the clipping side of b's vertex m for that
/// edge, cross(e, v - a) = -(outward distance times |e|), bit for bit what the
/// clipping loop would compute (IEEE a - b == -(b - a)), so the first clip
/// step needs no side pass of its own.
/// The edge (to - 1 -> to) of a whose unit outward normal has the largest dot product with (dx, dy).
inline int support_edge(const double* ax, const double* ay, int na, double dx, double dy) {
  int top = 0;
  double best = ax[0] * dx + ay[0] * dy;
  for (int k = 1; k < na; ++k) {
    const double h = ax[k] * dx + ay[k] * dy;
    top = h > best ? k : top;
    best = std::max(best, h);
  }
  const int prev = (top == 0 ? na : top) - 1;
  const int next = (top + 1 == na ? 0 : top + 1);
  // Edge prev -> top and edge top -> next.
  const double e1x = ax[top] - ax[prev], e1y = ay[top] - ay[prev];
  const double e2x = ax[next] - ax[top], e2y = ay[next] - ay[top];
  const double s1 = e1y * dx - e1x * dy, s2 = e2y * dx - e2x * dy;
  const bool second = s2 * std::fabs(s2) * (e1x * e1x + e1y * e1y) >
                      s1 * std::fabs(s1) * (e2x * e2x + e2y * e2y);
  // Select by index, not by value: the choice is data-dependent and a branch
  // here would be mispredicted half the time.
  const int pick = -static_cast<int>(second);  // all ones when second
  return top ^ ((top ^ next) & pick);
}

/// Whether all vertices of b lie on the outer side (>= 0) of a's edge (to - 1 -> to).
///
/// With kStoreSides, side[m] receives the clipping side of b's vertex m for that
/// edge, cross(e, v - a) = -(outward distance times |e|), bit for bit what the
/// clipping loop would compute (IEEE a - b == -(b - a)), so the first clip
/// step needs no side pass of its own.
template <bool kStoreSides>
inline SatAxis edge_test(const double* ax, const double* ay, int na, int to, const double* bx, const double* by,
                         int nb, double* side) {
  const int from = (to == 0 ? na : to) - 1;
  const double x0 = ax[from], y0 = ay[from];
  const double nx = ay[to] - y0, ny = x0 - ax[to];
  // Rounding note: for a vertex of b equal to an end of this edge, the products
  // below cancel exactly, so an exactly shared edge gives exactly 0.
  SatAxis r;
  if constexpr (kStoreSides) {
    double lo = kInf, hi = -kInf;
    for (int m = 0; m < nb; ++m) {
      const double s = -(nx * (bx[m] - x0) + ny * (by[m] - y0));
      side[m] = s;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    r.to = hi <= 0.0 ? -1 : to;
    r.lo = lo;
    r.hi = hi;
  } else {
    // Two accumulators: half the dependency chain.
    double lo0 = kInf, lo1 = kInf;
    int m = 0;
    for (; m + 1 < nb; m += 2) {
      lo0 = std::min(lo0, nx * (bx[m] - x0) + ny * (by[m] - y0));
      lo1 = std::min(lo1, nx * (bx[m + 1] - x0) + ny * (by[m + 1] - y0));
    }
    if (m < nb) lo0 = std::min(lo0, nx * (bx[m] - x0) + ny * (by[m] - y0));
    r.to = std::min(lo0, lo1) >= 0.0 ? -1 : to;
  }
  return r;
}

/// The separating-axis test of a's best edge towards (dx, dy) (support_edge) against b.
///
/// The unit outward normals of a convex polygon turn monotonically, and (dx, dy)
/// lies in the normal cone of a's support vertex in that direction, so the best
/// edge is one of the two edges at the support vertex: a running maximum (short
/// dependency chain) plus one comparison, instead of an argmax over ratios.
/// For a counter-clockwise polygon the outward normal of edge a -> b is
/// (ey, -ex); comparing s/|e| without a square root, s|s|/|e|^2 is monotone in
/// s/|e| and the comparison is cross-multiplied.
template <bool kStoreSides>
inline SatAxis sat_axis(const double* ax, const double* ay, int na, double dx, double dy,
                        const double* bx, const double* by, int nb, double* side) {
  return edge_test<kStoreSides>(ax, ay, na, support_edge(ax, ay, na, dx, dy), bx, by, nb, side);
}

/// Twice the signed area of a polygon, relative to (rx, ry).
inline double twice_area(const double* x, const double* y, int n, double rx, double ry) {
  double a2 = 0.0;
  double px = x[n - 1] - rx, py = y[n - 1] - ry;
  for (int k = 0; k < n; ++k) {
    const double qx = x[k] - rx, qy = y[k] - ry;
    a2 += px * qy - py * qx;
    px = qx;
    py = qy;
  }
  return a2;
}

}  // namespace

// Kept in one piece (about 200 lines, four numbered steps): this is the engine's hottest
// function, called for every candidate pair of every step, and its steps share the stack
// buffers and the clip state (which buffer holds the current polygon, the edge tags, the
// SAT's side table); split into functions they would pass all of it by pointer.
bool convex_overlap(const double* xi, const double* yi, int ni, double cix, double ciy,
                    const double* xj, const double* yj, int nj, double cjx, double cjy,
                    Overlap& out, const PairHint& hint) {
  assert(ni >= 3 && ni <= kMaxPolyVerts && nj >= 3 && nj <= kMaxPolyVerts);
  assert(hint.edge_i < ni && hint.edge_j < nj);
  out = Overlap{};
  const double dx = cjx - cix, dy = cjy - ciy;

  // 1. Separating-axis rejection: the hinted edges (a bonded pair's shared edge, found
  // once at set-up) or the edges that face the other centroid. Any edge is a valid axis.
  double side[kBuf];
  const int ti = hint.edge_i >= 0 ? hint.edge_i : support_edge(xi, yi, ni, dx, dy);
  if (edge_test<false>(xi, yi, ni, ti, xj, yj, nj, nullptr).to < 0) return false;
  const int tj = hint.edge_j >= 0 ? hint.edge_j : support_edge(xj, yj, nj, -dx, -dy);
  const SatAxis sj = edge_test<true>(xj, yj, nj, tj, xi, yi, ni, side);
  if (sj.to < 0) return false;

  // The shallow rule. Let f be j's edge of the first clip line and d_f the least depth
  // behind f of j's vertices other than f's two ends (hint.shallow_j[f] holds half of it,
  // in the units of `side`, |e_f| times a depth). If every vertex of i lies less deep than
  // d_f behind f, then i and j overlap in i cut by f and f's two neighbour edges alone:
  //   i ∩ H_f lies in the strip S = {0 <= depth < d_f} (depth is linear, so its maximum
  //   over i is at a vertex). Every other edge of j has both ends at depth >= d_f, so it
  //   does not enter S. The neighbour edges f-1 and f+1 run from an end of f (depth 0) to
  //   a vertex at depth >= d_f, so each meets the line depth = d for any d < d_f at a point
  //   X (resp. Y) of j's boundary. Then H_f ∩ H_{f-1} ∩ H_{f+1} ∩ {depth <= d} is the
  //   quadrilateral with corners f's ends, X and Y (the lines f-1 and f+1 cannot meet at a
  //   depth below d: j would then lie below that depth, but it has a vertex at depth >= d_f),
  //   whose corners are all in j, so by convexity it lies in j. With d the deepest vertex of
  //   i: i ∩ H_f ∩ H_{f-1} ∩ H_{f+1} is in j, and so equals i ∩ j.
  // The halving keeps the rule safe against the round-off of the world coordinates. Bonded
  // neighbours overlap in thin slivers along their shared edge and almost always qualify.
  const bool shallow = hint.shallow_j != nullptr && sj.hi < hint.shallow_j[sj.to];
  const int n_lines = shallow ? std::min(3, nj) : nj;

  // 2. Clip i by j. `c*` point at the current polygon: the input arrays until
  // the first clip line that cuts, then one of the two ping-pong buffers.
  double bufx[2][kBuf], bufy[2][kBuf];
  unsigned char buft[2][kBuf];
  const double* cx = xi;
  const double* cy = yi;
  const unsigned char* ct = kAllEdgesOfI.v;
  int n = ni;
  int dst = 0;

  // Circumradius of i about c_i: a clip line that leaves the whole circle
  // inside cannot cut i, and is skipped without looking at the vertices. For
  // neighbours in contact this skips about half of j's edges.
  double ri2 = hint.ri2;
  if (!(ri2 >= 0.0)) {
    ri2 = 0.0;
    for (int m = 0; m < ni; ++m) {
      const double ux = xi[m] - cix, uy = yi[m] - ciy;
      ri2 = std::max(ri2, ux * ux + uy * uy);
    }
  }

  // Start with the edge of j that faces i, found by the SAT, which has left
  // the sides of i's vertices for it in `side`. For a slight overlap it cuts i
  // down to a sliver at once, and the later lines then work on few vertices.
  // The lines in order: f, f + 1, ..., f - 1; under the shallow rule f, f + 1, f - 1.
  for (int r = 0; r < n_lines; ++r) {
    int k = sj.to + (shallow && r == 2 ? nj - 1 : r);
    k = k >= nj ? k - nj : k;
    const int ka = (k == 0 ? nj : k) - 1;
    // Clip edge a -> b of j; inside is the left side, cross(b - a, p - a) >= 0.
    const double ax = xj[ka], ay = yj[ka];
    const double bx = xj[k], by = yj[k];
    const double ex = bx - ax, ey = by - ay;
    double lo = sj.lo, hi = sj.hi;  // extreme sides
    if (r == 0) {
      // Touching neighbours (a shared edge equal up to round-off) end here
      // instead of after the whole clip. The overlap lies in i, inside the disc
      // of radius r_i about c_i, and in the strip of width hi / |e| along this
      // line, so its area is at most 2 r_i hi / |e|: when that is below the
      // no-contact threshold of step 3, stop. The first test is a cheap
      // necessary condition (pi r_i^2 bounds the area of i from above).
      const double l2 = ex * ex + ey * ey;
      const double bound2 = 4.0 * ri2 * hi * hi;  // (2 r_i hi)^2
      const double api = std::numbers::pi * ri2;
      if (bound2 <= kRelTiny * kRelTiny * api * api * l2) {
        const double amin = 0.5 * std::min(twice_area(xi, yi, ni, cix, ciy),
                                           twice_area(xj, yj, nj, cjx, cjy));
        if (bound2 <= kRelTiny * kRelTiny * amin * amin * l2) return false;
      }
    } else {
      const double sc_i = ex * (ciy - ay) - ey * (cix - ax);  // |e| times the distance of c_i
      if (sc_i > 0.0 && sc_i * sc_i > ri2 * (ex * ex + ey * ey)) {
        continue;
      }
      lo = kInf;
      hi = -kInf;
      for (int m = 0; m < n; ++m) {
        const double s = ex * (cy[m] - ay) - ey * (cx[m] - ax);
        side[m] = s;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    }
    if (lo >= 0.0) continue;     // the line does not cut: nothing to do
    if (hi <= 0.0) return false; // nothing strictly inside: zero area
    // Never reached with convex input (n <= ni + nj); only a polygon grown by
    // round-off could get here, and the output of this step (< 2 n) must fit.
    if (n > kMaxClipVerts) return false;

    double* ox = bufx[dst];
    double* oy = bufy[dst];
    unsigned char* ot = buft[dst];
    int o = 0;
    int p = n - 1;
    double sp = side[p];
    for (int m = 0; m < n; ++m) {
      const double sc = side[m];
      const bool in_p = sp >= 0.0, in_c = sc >= 0.0;
      if (in_p != in_c) {
        // The edge p -> m crosses the clip line: emit the crossing point. If we
        // are entering, the edge leaving it is the rest of p -> m (same tag);
        // if leaving, it runs along the clip line (an edge of j).
        const double t = sp / (sp - sc);
        ox[o] = cx[p] + t * (cx[m] - cx[p]);
        oy[o] = cy[p] + t * (cy[m] - cy[p]);
        static_assert(kEdgeOfJ == 0 && kEdgeOfI == 1);
        ot[o] = static_cast<unsigned char>(ct[p] & -static_cast<int>(in_c));  // in_c ? ct[p] : kEdgeOfJ
        ++o;
      }
      // Vertex m: written always, kept only when inside (no branch).
      ox[o] = cx[m];
      oy[o] = cy[m];
      ot[o] = ct[m];
      o += in_c;
      p = m;
      sp = sc;
    }
    cx = ox;
    cy = oy;
    ct = ot;
    n = o;
    dst ^= 1;
  }
  if (n < 3) return false;

  // 3. Area and centroid, as a fan of triangles from vertex 0.
  const double rx = cx[0], ry = cy[0];
  double a2 = 0.0, sx = 0.0, sy = 0.0;
  double ux = cx[1] - rx, uy = cy[1] - ry;
  for (int m = 2; m < n; ++m) {
    const double vx = cx[m] - rx, vy = cy[m] - ry;
    const double c = ux * vy - uy * vx;
    a2 += c;
    sx += c * (ux + vx);
    sy += c * (uy + vy);
    ux = vx;
    uy = vy;
  }
  const double area = 0.5 * a2;
  // Touching polygons (an exactly shared edge or corner, or one that differs by
  // round-off) give a sliver of round-off size: no contact. The overlap is a
  // subset of both polygons, hence no larger than the smaller one: passing the
  // test against an upper bound of i's area (its circumscribed disc) is enough;
  // the exact areas are only needed when that fails.
  if (!(area > kRelTiny * std::numbers::pi * ri2) &&
      !(area > kRelTiny * 0.5 * twice_area(xi, yi, ni, cix, ciy)) &&
      !(area > kRelTiny * 0.5 * twice_area(xj, yj, nj, cjx, cjy)))
    return false;

  out.area = area;
  const double inv3a2 = 1.0 / (3.0 * a2);
  out.cx = rx + sx * inv3a2;
  out.cy = ry + sy * inv3a2;

  // 4. Crossing points: vertices where the edge tag changes. The edges tagged j are the
  // arcs of j's boundary inside i, walked counter-clockwise; each edge e = q - p adds its
  // outward normal times its length, (e_y, -e_x), to dA/dx_j, and (M - c_j) x that, with M
  // its midpoint, to dA/dphi_j. Over an arc both sums telescope to the arc's chord X_a X_b
  // (the second because (r x (dy, -dx)) = -d(|r|^2 / 2)), which is MODEL.md's formula.
  int n_cross = 0;
  int cross_idx[2] = {0, 0};
  unsigned char tp = ct[n - 1];
  double gx = 0.0, gy = 0.0, gq = 0.0;
  for (int m = 0; m < n; ++m) {
    const unsigned char tc = ct[m];
    if (tc != tp) {
      if (n_cross < 2) cross_idx[n_cross] = m;
      ++n_cross;
    }
    tp = tc;
    if (tc == kEdgeOfJ) {
      const int q = m + 1 == n ? 0 : m + 1;
      const double px = cx[m] - cjx, py = cy[m] - cjy;
      const double qx = cx[q] - cjx, qy = cy[q] - cjy;
      const double ex = qx - px, ey = qy - py;
      gx += ey;
      gy -= ex;
      gq -= 0.5 * ((px + qx) * ex + (py + qy) * ey);  // (M - c_j) x (e_y, -e_x) = -(M - c_j) . e
    }
  }
  out.gx = gx;
  out.gy = gy;
  out.gq = gq;
  out.crossings = n_cross;
  if (n_cross == 2) {
    const double qx = cx[cross_idx[1]] - cx[cross_idx[0]];
    const double qy = cy[cross_idx[1]] - cy[cross_idx[0]];
    const double chord = std::sqrt(qx * qx + qy * qy);
    if (chord > 0.0) {
      const double inv = 1.0 / chord;
      double nx = qy * inv, ny = -qx * inv;
      if (nx * dx + ny * dy < 0.0) {
        nx = -nx;
        ny = -ny;
      }
      out.nx = nx;
      out.ny = ny;
      out.chord = chord;
      out.delta = area * inv;
      return true;
    }
  }
  // Degenerate: containment, touching corners, or more than two crossings.
  const double d = std::sqrt(dx * dx + dy * dy);
  if (d > 0.0) {
    out.nx = dx / d;
    out.ny = dy / d;
  } else {
    out.nx = 1.0;
    out.ny = 0.0;
  }
  out.chord = 0.0;
  out.delta = std::sqrt(area);
  return true;
}

void shallow_table(const double* x, const double* y, int n, double* shallow) {
  for (int t = 0; t < n; ++t) {
    const int a = (t == 0 ? n : t) - 1;
    const double ex = x[t] - x[a], ey = y[t] - y[a];
    double least = kInf;
    for (int v = 0; v < n; ++v) {
      if (v == a || v == t) continue;
      least = std::min(least, ex * (y[v] - y[a]) - ey * (x[v] - x[a]));
    }
    shallow[t] = 0.5 * std::max(least, 0.0);
  }
}

ContactForce elastic_contact(const Overlap& ov, double cix, double ciy, double cjx, double cjy,
                             double yh, double inv_Lc) {
  ContactForce f;
  f.fn = yh * ov.area * inv_Lc;
  f.fx = f.fn * ov.nx;
  f.fy = f.fn * ov.ny;
  // i receives (-fx, -fy) at C: (C - c_i) x (-F) = -((C - c_i) x F).
  const double rix = ov.cx - cix, riy = ov.cy - ciy;
  const double rjx = ov.cx - cjx, rjy = ov.cy - cjy;
  f.tq_i = -(rix * f.fy - riy * f.fx);
  f.tq_j = rjx * f.fy - rjy * f.fx;
  f.energy = 0.5 * f.fn * ov.delta;
  return f;
}

}  // namespace fragsim

namespace fragsim {

ContactForce potential_contact(const Overlap& ov, double cix, double ciy, double cjx, double cjy, double yh,
                               double inv_Lc, double inv_l, bool& contained) {
  ContactForce f;
  const double dU = yh * ov.area * inv_Lc * inv_l;  // U_c' = dU_c/dA
  f.energy = 0.5 * dU * ov.area;
  contained = ov.crossings == 0;
  if (!contained) {
    // F_j = -U_c' dA/dx_j, T_j = -U_c' dA/dphi_j; i gets -F_j at the same points.
    f.fx = -dU * ov.gx;
    f.fy = -dU * ov.gy;
    f.tq_j = -dU * ov.gq;
    const double dx = cjx - cix, dy = cjy - ciy;
    f.tq_i = dU * (ov.gq + dx * ov.gy - dy * ov.gx);
    f.fn = dU * std::sqrt(ov.gx * ov.gx + ov.gy * ov.gy);
    return f;
  }
  // Containment: no gradient. Push apart along the centre line, through the centroids.
  const double dx = cjx - cix, dy = cjy - ciy;
  const double d = std::sqrt(dx * dx + dy * dy);
  const double ux = d > 0.0 ? dx / d : 1.0, uy = d > 0.0 ? dy / d : 0.0;
  f.fn = dU * std::sqrt(ov.area);
  f.fx = f.fn * ux;
  f.fy = f.fn * uy;
  return f;
}

}  // namespace fragsim

namespace fragsim {

bool wall_overlap(const double* x, const double* y, int n, double cx, double cy, double qx, double qy, double nx,
                  double ny, WallOverlap& out) {
  assert(n >= 3 && n <= kMaxPolyVerts);
  out = WallOverlap{};
  double side[kMaxPolyVerts];
  int inside = 0;
  for (int k = 0; k < n; ++k) {
    side[k] = nx * (x[k] - qx) + ny * (y[k] - qy);
    inside += side[k] < 0.0;
  }
  if (inside == 0) return false;
  // Shoelace of the clipped polygon (the vertices inside and the crossing points, in order)
  // and of the whole polygon, both relative to the centroid; the chord's ends are the
  // crossing points farthest apart along the wall line (t = n turned counter-clockwise).
  const double tx = -ny, ty = nx;
  double a2 = 0.0, a2_poly = 0.0;
  double fx = 0.0, fy = 0.0, lx = 0.0, ly = 0.0;  // first and last emitted vertex, relative to c
  bool have = false;
  double t_lo = kInf, t_hi = -kInf, lo_x = 0.0, lo_y = 0.0, hi_x = 0.0, hi_y = 0.0;
  const auto emit = [&](double ux, double uy) {
    if (have) {
      a2 += lx * uy - ly * ux;
    } else {
      fx = ux;
      fy = uy;
      have = true;
    }
    lx = ux;
    ly = uy;
  };
  int p = n - 1;
  double px = x[p] - cx, py = y[p] - cy, sp = side[p];
  for (int m = 0; m < n; ++m) {
    const double mx = x[m] - cx, my = y[m] - cy, sm = side[m];
    a2_poly += px * my - py * mx;
    const bool in_p = sp < 0.0, in_m = sm < 0.0;
    if (in_p != in_m) {
      const double t = sp / (sp - sm);
      const double ux = px + t * (mx - px), uy = py + t * (my - py);
      emit(ux, uy);
      const double s = tx * ux + ty * uy;
      if (s < t_lo) {
        t_lo = s;
        lo_x = ux;
        lo_y = uy;
      }
      if (s > t_hi) {
        t_hi = s;
        hi_x = ux;
        hi_y = uy;
      }
    }
    if (in_m) emit(mx, my);
    px = mx;
    py = my;
    sp = sm;
  }
  a2 += lx * fy - ly * fx;
  const double area = 0.5 * a2;
  if (!(area > kRelTiny * 0.5 * a2_poly)) return false;
  out.area = area;
  if (inside == n) {
    out.contained = true;
    out.mx = cx;
    out.my = cy;
    return true;
  }
  const double dx = hi_x - lo_x, dy = hi_y - lo_y;
  out.chord = std::sqrt(dx * dx + dy * dy);
  out.mx = cx + 0.5 * (lo_x + hi_x);
  out.my = cy + 0.5 * (lo_y + hi_y);
  return true;
}

WallForce wall_contact(const WallOverlap& o, double cx, double cy, double nx, double ny, double yh, double inv_Lc,
                       double inv_l) {
  WallForce f;
  const double dU = yh * o.area * inv_Lc * inv_l;  // U' = dU/dA
  f.energy = 0.5 * dU * o.area;
  const double F = o.contained ? dU * std::sqrt(o.area) : dU * o.chord;
  f.fx = F * nx;
  f.fy = F * ny;
  f.tq = (o.mx - cx) * f.fy - (o.my - cy) * f.fx;
  return f;
}

}  // namespace fragsim
