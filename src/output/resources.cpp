#include "fragsim/output/resources.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "fragsim/config/config.hpp"
#include "setup/setup.hpp"

namespace fragsim {

namespace {

// Measured on this code (docs/RELIABILITY.md): peak memory of R = 10 and 20 cm pairs,
// VTK and CSV sizes of an R = 5 cm run, the time-step estimate of the default lattice.
constexpr double kBaseMemory = 32e6;         ///< the process without a body (unit: bytes)
constexpr double kBytesPerLatticeCell = 6e3; ///< tessellation and world, per cell of the lattice (unit: bytes)
constexpr double kBytesPerSample = 80.0;     ///< one energy sample held in memory (unit: bytes)
constexpr double kCsvBytesPerSample = 200.0; ///< one row of energy.csv (unit: bytes)
/// One polygon in one snapshot's files: its polygon and beams .vtp, XYZ line and bonds (measured
/// at R = 10 cm: 335 + 326 + 164 + 280 bytes), rounded up (unit: bytes).
constexpr double kVtkBytesPerPolygon = 1200.0;
/// dt_estimate / (a sqrt(rho / Y)); measured 0.21 at R = 5 cm to 0.14 at R = 15 cm (the
/// smallest cell sets it, so it falls slowly as the bodies grow); a low value errs towards
/// more steps.
constexpr double kDtCoefficient = 0.12;
constexpr double kPolygonStepsPerSecond = 5e5; ///< one core; measured 0.8-1.2e6 (BENCHMARKS.md)
constexpr double kDefaultCpuHours = 720.0;

double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : INFINITY;
}

/// Free bytes on the file system that holds `p` (or its nearest existing parent).
double free_space(std::filesystem::path p) {
  std::error_code ec;
  p = std::filesystem::absolute(p, ec);
  while (!p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  struct statvfs s {};
  if (p.empty() || statvfs(p.c_str(), &s) != 0) return INFINITY;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

std::string bytes(double b) {
  char buf[64];
  if (b >= 1e12) std::snprintf(buf, sizeof buf, "%.3g TB", b / 1e12);
  else if (b >= 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  return buf;
}

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string hours(double s) {
  char buf[64];
  if (s >= 2.0 * 365.25 * 86400.0) std::snprintf(buf, sizeof buf, "%.3g years", s / (365.25 * 86400.0));
  else if (s >= 2.0 * 86400.0) std::snprintf(buf, sizeof buf, "%.3g days", s / 86400.0);
  else std::snprintf(buf, sizeof buf, "%.3g hours", s / 3600.0);
  return buf;
}

}  // namespace

ResourceEstimate estimate_resources(const RunConfig& cfg) {
  const double a = cfg.lattice.a;
  const MaterialDef& m = cfg.material;
  const RunDef& run = cfg.run;
  ResourceEstimate e;
  // The bodies' area and size L (of the wave-crossing time L / c) from the set-up, before
  // anything is built.
  const SetupExtent x = make_setup(cfg.setup.kind)->extent(cfg);
  const double area = x.area, lattice_cells = x.lattice_cells, L = x.size;
  e.polygons = area / (a * a);
  const double wave_time = L / std::sqrt(m.Y_b / m.rho);
  e.wave_time = wave_time;
  e.dt = run.dt > 0.0 ? run.dt
                      : run.c_dt * kDtCoefficient * a * std::sqrt(m.rho / std::max(m.Y_b, m.polygon_modulus()));
  e.t_cap = run.t_cap > 0.0 ? run.t_cap : 40.0 * wave_time;
  e.steps = e.t_cap / e.dt;
  e.cpu_seconds = e.polygons * e.steps / kPolygonStepsPerSecond;
  const double every = run.sample_every > 0 ? run.sample_every : std::max(1.0, std::round(wave_time / 50.0 / e.dt));
  e.samples = e.steps / every;
  e.body_memory = kBaseMemory + kBytesPerLatticeCell * lattice_cells;
  e.memory = e.body_memory + kBytesPerSample * e.samples;
  e.energy_csv = kCsvBytesPerSample * e.samples;
  e.vtk = run.snapshots > 0 ? kVtkBytesPerPolygon * e.polygons * run.snapshots * (e.t_cap / wave_time) : 0.0;
  return e;
}

void check_resources(const RunConfig& cfg, const ResourceLimits& limits, const std::string& what) {
  const ResourceEstimate e = estimate_resources(cfg);
  const std::string size = "collision.R_A = " + num(cfg.collision.R_A) + " cm, R_B = " +
                           num(cfg.collision.radius_B()) + " cm, lattice.a = " + num(cfg.lattice.a) + " cm";
  const double half_memory = 0.5 * physical_memory();
  if (limits.max_polygons > 0.0) {
    if (e.polygons > limits.max_polygons)
      throw ConfigError(what + " has about " + num(e.polygons) + " polygons (" + size + "), more than --max-polygons " +
                        num(limits.max_polygons) + ". Use smaller discs or a larger lattice.a, or raise --max-polygons.");
  } else if (e.body_memory > half_memory) {
    throw ConfigError(what + " needs about " + bytes(e.body_memory) + " of memory for its " + num(e.polygons) +
                      " polygons (" + size + "), more than half of this machine's " + bytes(2.0 * half_memory) +
                      ". Use smaller discs or a larger lattice.a, or pass --max-polygons N to run it anyway.");
  }
  const double max_h = limits.max_cpu_hours > 0.0 ? limits.max_cpu_hours : kDefaultCpuHours;
  const std::string cap = cfg.run.t_cap > 0.0 ? "run.t_cap = " + num(cfg.run.t_cap) + " s"
                                              : "the default cap of 40 wave crossings, " + num(e.t_cap) + " s,";
  if (e.cpu_seconds > 3600.0 * max_h) {
    throw ConfigError(what + " could take " + hours(e.cpu_seconds) + " of CPU time: " + cap + " at dt = " +
                      num(e.dt) + " s is " + num(e.steps) + " steps of " + num(e.polygons) +
                      " polygons, more than the limit of " + num(max_h) +
                      " CPU hours. Lower run.t_cap (0 means 40 wave crossings 2R/c; a damped run usually ends "
                      "well before), or pass --max-cpu-hours H.");
  }
  if (e.memory - e.body_memory > half_memory) {
    throw ConfigError("run.sample_every = " + std::to_string(cfg.run.sample_every) + " with " + cap + " keeps about " +
                      num(e.samples) + " energy samples in memory, about " + bytes(e.memory - e.body_memory) +
                      ", more than half of this machine's " + bytes(2.0 * half_memory) +
                      ". Raise run.sample_every (0 means 50 samples per wave crossing 2R/c) or lower run.t_cap.");
  }
  if (limits.out.empty()) return;
  const double disk = free_space(limits.out);
  if (e.energy_csv > disk)
    throw ConfigError("run.sample_every = " + std::to_string(cfg.run.sample_every) + " gives about " +
                      num(e.samples) +
                      " energy samples, an energy.csv of about " + bytes(e.energy_csv) + ", more than the " +
                      bytes(disk) + " free at " + limits.out.string() +
                      ". Raise run.sample_every (0 means 50 samples per wave crossing 2R/c).");
  if (e.vtk + e.energy_csv > disk)
    throw ConfigError("run.snapshots = " + std::to_string(cfg.run.snapshots) + " per wave crossing writes about " +
                      num(e.vtk / (kVtkBytesPerPolygon * e.polygons)) + " snapshots (VTK, XYZ and bond files), about " + bytes(e.vtk) +
                      ", more than the " + bytes(disk) + " free at " + limits.out.string() +
                      ". Lower run.snapshots or lower run.t_cap, or free disk space.");
}

}  // namespace fragsim
