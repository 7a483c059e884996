#pragma once
// Particle files for OVITO (and ASE, pandas, ...): one snapshot's polygons as an extended
// XYZ frame, and its intact beams as a LAMMPS "dump local" frame (docs/OUTPUTS.md says how
// to open them). Units are those of fragsim: cm, g, s.
#include <cstdint>
#include <filesystem>

#include "fragsim/base/snapshot.hpp"

namespace fragsim {

/// One extended XYZ frame: a line with the count, a comment line of key=value pairs
/// (Lattice: the bounding box of the vertices, non-periodic; Origin; Properties; Time in s;
/// step), then one line per polygon with the columns
///   id (1-based), body (0 = disc A, 1 = disc B), fragment (0 = heaviest), pos (x y 0, cm),
///   velo (cm/s, 3 components), omega (rad/s, the z component), phi (rad), mass (g),
///   radius (cm, sqrt(A / pi)).
void write_extxyz(const Snapshot& s, std::uint64_t step, const std::filesystem::path& path);

/// One LAMMPS dump local frame of the intact beams: ITEM: TIMESTEP, ITEM: NUMBER OF
/// ENTRIES, ITEM: BOX BOUNDS (as the XYZ frame's box), then ITEM: ENTRIES with the columns
///   index (1-based) batom1 batom2 (the polygons' ids as in the XYZ file) strain rotation
///   stretch_term bend_term load  (the terms of the breaking rule, Snapshot's beam arrays).
void write_bonds_dump(const Snapshot& s, std::uint64_t step, const std::filesystem::path& path);

}  // namespace fragsim
