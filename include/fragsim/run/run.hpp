#pragma once
// One run of a set-up (two discs by default; a disc on a wall, an explosion, a projectile:
// docs/EXPERIMENTS.md), from its definition to its result (MODEL.md 6-9).
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fragsim/base/params.hpp"
#include "fragsim/base/records.hpp"

namespace fragsim {

struct Snapshot;

/// A run that went wrong after it started (NaN, runaway energy). what() says what to change.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Progress of a running collision, for a progress bar.
struct Progress {
  double time = 0.0, t_cap = 0.0;     ///< simulated time and its cap (unit: s)
  double earliest_end = 0.0;          ///< last break + t_quiet: the run cannot end before (unit: s)
  std::uint64_t steps = 0;
  std::uint32_t broken = 0;
  int phase = 1;                      ///< 1 = collision, 2 = relaxation (MODEL.md section 7)
  double wall = 0.0;                  ///< wall time so far (unit: s)
  double steps_per_second = 0.0;
};

/// The state of a run at one moment of its end rule (MODEL.md section 7).
struct PhaseEnd {
  double time = -1.0;           ///< (unit: s); -1 if the phase did not end
  std::string rule;             ///< what ended it: "quiet", "t_1", "relaxed", "time cap"
  double E_R = 0.0;             ///< released energy so far (unit: erg)
  std::uint32_t broken = 0;     ///< beams broken so far
  std::uint32_t fragments = 0;  ///< fragments at that moment
};

struct RunResult {
  // Derived quantities.
  std::string setup;                    ///< setup.kind of the run
  std::uint32_t polygons_A = 0, polygons_B = 0;  ///< body 0 (disc A; the block) and body 1 (disc B; the projectile), 0 if absent
  std::uint32_t N_c_A = 0, N_c_B = 0;   ///< beams of the intact bodies
  std::uint32_t N_c_breakable = 0;      ///< beams that can break (all but a rigid projectile's): E_b = N_c_breakable E_s
  double M_A = 0.0, M_B = 0.0;          ///< (unit: g)
  double M_eff = 0.0;                   ///< 2 E_0 / v0^2: the mass of the set-up's motion (unit: g)
  double E_0 = 0.0;                     ///< (unit: erg)
  double dt = 0.0, dt_estimate = 0.0;   ///< used and largest stable time step (unit: s)
  double wave_time = 0.0;               ///< 2 R / c with c = sqrt(Y_b / rho), R the larger radius (unit: s)
  double t_quiet = 0.0, t_cap = 0.0;    ///< (unit: s)
  std::uint64_t steps = 0;
  double t_sim = 0.0;                   ///< simulated time (unit: s)
  double wall = 0.0;                    ///< wall time (unit: s)
  bool relaxed = false;                 ///< false: the time cap ended the run
  std::string relax;                    ///< run.relax of the run: "damped" or "none"
  double t_1 = 0.0, gamma = 0.0;        ///< phase-1 limit (unit: s) and relaxation damping rate (unit: 1/s)
  PhaseEnd phase1;                      ///< the end of the collision phase ("quiet" or "t_1"; the run's end for relax = none)
  PhaseEnd end;                         ///< the end of the run ("relaxed", "quiet" or "time cap")
  std::uint32_t breaks_phase2 = 0;      ///< beams broken in the relaxation phase
  std::uint64_t contained_contacts = 0; ///< contact evaluations that used the containment fallback
  double first_contact = -1.0;          ///< time the discs first touched (unit: s), -1 if never
  // Outcome.
  double E_R = 0.0;                     ///< released energy (unit: erg)
  std::uint32_t broken_A = 0, broken_B = 0;
  double wall_impulse_x = 0.0, wall_impulse_y = 0.0;  ///< impulse the bodies gave the wall (unit: g cm/s); 0 without one
  EnergySample final_energy;
  double max_rel_error = 0.0;           ///< largest |error| / E_0 over the samples
  std::vector<EnergySample> energy;
  std::vector<BreakRecord> breaks;
  std::vector<Fragment> fragments;  ///< heaviest first
  double profile_beams = 0.0, profile_contacts = 0.0, profile_broad = 0.0, profile_integrate = 0.0;  ///< (unit: s)
};

struct RunHooks {
  std::function<void(const Progress&)> on_progress;       ///< called about twice a second
  std::function<void(const Snapshot&)> on_snapshot;       ///< called at snapshot times (run.snapshots)
  std::function<void(const Snapshot&)> on_final;          ///< called once with the final state
  bool stop_at_first_break = false;  ///< end the run in the step of the first break (threshold search)
  /// Every checkpoint_every steps (> 0; run.checkpoint_every), after the end rule has let the
  /// run go on: the run's whole state as an opaque image. Simulation::run(hooks, &image) on a
  /// Simulation of the same configuration and code version continues from there, bit for bit.
  std::uint64_t checkpoint_every = 0;
  std::function<void(const std::string&)> on_checkpoint;
};

/// A run set up and checked, not yet run: the bodies of cfg.setup.kind (two discs, a disc
/// on a wall, an explosion, a projectile), placed and moving. Construction does every check
/// of the set-up path (e.g. a dt above the stability estimate, bodies that miss each other)
/// and throws ConfigError.
class Simulation {
 public:
  explicit Simulation(const RunConfig& cfg);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  [[nodiscard]] const RunConfig& config() const { return cfg_; }
  [[nodiscard]] std::uint32_t polygons() const;                   ///< every body
  [[nodiscard]] std::uint32_t polygons_of(int body) const;        ///< of body 0 (disc A) or 1 (disc B); 0 if absent
  [[nodiscard]] double dt() const;                                ///< the time step of the run (unit: s)
  [[nodiscard]] double dt_estimate() const;                       ///< the largest stable time step (unit: s)
  [[nodiscard]] double E_0() const { return E_0_; }
  [[nodiscard]] double wave_time() const { return wave_time_; }
  [[nodiscard]] double t_quiet() const { return t_quiet_; }
  [[nodiscard]] double t_cap() const { return t_cap_; }
  [[nodiscard]] double t_1() const { return t_1_; }
  [[nodiscard]] double gamma() const { return gamma_; }
  [[nodiscard]] std::uint32_t N_c() const;   ///< beams that can break, of every intact body
  [[nodiscard]] double total_mass() const;   ///< of every body (unit: g)
  /// M_eff = 2 E_0 / v0^2 (unit: g): for two discs M_A + M_B, for the wall M_A, for the
  /// projectile M_B, for the explosion that of its velocity field. eta = v0 / sqrt(2 E_b / M_eff).
  [[nodiscard]] double effective_mass() const;

  /// Sets the set-up's speed (collision.v0: each disc's, the projectile's, the radial speed at
  /// r_0 of the explosion) before the run, and E_0 with it.
  void set_speed(double v0);

  /// Runs to relaxation or to the time cap. Throws SimulationError on a blow-up. With
  /// `resume` (an image from RunHooks::on_checkpoint), continues from that state instead of
  /// the start: the result, the snapshots and the checkpoints after it are those of the run
  /// that was never stopped. Throws std::runtime_error for an image that does not fit.
  RunResult run(const RunHooks& hooks = {}, const std::string* resume = nullptr);

 private:
  struct Engine;                  // the set-up and the engine's state (defined in src/run/simulation.cpp)
  friend struct SimulationAccess;  // the engine's state, for the tests (src/run/world_access.hpp)
  RunConfig cfg_;
  std::unique_ptr<Engine> engine_;
  bool engaged_at_start_ = false;
  double E_0_ = 0.0, wave_time_ = 0.0, t_quiet_ = 0.0, t_cap_ = 0.0, t_1_ = 0.0, gamma_ = 0.0;
};

/// The name of Simulation before it ran every set-up; kept so that programs written against it build.
using Collision [[deprecated("fragsim::Collision is fragsim::Simulation, the run of every set-up")]] = Simulation;

}  // namespace fragsim
