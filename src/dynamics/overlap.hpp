#pragma once
// Narrow phase of the contact law (MODEL.md section 4): the intersection of two
// convex polygons and the elastic repulsion it implies. Allocation-free: every
// buffer lives on the stack. Called for every candidate pair of every step.
#include <cstdint>

#include "geometry/geometry.hpp"  // kMaxPolyVerts

namespace fragsim {

/// Geometry of the overlap of polygon i with polygon j.
struct Overlap {
  double area = 0.0;           ///< overlap area A_ov (unit: cm^2); 0 when the polygons do not overlap
  double cx = 0.0, cy = 0.0;   ///< overlap centroid C (unit: cm)
  double nx = 0.0, ny = 0.0;   ///< unit normal, oriented from i to j
  double chord = 0.0;          ///< |P1 P2| when the boundaries cross in exactly two points, else 0 (unit: cm)
  double delta = 0.0;          ///< penetration depth: area / chord, or sqrt(area) when degenerate (unit: cm)
  /// Exact gradient of the area (MODEL.md section 4, revision 2): (gx, gy) = dA/dx_j =
  /// sum over the arcs of j's boundary inside i of nu_m (the chord X_a X_b turned clockwise),
  /// and gq = dA/dphi_j = sum (M_m - c_j) x nu_m (unit: cm, cm^2). By translation and
  /// rotation invariance dA/dx_i = -(gx, gy) and dA/dphi_i = -gq - (c_j - c_i) x (gx, gy).
  double gx = 0.0, gy = 0.0, gq = 0.0;
  int crossings = 0;           ///< points where the two boundaries cross (0: one polygon contains the other)
};

/// What the caller knows of a pair before looking at it; every field is optional. Edge t
/// of a polygon runs from vertex t - 1 to vertex t (t = 0: from the last vertex).
struct PairHint {
  int edge_i = -1;   ///< edge of i tried first as separating axis (a bonded pair's shared edge); -1: the edge facing c_j
  int edge_j = -1;   ///< edge of j tried as axis and cut first (the shared edge); -1: the edge facing c_i
  /// Per edge t of j: half the least cross(e_t, v - a_t) over j's vertices v other than the
  /// edge's ends (e_t the edge vector, a_t its start; rigid, so computed once from the
  /// polygon's local vertices). Enables the shallow rule (overlap.cpp); null: not used.
  const double* shallow_j = nullptr;
  double ri2 = -1.0;  ///< squared circumradius of i about c_i, slightly enlarged; < 0: computed from the vertices
};

/// Overlap of two convex counter-clockwise polygons given by world vertex arrays
/// (xi[k], yi[k]), k < ni, and their centroids (cix, ciy), (cjx, cjy).
/// Returns false (and leaves `out` with area 0) when the areas do not overlap; a
/// cheap separating-axis test rejects most separated pairs before any clipping.
bool convex_overlap(const double* xi, const double* yi, int ni, double cix, double ciy,
                    const double* xj, const double* yj, int nj, double cjx, double cjy,
                    Overlap& out, const PairHint& hint = {});

/// Fills shallow[t], t < n, for the polygon (x[k], y[k]), k < n (see PairHint::shallow_j).
void shallow_table(const double* x, const double* y, int n, double* shallow);

/// Elastic contact force of MODEL.md section 4 for one overlap.
struct ContactForce {
  double fn = 0.0;           ///< magnitude F_n = Y_p h A_ov / L_c (unit: dyn)
  double fx = 0.0, fy = 0.0; ///< force on j (unit: dyn); i receives (-fx, -fy)
  double tq_i = 0.0;         ///< torque on i about its centroid, (C - c_i) x F_i (unit: dyn cm)
  double tq_j = 0.0;         ///< torque on j about its centroid, (C - c_j) x F_j (unit: dyn cm)
  double energy = 0.0;       ///< contact energy estimate U_c = F_n delta / 2 (unit: erg)
};

/// The first version's law (`contact = "kh"`): F_n = Y_p h A / L_c at the overlap centroid
/// along the chord normal. Not the gradient of any potential; kept for comparison.
/// `yh` = Y_p * h (unit: dyn/cm); `inv_Lc` = (1/r_i + 1/r_j) / 2 with r_k = sqrt(A_k / pi) (unit: 1/cm).
ContactForce elastic_contact(const Overlap& ov, double cix, double ciy, double cjx, double cjy,
                             double yh, double inv_Lc);

/// The potential law (`contact = "potential"`, MODEL.md section 4 revision 2):
/// U_c = Y_p h A^2 / (2 L_c l_ij) and its exact gradient. Each partial force -U_c' nu_m acts
/// at its chord midpoint on j and the opposite on i, so momentum and angular momentum are
/// conserved exactly. When no boundaries cross (containment) the gradient vanishes and the
/// pair is pushed apart along c_j - c_i with |F| = U_c' sqrt(A); `contained` says so.
/// `inv_l` = 1 / l_ij (unit: 1/cm). `fn` is |F_j|; ov.nx, ov.ny are not used.
ContactForce potential_contact(const Overlap& ov, double cix, double ciy, double cjx, double cjy, double yh,
                               double inv_Lc, double inv_l, bool& contained);

/// The part of a convex polygon inside a wall, the half-plane {p : dot(n, p - q) < 0}.
struct WallOverlap {
  double area = 0.0;          ///< A, area of the polygon inside the wall (unit: cm^2); 0 when none
  double chord = 0.0;         ///< L, length of the polygon's chord on the wall line (unit: cm); 0 when contained
  double mx = 0.0, my = 0.0;  ///< midpoint of the chord (unit: cm)
  bool contained = false;     ///< the whole polygon is inside the wall (no chord, no gradient)
};

/// Clips the convex counter-clockwise polygon (x[k], y[k]), k < n, with centroid (cx, cy),
/// by the wall through (qx, qy) with unit normal (nx, ny) pointing into the free space.
/// Returns false (and leaves `out` with area 0) when no vertex is strictly inside, or when
/// the area inside is a round-off sliver (at most 1e-14 of the polygon's area).
/// Allocation-free.
bool wall_overlap(const double* x, const double* y, int n, double cx, double cy, double qx, double qy, double nx,
                  double ny, WallOverlap& out);

/// Force and torque of a wall on one polygon, from the potential U = yh A^2 inv_Lc inv_l / 2.
struct WallForce {
  double fx = 0.0, fy = 0.0;  ///< force on the polygon (unit: dyn); the wall receives the opposite
  double tq = 0.0;            ///< torque on the polygon about its centroid (unit: dyn cm)
  double energy = 0.0;        ///< U (unit: erg)
};

/// The wall's potential law: with U' = yh A inv_Lc inv_l, dA/dx = -L n and
/// dA/dphi = -L (m - c) x n (the polygon's boundary inside the wall moves, the chord on the
/// wall line closes the region: by the divergence theorem the rate of change of A under a
/// rigid motion is minus the flux of its velocity through the chord), so the force
/// F = U' L n acts at the chord's midpoint m and the torque is (m - c) x F, the exact
/// gradient. When the polygon is wholly inside (no chord, dA = 0) it is pushed out along n
/// through its centroid with |F| = U' sqrt(A), as potential_contact does for containment
/// (not the gradient of U: the ledger does not close in that state).
WallForce wall_contact(const WallOverlap& o, double cx, double cy, double nx, double ny, double yh, double inv_Lc,
                       double inv_l);

}  // namespace fragsim
