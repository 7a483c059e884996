#pragma once
// The world: polygons, beams, the broad phase and the constants every stage needs.
// The step is a sequence of named stages over plain arrays (docs/ARCHITECTURE.md):
//   kick_half -> drift -> update_vertices -> beams_and_breaking -> broad_phase
//   -> contacts -> kick_half
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "dynamics/beam.hpp"
#include "dynamics/broadphase.hpp"
#include "dynamics/state.hpp"
#include "fracture/breaking.hpp"
#include "fragsim/params.hpp"
#include "fragsim/vec2.hpp"
#include "geometry/geometry.hpp"

namespace fragsim {

/// A body placed in the world: its geometry translated by `offset`, moving with `velocity`.
struct BodyPlacement {
  const BodyGeometry* geometry = nullptr;
  Vec2 offset;      ///< (unit: cm)
  Vec2 velocity;    ///< (unit: cm/s)
};

/// Constants of the contact law and the dissipation options.
struct ContactParams {
  double yh = 0.0;        ///< Y_p h (unit: dyn/cm)
  double gamma_n = 0.0;   ///< normal damping (unit: 1/s)
  double mu = 0.0;        ///< Coulomb friction coefficient
  double v_slip = 1.0;    ///< regularisation speed of friction (unit: cm/s)
};

/// Energy ledger terms at one instant (MODEL.md section 9), all in erg.
struct Ledger {
  double time = 0.0;
  double K = 0.0, U_beams = 0.0, U_contacts = 0.0, E_R = 0.0, E_diss = 0.0;
  double E_0 = 0.0;
  [[nodiscard]] double total() const { return K + U_beams + U_contacts + E_R + E_diss; }
  [[nodiscard]] double error() const { return E_0 - total(); }
  [[nodiscard]] double rel_error() const { return E_0 > 0 ? std::abs(error()) / E_0 : std::abs(error()); }
};

/// Per-stage wall time accumulated over a run (unit: s).
struct StageProfile {
  double integrate = 0.0, beams = 0.0, broad_phase = 0.0, contacts = 0.0;
};

class World {
 public:
  World(std::span<const BodyPlacement> bodies, const MaterialDef& material);

  // --- state (read by stages, analysis and output) ---
  Polygons poly;
  Beams beams;
  std::uint32_t n_beams_initial = 0;          ///< N_c over all bodies
  std::vector<std::uint32_t> beams_per_body;  ///< N_c of each body
  std::vector<std::uint32_t> polys_per_body;
  std::vector<double> mass_per_body;          ///< (unit: g)

  double time = 0.0;           ///< (unit: s)
  std::uint64_t steps = 0;
  double dt = 0.0;             ///< (unit: s); set by set_dt
  double E_R = 0.0;            ///< released energy (unit: erg)
  double E_diss = 0.0;         ///< dissipated by damping and friction (unit: erg)
  double U_beams = 0.0;        ///< of the current state (unit: erg)
  double U_contacts = 0.0;     ///< of the current state (unit: erg)
  std::vector<BreakRecord> breaks;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts;  ///< overlapping pairs of the current state
  bool bodies_touch = false;   ///< some contact joins polygons of different bodies now
  StageProfile profile;
  bool profiling = false;      ///< time the stages into `profile` (costs a few clock reads per step)

  /// Largest stable time step (MODEL.md section 5 with c_dt = 1): min over polygons
  /// of sqrt(m/k) and sqrt(J/k_rot) (unit: s).
  [[nodiscard]] double dt_estimate() const { return dt_estimate_; }
  void set_dt(double dt_new) { dt = dt_new; }

  BreakRule rule;
  ContactParams contact;

  /// World vertices and forces of the current state (and breaking, if any beam is over
  /// its threshold). Call it after changing positions by hand.
  void compute_forces();
  /// One velocity-Verlet step. compute_forces() must have been called once before the first.
  void step();
  [[nodiscard]] double kinetic_energy() const;
  [[nodiscard]] Ledger ledger(double E_0) const;

  // The named stages of compute_forces, public so that benchmarks can time each one.
  // They add into fx, fy, tq; compute_forces zeroes those first.
  void update_vertices();      ///< world vertices from x, y, phi
  void beams_and_breaking();   ///< beam forces; beams over threshold break instead (one batch)
  /// Near-pair list with a skin (Verlet list): rebuilt from the hashed grid only when some
  /// polygon has moved more than half the skin since the last build, so most steps only
  /// scan the list.
  void broad_phase();
  void contact_pass();         ///< candidate pairs -> overlaps -> contact forces

  /// Calls f(i, j) for every pair whose bounding circles overlap in the state of the last
  /// compute_forces (the broad phase's candidates).
  template <class F>
  void for_each_near_pair(F&& f) const {
    const double* x = poly.x.data();
    const double* y = poly.y.data();
    const double* r = poly.r_bound.data();
    for (const auto& [i, j] : near_) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], rr = r[i] + r[j];
      if (dx * dx + dy * dy < rr * rr) f(i, j);
    }
  }
  std::uint64_t near_list_builds = 0;  ///< how often the near-pair list was rebuilt

 private:
  void apply_breaks();
  double dt_estimate_ = 0.0;
  BroadPhase broad_;
  double skin_ = 0.0;                           // extra reach of the near-pair list (unit: cm)
  std::vector<double> r_skin_;                  // r_bound + skin / 2
  std::vector<double> x_built_, y_built_;       // centroids at the last build
  std::vector<std::pair<std::uint32_t, std::uint32_t>> near_;  // pairs within r_i + r_j + skin
  std::vector<std::uint32_t> breaking_;  // scratch: positions (in beams) that break this step
};

}  // namespace fragsim
