#pragma once
// Set-ups (docs/EXPERIMENTS.md): each experiment builds its bodies, places them, gives them
// their velocities and tells the run the few things it needs (the length of a wave crossing,
// whether the bodies are engaged from the start), and, from the configuration alone, how big
// its bodies will be and the line that names it. The run, the engine and the outputs do not
// know which set-up they run: they see bodies, walls and velocities, and ask the set-up the rest.
#include <memory>
#include <string>
#include <vector>

#include "dynamics/world.hpp"
#include "fragsim/base/params.hpp"
#include "geometry/geometry.hpp"

namespace fragsim {

/// The bodies of one run, placed, and what the run needs to know about them.
struct SetupPlan {
  std::vector<BodyGeometry> bodies;       ///< body k, in the frame its placement offsets
  std::vector<BodyPlacement> placements;  ///< one per body; geometry points into `bodies`
  std::vector<HalfPlaneWall> walls;       ///< rigid immovable walls (the "wall" set-up)
  double size = 0.0;                      ///< L of the wave-crossing time L / c (unit: cm)
  bool engaged_at_start = false;          ///< true: the end rule's "first contact" is t = 0
};

/// What a set-up's bodies will be, from the configuration alone, before anything is built
/// (the resource estimate of a run that may be refused).
struct SetupExtent {
  double area = 0.0;           ///< of every body together (unit: cm^2)
  double lattice_cells = 0.0;  ///< sites of the lattices the bodies are cut from (unit: -)
  double size = 0.0;           ///< L of the wave-crossing time L / c, the plan's size (unit: cm)
};

class Setup {
 public:
  virtual ~Setup() = default;
  /// Builds and places the bodies of `cfg` at rest. Throws ConfigError, naming the key, when
  /// they cannot be placed (bodies that miss each other, a charge without polygons).
  [[nodiscard]] virtual SetupPlan plan(const RunConfig& cfg) const = 0;
  /// Sets every polygon's velocity and spin for the set-up's speed v0 (collision.v0); the
  /// run's E_0 is the kinetic energy that follows.
  virtual void set_speed(World& w, const RunConfig& cfg, double v0) const = 0;
  /// M_eff = 2 E_0 / v0^2 (unit: g): the study's eta = v0 / sqrt(2 E_b / M_eff) is then
  /// sqrt(E_0 / E_b) for every set-up. Called after set_speed.
  [[nodiscard]] virtual double effective_mass(const World& w, double v0) const = 0;
  /// The bodies' area, lattice sites and size L (= plan(cfg).size), without building them.
  [[nodiscard]] virtual SetupExtent extent(const RunConfig& cfg) const = 0;
  /// One line that names the run in its pictures: the set-up, its sizes and its speed.
  [[nodiscard]] virtual std::string title(const RunConfig& cfg) const = 0;
};

/// The set-up named by setup.kind ("collision", "wall", "explosion", "projectile").
std::unique_ptr<Setup> make_setup(const std::string& kind);

// The set-ups, one file each (src/setup/<kind>.cpp).
std::unique_ptr<Setup> collision_setup();
std::unique_ptr<Setup> wall_setup();
std::unique_ptr<Setup> explosion_setup();
std::unique_ptr<Setup> projectile_setup();

// ---------------------------------------------------------------- shared by the set-ups

/// The smallest distance that the polygons of `moving` (body geometry plus offset) travel
/// along the unit direction `dir` before one of them meets a polygon of `target`; infinity
/// when they miss. Vertices against edges both ways, as a ray cast.
double gap_along(const BodyGeometry& moving, Vec2 moving_offset, const BodyGeometry& target, Vec2 target_offset,
                 Vec2 dir);

/// Sites of the square lattice a disc of radius R is cut from, lattice constant a (unit: -).
double disc_lattice_cells(double R, double a);

/// The extent of one disc of radius collision.R_A (the wall and explosion set-ups).
SetupExtent one_disc_extent(const RunConfig& cfg);

/// 2 K / v0^2 of the world's current motion (unit: g): M_eff of a set-up whose E_0 is not a
/// simple mass times v0^2 / 2.
double effective_mass_of_motion(const World& w, double v0);

}  // namespace fragsim
