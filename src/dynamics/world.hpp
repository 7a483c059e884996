#pragma once
// The world: polygons, beams, the broad phase and the constants every stage needs.
// The step is a sequence of named stages over plain arrays (docs/ARCHITECTURE.md):
//   kick_half -> drift -> update_vertices -> beams_and_breaking -> broad_phase
//   -> contacts -> walls -> kick_half
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "base/blob.hpp"
#include "dynamics/beam.hpp"
#include "dynamics/broadphase.hpp"
#include "dynamics/state.hpp"
#include "fracture/breaking.hpp"
#include "fragsim/base/params.hpp"
#include "fragsim/base/records.hpp"
#include "fragsim/base/vec2.hpp"
#include "geometry/geometry.hpp"

namespace fragsim {

/// A body placed in the world: its geometry translated by `offset`, moving with `velocity`.
struct BodyPlacement {
  const BodyGeometry* geometry = nullptr;
  Vec2 offset;      ///< (unit: cm)
  Vec2 velocity;    ///< (unit: cm/s)
  /// false: the body's beams never break (a rigid projectile); a beam over its threshold
  /// stays an elastic beam, and no break is recorded.
  bool breakable = true;
};

/// A rigid immovable half-plane {p : dot(normal, p - point) < 0}; `normal` (unit length) points from the wall into the free space.
struct HalfPlaneWall { Vec2 point; Vec2 normal; };

/// Constants of the contact law and the dissipation options.
struct ContactParams {
  double yh = 0.0;        ///< Y_p h (unit: dyn/cm)
  double gamma_n = 0.0;   ///< normal damping (unit: 1/s)
  double mu = 0.0;        ///< Coulomb friction coefficient
  double v_slip = 1.0;    ///< regularisation speed of friction (unit: cm/s)
  bool potential = true;  ///< true: the potential law; false: the first version's law ("kh")
  double l_0 = 1.0;       ///< mean shared-edge length of the lattice, l_ij of non-neighbours (unit: cm)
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
  std::uint32_t n_beams_breakable = 0;        ///< beams of the bodies placed with breakable = true
  std::vector<std::uint32_t> beams_per_body;  ///< N_c of each body
  std::vector<std::uint32_t> polys_per_body;
  std::vector<double> mass_per_body;          ///< (unit: g)
  std::vector<std::uint8_t> breakable_per_body;  ///< 1: the body's beams can break (BodyPlacement::breakable)

  double time = 0.0;           ///< (unit: s)
  std::uint64_t steps = 0;
  double dt = 0.0;             ///< (unit: s); set by set_dt
  double E_R = 0.0;            ///< released energy (unit: erg)
  double E_diss_contact = 0.0; ///< dissipated by contact damping and friction (unit: erg)
  double E_diss_relax = 0.0;   ///< taken by the relaxation damping of section 7 (unit: erg)
  std::uint64_t contained_contacts = 0;  ///< contact evaluations with no crossing point (containment fallback)
  double U_beams = 0.0;        ///< of the current state (unit: erg)
  double U_contacts = 0.0;     ///< of the current state, the walls' included (unit: erg)
  std::vector<BreakRecord> breaks;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts;  ///< overlapping pairs of the current state
  bool bodies_touch = false;   ///< some contact joins polygons of different bodies now
  /// The rigid walls (add them with add_wall, which normalises the normal). Empty by default.
  std::vector<HalfPlaneWall> walls;
  Vec2 wall_impulse;           ///< total impulse given to the walls since the start (unit: g cm/s)
  bool wall_touch = false;     ///< some polygon overlaps a wall in the current state
  /// Total force of the walls on the polygons in the current state (unit: dyn).
  [[nodiscard]] Vec2 wall_force() const { return wall_force_; }
  StageProfile profile;
  bool profiling = false;      ///< time the stages into `profile` (costs a few clock reads per step)
  /// Threads of one step (OpenMP; >= 1, default 1). Every per-pair and per-beam result is
  /// computed on its own and summed per polygon in list order, so the state after any step
  /// is the same bit for bit for every thread count.
  int threads = 1;
  /// true: the narrow phase gets each pair's hints (a bonded pair's shared edge as first axis,
  /// the shallow rule, the precomputed circumradius); false: the general path for every pair.
  /// Both give the same overlaps up to round-off (tests/dynamics/test_pair_hints.cpp).
  bool pair_hints = true;

  /// Largest stable time step (MODEL.md section 5 with c_dt = 1): min over polygons
  /// of sqrt(m/k) and sqrt(J/k_rot) (unit: s).
  [[nodiscard]] double dt_estimate() const { return dt_estimate_; }
  void set_dt(double dt_new) { dt = dt_new; }

  BreakRule rule;
  ContactParams contact;

  /// Adds a rigid, immovable, frictionless wall (the potential of wall_pass). Call it after
  /// construction and before compute_forces() (or call compute_forces() again after it).
  /// The normal is normalised; throws std::invalid_argument for a zero or non-finite normal
  /// or a non-finite point.
  void add_wall(const HalfPlaneWall& w);

  /// World vertices and forces of the current state (and breaking, if any beam is over
  /// its threshold). Call it after changing positions by hand.
  void compute_forces();
  /// One velocity-Verlet step. compute_forces() must have been called once before the first.
  /// A beam found over its threshold at the new positions x_{n+1} breaks at t_{n+1}: its
  /// energy there goes to E_R, its force still acts in the closing half-kick of this step
  /// and no longer in the opening half-kick of the next. Each step is then an exact
  /// velocity-Verlet step of one potential, so the ledger error stays second order in dt.
  void step();
  [[nodiscard]] double kinetic_energy() const;
  [[nodiscard]] double E_diss() const { return E_diss_contact + E_diss_relax; }

  /// The relaxation damping of MODEL.md section 7 as an exact step: in every group of
  /// polygons (fragment `label[k]` < `count`), each polygon's velocity and spin relative to
  /// the group's rigid motion (V, Omega = L / I about the centre of mass) are multiplied by
  /// `factor` = exp(-gamma dt). Each group's momentum and angular momentum are unchanged;
  /// the kinetic energy removed goes to E_diss_relax. Groups of one polygon are skipped.
  /// Allocation-free after the first call with a given count.
  void damp_internal(std::span<const std::int32_t> label, std::size_t count, double factor);
  [[nodiscard]] EnergySample ledger(double E_0) const;

  // The named stages of compute_forces, public so that benchmarks can time each one.
  // They add into fx, fy, tq; compute_forces zeroes those first.
  void update_vertices();      ///< world vertices from x, y, phi
  void beams_and_breaking();   ///< beam forces; beams over threshold break instead (one batch)
  /// Near-pair list with a skin (Verlet list): rebuilt from the hashed grid only when some
  /// polygon has moved more than half the skin since the last build, so most steps only
  /// scan the list.
  void broad_phase();
  void contact_pass();         ///< candidate pairs -> overlaps -> contact forces
  /// Polygons against the walls (nothing without walls): the elastic potential
  /// U = Y_p h A^2 / (2 L_c l_0) of the area A of each polygon inside a wall, its exact
  /// gradient as force and torque; the energy is added into U_contacts; sets wall_touch and
  /// the walls' total force. O(N) with a bounding-circle test first, allocation-free.
  void wall_pass();

  /// Calls f(i, j) for every pair whose bounding circles overlap in the state of the last
  /// compute_forces (the broad phase's candidates); f(i, j, inv_l) also receives 1 / l_ij.
  template <class F>
  void for_each_near_pair(F&& f) const {
    const double* x = poly.x.data();
    const double* y = poly.y.data();
    const double* r = poly.r_bound.data();
    const std::size_t np = near_.size();
    for (std::size_t p = 0; p < np; ++p) {
      const auto [i, j] = near_[p];
      const double dx = x[j] - x[i], dy = y[j] - y[i], rr = r[i] + r[j];
      if (dx * dx + dy * dy < rr * rr) {
        if constexpr (std::is_invocable_v<F, std::uint32_t, std::uint32_t, double>)
          f(i, j, near_inv_l_[p]);
        else
          f(i, j);
      }
    }
  }
  /// 1 / l_ij of a pair (MODEL.md section 4): its shared edge floored at l_0 / 4, or l_0.
  [[nodiscard]] double inv_l(std::uint32_t i, std::uint32_t j) const { return inv_l_of(i, j); }
  std::uint64_t near_list_builds = 0;  ///< how often the near-pair list was rebuilt

  /// The state at a step boundary as a binary image (a run's checkpoint), and back: a World
  /// built from the same configuration and given the image continues bit for bit as the
  /// world that wrote it. load_state throws std::runtime_error on an image that does not fit.
  void save_state(BlobWriter& b) const;
  void load_state(BlobReader& b);

 private:
  // Set-up steps of the constructor.
  void build_neighbour_table(std::vector<std::vector<std::pair<std::uint32_t, double>>>& nbrs);
  double estimate_time_step(std::vector<double>& k_lin, std::vector<double>& k_rot);  // returns the largest r_bound
  void init_near_list(double r_max);
  void apply_breaks();
  void compute_forces_keep_released();  // forces of the state, breaking beams' included
  void drop_released_forces();          // removes the forces of the beams that broke
  struct Released {
    std::uint32_t i, j;
    double fx_i, fy_i, T_i, T_j;
  };
  std::vector<Released> released_;       // forces of the beams that broke in this evaluation
  double dt_estimate_ = 0.0;
  Vec2 wall_force_;                      // total force of the walls on the polygons, current state
  BroadPhase broad_;
  double skin_ = 0.0;                           // extra reach of the near-pair list (unit: cm)
  std::vector<double> r_skin_;                  // r_bound + skin / 2
  std::vector<double> x_built_, y_built_;       // centroids at the last build
  std::vector<std::pair<std::uint32_t, std::uint32_t>> near_;  // pairs within r_i + r_j + skin
  std::vector<double> near_inv_l_;              // 1 / l_ij of each near pair (unit: 1/cm)
  std::vector<std::uint32_t> nb_beg_, nb_j_;    // tessellation neighbours (CSR, sorted), shared edge w >= w_min
  std::vector<double> nb_inv_l_;                // 1 / max(w, l_0 / 4) of each neighbour pair
  std::vector<std::int8_t> nb_edge_;            // the edge of the table's polygon on the shared edge (PairHint)
  std::vector<std::int8_t> near_ei_, near_ej_;  // the shared edge of i and of j of each near pair; -1: no neighbours
  std::vector<double> shallow_;                 // PairHint::shallow_j of every polygon edge (indexed like lx)
  std::vector<double> ri2_;                     // r_bound^2, slightly enlarged (PairHint::ri2)
  void build_pair_hints();                      // nb_edge_, shallow_, ri2_ from the set-up geometry
  void near_pair_attributes();                  // near_inv_l_, near_ei_, near_ej_ and the incidence of near_
  template <class Keep>
  void compact_beams(Keep keep);                // keeps the beams at positions r with keep(r), in order
  template <class Self, class B>
  static void state_fields(Self& s, B& b);      // save_state / load_state after the arrays
  [[nodiscard]] std::ptrdiff_t nb_index(std::uint32_t i, std::uint32_t j) const;  // -1: not neighbours
  std::vector<double> g_m_, g_x_, g_y_, g_vx_, g_vy_, g_L_, g_I_;  // scratch of damp_internal, per group
  [[nodiscard]] double inv_l_of(std::uint32_t i, std::uint32_t j) const;
  std::vector<std::uint32_t> breaking_;  // scratch: positions (in beams) that break this step

  // Per-item results of the parallel stages, reduced per polygon in list order (gather):
  // the sum seen by each polygon is the one a serial loop over the list would make.
  struct BeamResults {
    std::vector<double> fx_i, fy_i, T_i, T_j, U;  // of each intact beam, in beam order
    std::vector<std::uint8_t> breaks;             // 1: over its threshold and breakable
  } beam_out_;
  struct PairResults {
    std::vector<double> fx_i, fy_i, T_i, T_j, U, P_diss;  // of each near pair, in list order
    std::vector<std::uint8_t> flags;                      // kPairOverlaps | kPairContained
  } pair_out_;
  /// Incidence lists (CSR over polygons): entry (index << 1) | end, end 0 = i, 1 = j, in
  /// ascending index. Beams: rebuilt after breaks; near pairs: at every near-list build.
  std::vector<std::uint32_t> beam_inc_beg_, beam_inc_, pair_inc_beg_, pair_inc_;
  void build_beam_incidence();
  void build_pair_incidence();
};

}  // namespace fragsim
