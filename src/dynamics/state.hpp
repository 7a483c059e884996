#pragma once
// The hot state of the engine, structure of arrays. Stage functions take these
// arrays; nothing here allocates once the world is built.
#include <cstdint>
#include <vector>

#include "dynamics/beam.hpp"

namespace fragsim {

/// Rigid polygons. Index k is the same polygon in every array.
struct Polygons {
  // State (changes every step).
  std::vector<double> x, y, phi;     ///< centroid (unit: cm) and orientation (unit: rad)
  std::vector<double> vx, vy, w;     ///< velocity (unit: cm/s) and angular velocity (unit: rad/s)
  std::vector<double> fx, fy, tq;    ///< force (unit: dyn) and torque (unit: dyn cm) of the current state
  // Constants.
  std::vector<double> m, J;          ///< mass (unit: g), moment of inertia about the centroid (unit: g cm^2)
  std::vector<double> inv_m, inv_J;  ///< their inverses
  std::vector<double> area;          ///< (unit: cm^2)
  std::vector<double> inv_r;         ///< 1 / r_k, r_k = sqrt(A_k / pi) (unit: 1/cm)
  std::vector<double> r_bound;       ///< largest centroid-to-vertex distance (unit: cm)
  std::vector<std::uint8_t> body;    ///< 0 = disc A, 1 = disc B
  // Shape: vertices relative to the centroid at phi = 0, counter-clockwise, CSR.
  std::vector<std::uint32_t> vbeg;   ///< size n + 1
  std::vector<double> lx, ly;        ///< local vertex coordinates (unit: cm)
  std::vector<double> wx, wy;        ///< world vertex coordinates of the current state (unit: cm)

  [[nodiscard]] std::size_t size() const { return x.size(); }
};

/// Intact beams, kept compact and in ascending order of their original index `id`
/// (a break removes a beam from every array, preserving the order).
struct Beams {
  std::vector<std::uint32_t> id;     ///< original index (0 .. N_c - 1)
  std::vector<std::uint32_t> i, j;   ///< the two polygons, i < j
  std::vector<double> L0;            ///< rest length (unit: cm)
  std::vector<double> alpha0;        ///< rest angle of c_j - c_i (unit: rad)
  std::vector<double> phi_i0, phi_j0;///< rest orientations of the polygons (unit: rad)
  std::vector<double> k_a;           ///< axial stiffness Y_b S / L0 (unit: dyn/cm)
  std::vector<double> k_s;           ///< 6 Y_b I / (L0 (1 + Phi)) (unit: dyn cm)
  std::vector<double> k_q;           ///< 2 Y_b I / L0 (unit: dyn cm)

  [[nodiscard]] std::size_t size() const { return id.size(); }
  /// The constants of beam b, as the beam law takes them.
  [[nodiscard]] BeamConst constants(std::size_t b) const {
    return BeamConst{L0[b], alpha0[b], phi_i0[b], phi_j0[b], k_a[b], k_s[b], k_q[b]};
  }
};

}  // namespace fragsim
