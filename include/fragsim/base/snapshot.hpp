#pragma once
// A copy of the state for output. I/O and pictures read snapshots, never the live
// arrays of the engine.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fragsim {

struct Snapshot {
  double time = 0.0;                   ///< simulated time (unit: s)
  std::uint64_t step = 0;              ///< steps taken to this state
  std::vector<std::uint32_t> vbeg;     ///< polygon k has vertices vbeg[k] .. vbeg[k+1]-1 (size n+1)
  std::vector<double> vx, vy;          ///< world vertex coordinates, counter-clockwise (unit: cm)
  std::vector<double> cx, cy;          ///< polygon centroids (unit: cm)
  std::vector<double> ux, uy, omega;   ///< polygon velocity (unit: cm/s) and angular velocity (unit: 1/s)
  std::vector<std::uint8_t> body;      ///< 0 = disc A, 1 = disc B
  std::vector<std::int32_t> fragment;  ///< fragment id per polygon; ids ranked by mass, 0 = heaviest
  std::vector<std::uint32_t> fragment_size;  ///< polygon count of each fragment id
  std::vector<double> mass, radius;    ///< polygon mass (unit: g) and equivalent radius sqrt(A / pi) (unit: cm)
  std::vector<double> phi;             ///< polygon orientation (unit: rad), 0 at the start
  std::vector<std::pair<std::uint32_t, std::uint32_t>> beams;  ///< intact beams (polygon pairs)
  /// Per intact beam, the terms of the breaking rule (MODEL.md section 3) in this state:
  /// strain (L - L0) / L0 (+ = stretched), the larger end rotation max(|theta_i|, |theta_j|)
  /// (unit: rad), the stretching term (eps_+ / t_eps)^2, the bending term
  /// max(|theta_i|, |theta_j|) / t_theta, and their sum p (the beam breaks at p >= 1).
  std::vector<double> beam_strain, beam_rotation, beam_stretch_term, beam_bend_term, beam_load;
  std::vector<std::array<double, 4>> walls; ///< rigid walls: a point (x, y) on the line and the unit normal (nx, ny) into free space (unit: cm)

  [[nodiscard]] std::size_t size() const { return cx.size(); }
};

}  // namespace fragsim
