#pragma once
// Snapshots as VTK XML PolyData (.vtp, ASCII) and a ParaView collection (.pvd).
// Cell data: fragment id, body, velocity (3-vector), angular velocity. The beams and the walls
// go to files of their own (lines), and a .pvd holds the three as parts.
#include <filesystem>
#include <utility>
#include <vector>

#include "fragsim/base/snapshot.hpp"

namespace fragsim {

void write_vtp(const Snapshot& s, const std::filesystem::path& path);
/// The intact beams of a snapshot as VTK lines between the polygons' centroids (the points,
/// one per polygon, with point data `fragment` and `body`), with the terms of the breaking
/// rule as cell data: `strain`, `rotation` (unit: rad), `stretch_term`, `bend_term`, `load`.
void write_beams_vtp(const Snapshot& s, const std::filesystem::path& path);
/// The rigid walls of a snapshot as VTK lines: each wall's line across the square of side
/// `extent` (unit: cm) centred on (cx, cy), with its unit normal into free space as cell data
/// `normal`. A snapshot without walls gives a file with no cells.
void write_walls_vtp(const Snapshot& s, double cx, double cy, double extent, const std::filesystem::path& path);
/// `entries`: (time in s, file name relative to the .pvd's folder).
void write_pvd(const std::vector<std::pair<double, std::string>>& entries, const std::filesystem::path& path);
/// A collection of several parts per time (ParaView opens it as a multiblock data set, one
/// block per part): `entries` are (time in s, part number, file name).
struct PvdEntry {
  double time = 0.0;  ///< (unit: s)
  int part = 0;       ///< 0 polygons, 1 beams, 2 walls in fragsim's runs
  std::string file;   ///< relative to the .pvd's folder
};
void write_pvd(const std::vector<PvdEntry>& entries, const std::filesystem::path& path);

}  // namespace fragsim
