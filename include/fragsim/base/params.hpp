#pragma once
// Definitions of a run: every parameter with its unit, default and allowed range.
// Units are CGS (cm, g, s, dyn, erg) as in MODEL.md. The configuration reference
// in README.md lists the same keys; keep the two in step.
#include <cstdint>
#include <string>

namespace fragsim {

/// The random lattice (MODEL.md section 1).
struct LatticeDef {
  double a = 1.0;          ///< lattice constant (unit: cm, > 0)
  double xi = 1.0;         ///< disorder: side of the site sub-square over a (unit: -, 0 < xi <= 1)
  double w_min_rel = 1e-3; ///< shortest edge that carries a beam, over a (unit: -, >= 0)
};

/// The material: beams, polygons, failure thresholds, optional dissipation.
struct MaterialDef {
  double rho = 1.0;        ///< density (unit: g/cm^3, > 0)
  double h = 1.0;          ///< out-of-plane thickness (unit: cm, > 0)
  double Y_b = 6.0e9;      ///< beam Young's modulus (unit: dyn/cm^2, > 0); calibrated, see docs/MATERIAL.md
  double nu_b = 0.2;       ///< beam Poisson ratio, sets G_b = Y_b / (2 (1 + nu_b)) (unit: -, -1 < nu_b < 0.5)
  bool euler_bernoulli = false; ///< true: Phi = 0 (no shear correction)
  double Y_p = 0.0;        ///< polygon (contact) modulus (unit: dyn/cm^2, >= 0; 0 means "equal to Y_b")
  double t_eps = 0.03;     ///< failure elongation (unit: -, > 0)
  double t_theta_deg = 4.0;///< failure bending (unit: degree, > 0)
  bool break_in_compression = false; ///< true: eps_+ = |eps|; false: eps_+ = max(eps, 0)
  double gamma_n = 0.0;    ///< normal viscous damping of contacts (unit: 1/s, >= 0)
  double mu = 0.0;         ///< Coulomb friction coefficient of contacts (unit: -, >= 0)
  double v_slip = 1.0;     ///< slip speed below which friction is viscous (unit: cm/s, > 0)
  /// Contact law (MODEL.md section 4): "potential" (default) derives the force from
  /// U_c = Y_p h A^2 / (2 L_c l_ij); "kh" is the first version's law, kept for comparison.
  std::string contact = "potential";

  [[nodiscard]] bool potential_contact() const { return contact != "kh"; }

  [[nodiscard]] double polygon_modulus() const { return Y_p > 0.0 ? Y_p : Y_b; }
  [[nodiscard]] double shear_modulus() const { return Y_b / (2.0 * (1.0 + nu_b)); }
};

/// The experiment (docs/EXPERIMENTS.md): which bodies, where, and how they move at t = 0.
struct SetupDef {
  /// "collision" (default): two discs (MODEL.md section 6); "wall": disc A on a rigid wall;
  /// "explosion": an outward velocity field inside disc A; "projectile": disc B strikes a block.
  std::string kind = "collision";
};

/// The sizes and speed of the bodies, shared by every set-up (MODEL.md section 6).
struct CollisionDef {
  double R_A = 20.0;       ///< radius of disc A; the block's scale in "projectile" (unit: cm, > 0)
  double R_B = 0.0;        ///< radius of disc B, the projectile (unit: cm, >= 0; 0 means "equal to R_A")
  double R_B_rel = 0.0;    ///< R_B over R_A (unit: -, >= 0; 0 means "use R_B"); for studies over R_A
  double v0 = 1000.0;      ///< speed of each disc towards the other; the set-up's speed (unit: cm/s, > 0)
  double b = 0.0;          ///< impact parameter (unit: cm, |b| < R_A + R_B)
  double b_rel = 0.0;      ///< impact parameter over R_A + R_B (unit: -, |b_rel| < 1; 0 means "use b")
  double gap_rel = 0.05;   ///< initial smallest gap along the motion, over a (unit: -, > 0)
  std::uint64_t seed = 1;  ///< seed of every random stream of the run

  [[nodiscard]] double radius_B() const { return R_B_rel > 0.0 ? R_B_rel * R_A : R_B > 0.0 ? R_B : R_A; }
  [[nodiscard]] double impact_parameter() const { return b_rel != 0.0 ? b_rel * (R_A + radius_B()) : b; }
};

/// setup.kind = "wall": disc A (radius R_A) moves at v0 onto a rigid, immovable, frictionless wall.
struct WallDef {
  double alpha_deg = 0.0;  ///< angle of the disc's velocity from the wall's normal (unit: degree, 0 <= alpha < 90)
};

/// setup.kind = "explosion": disc A (radius R_A) at rest; the polygons whose centroid lies within
/// r_0 of its centre start with the outward radial velocity v0 r / r_0 (v0 at r = r_0).
struct ExplosionDef {
  double r0_rel = 0.25;    ///< r_0 over R_A (unit: -, 0 < r0_rel <= 1)
};

/// setup.kind = "projectile": disc B (radius R_B) strikes the top face of a free rectangular block.
struct ProjectileDef {
  double width = 0.0;      ///< block width along x (unit: cm, >= 0; 0 means 4 R_A)
  double height = 0.0;     ///< block height along y (unit: cm, >= 0; 0 means 2 R_A)
  double x_hit = 0.0;      ///< where the projectile's path meets the top face, from its middle (unit: cm)
  double alpha_deg = 0.0;  ///< angle of the projectile's velocity from the face's normal (unit: degree, |alpha| < 90)
  bool rigid = true;       ///< true: the projectile's beams never break; false: it is of the block's material

  [[nodiscard]] double block_width(double R_A) const { return width > 0.0 ? width : 4.0 * R_A; }
  [[nodiscard]] double block_height(double R_A) const { return height > 0.0 ? height : 2.0 * R_A; }
};

/// Time stepping and the end of a run (MODEL.md sections 5 and 7).
struct RunDef {
  double c_dt = 0.3;       ///< safety factor of the automatic time step (unit: -, 0 < c_dt <= 1); measured, see docs/MATERIAL.md
  double dt = 0.0;         ///< time step (unit: s, >= 0; 0 means automatic); above the estimate is refused
  /// End of a run (MODEL.md section 7): "damped" (default) = collision phase, then the
  /// relaxation phase that damps each fragment's internal motion; "none" = undamped to the
  /// quiet rule or the cap.
  std::string relax = "damped";
  double t_quiet = 0.0;    ///< no break during this long ends a phase (unit: s, >= 0; 0 means max(500 dt, 2R/c))
  double t_1 = 0.0;        ///< latest end of the collision phase (unit: s, >= 0; 0 means t_1_crossings * 2R/c)
  /// The collision phase's latest end when t_1 = 0, in wave crossings 2R/c (unit: -, > 0).
  /// Measured in docs/MATERIAL.md ("A shorter collision phase and a gentler relaxation"); 20 before.
  double t_1_crossings = 10.0;
  double gamma = 0.0;      ///< relaxation damping rate (unit: 1/s, >= 0; 0 means 2 c / R)
  double E_stored_rel = 1e-3; ///< stored elastic energy over E_0 below which a damped run may end (unit: -, > 0)
  double t_cap = 0.0;      ///< cap on simulated time (unit: s, >= 0; 0 means 40 * 2R/c)
  double ledger_tol = 0.2; ///< growth of the total energy above E_0, over E_0, that counts as a blow-up (unit: -, > 0)
  int sample_every = 0;    ///< steps between energy samples (unit: steps, >= 0; 0 means 50 samples per 2R/c)
  int snapshots = 0;       ///< VTK snapshots per wave-crossing time 2R/c (unit: -, >= 0; 0 means none)
  /// Threads of one run, the passes of each step (unit: -, >= 0; 0 means every core for
  /// `fragsim run` and 1 per event in a study). Results are the same bit for bit for every value.
  int threads = 0;
  /// Steps between the checkpoints of `fragsim run` (DIR/checkpoint.bin; `fragsim run --resume
  /// DIR` continues from the last one) (unit: steps, >= 0; 0 means none). Results are the same
  /// bit for bit for every value; studies resume by event instead and take none.
  int checkpoint_every = 20000;
};

/// Everything that defines one collision run.
struct RunConfig {
  LatticeDef lattice;
  MaterialDef material;
  SetupDef setup;
  CollisionDef collision;
  WallDef wall;
  ExplosionDef explosion;
  ProjectileDef projectile;
  RunDef run;
};

}  // namespace fragsim
