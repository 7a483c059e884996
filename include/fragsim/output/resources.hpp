#pragma once
// What a run will cost, estimated from its configuration alone, before anything is
// allocated, and the refusal of runs that would not fit the machine: too many polygons
// for its memory, years of CPU time, or outputs larger than the free disk.
#include <filesystem>
#include <string>

#include "fragsim/base/params.hpp"

namespace fragsim {

/// The estimate. Polygons: the discs' area over a^2 (a Voronoi cell has area a^2 on
/// average). Steps: the cap on simulated time over dt, so a run that ends earlier costs
/// less. The coefficients were measured on this code (docs/RELIABILITY.md).
struct ResourceEstimate {
  double polygons = 0.0;      ///< both discs (unit: -)
  double memory = 0.0;        ///< peak resident memory (unit: bytes)
  double body_memory = 0.0;   ///< of which the lattice, the bodies and the world (unit: bytes)
  double dt = 0.0;            ///< time step, from the configuration or a measured fit of the estimate (unit: s)
  double t_cap = 0.0;         ///< cap on simulated time (unit: s)
  double wave_time = 0.0;     ///< one wave crossing L / c of the largest body (unit: s)
  double steps = 0.0;         ///< steps to the cap (unit: -)
  double cpu_seconds = 0.0;   ///< one core, to the cap (unit: s)
  double samples = 0.0;       ///< energy samples to the cap (unit: -)
  double energy_csv = 0.0;    ///< size of energy.csv (unit: bytes)
  double vtk = 0.0;           ///< size of the VTK snapshots (unit: bytes)
};

ResourceEstimate estimate_resources(const RunConfig& cfg);

/// Limits of this machine and invocation. Zero means "from the machine": half of the
/// physical memory, 720 CPU hours (30 days), the free space where the outputs go.
struct ResourceLimits {
  double max_polygons = 0.0;   ///< --max-polygons (unit: -)
  double max_cpu_hours = 0.0;  ///< --max-cpu-hours (unit: h)
  std::filesystem::path out;   ///< output folder, or empty for a run that writes no files
};

/// Throws ConfigError naming the key, the estimate, the limit and what to do when the run
/// would not fit; `what` names the run in the message (e.g. "this run", "the study's R = 30 cm events").
void check_resources(const RunConfig& cfg, const ResourceLimits& limits, const std::string& what = "this run");

}  // namespace fragsim
