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
  std::vector<std::uint32_t> vbeg;     ///< polygon k has vertices vbeg[k] .. vbeg[k+1]-1 (size n+1)
  std::vector<double> vx, vy;          ///< world vertex coordinates, counter-clockwise (unit: cm)
  std::vector<double> cx, cy;          ///< polygon centroids (unit: cm)
  std::vector<double> ux, uy, omega;   ///< polygon velocity (unit: cm/s) and angular velocity (unit: 1/s)
  std::vector<std::uint8_t> body;      ///< 0 = disc A, 1 = disc B
  std::vector<std::int32_t> fragment;  ///< fragment id per polygon; ids ranked by mass, 0 = heaviest
  std::vector<std::uint32_t> fragment_size;  ///< polygon count of each fragment id
  std::vector<std::pair<std::uint32_t, std::uint32_t>> beams;  ///< intact beams (polygon pairs)
  std::vector<std::array<double, 4>> walls; ///< rigid walls: a point (x, y) on the line and the unit normal (nx, ny) into free space (unit: cm)

  [[nodiscard]] std::size_t size() const { return cx.size(); }
};

}  // namespace fragsim
