#pragma once
// The records of a run, one type per concept, shared by the engine, the run's result,
// its outputs and the study: a ledger sample, a break and a fragment (docs/MODEL.md
// sections 3, 8 and 9). Units are CGS.
#include <cmath>
#include <cstdint>

namespace fragsim {

/// The energy ledger at one instant (docs/MODEL.md section 9): one row of energy.csv.
struct EnergySample {
  double time = 0.0;                                ///< (unit: s)
  double K = 0.0, U_beams = 0.0, U_contacts = 0.0;  ///< kinetic, beam and contact energy (unit: erg)
  double E_R = 0.0;                                 ///< released by breaking (unit: erg)
  double E_diss = 0.0;                              ///< dissipated, both parts (unit: erg)
  double E_diss_contact = 0.0, E_diss_relax = 0.0;  ///< the parts of E_diss: contact damping and friction, relaxation
  double E_0 = 0.0;                                 ///< the energy the ledger must add up to (unit: erg)
  std::uint32_t broken = 0;                         ///< beams broken so far

  [[nodiscard]] double total() const { return K + U_beams + U_contacts + E_R + E_diss; }
  /// E_0 - (sum of the terms) (unit: erg).
  [[nodiscard]] double error() const { return E_0 - total(); }
  /// |error| / E_0, or |error| when E_0 = 0 (unit: -).
  [[nodiscard]] double rel_error() const { return E_0 > 0 ? std::abs(error()) / E_0 : std::abs(error()); }
};

/// One break, as it happened (docs/MODEL.md section 3).
struct BreakRecord {
  double time = 0.0;          ///< (unit: s)
  std::uint64_t step = 0;     ///< step in which the beam broke
  std::uint32_t beam = 0;     ///< original beam index
  std::uint32_t i = 0, j = 0; ///< its two polygons, i < j
  int body = 0;               ///< 0 = A, 1 = B
  double eps = 0.0, theta_i = 0.0, theta_j = 0.0;  ///< state at the break (theta in rad)
  double U = 0.0;             ///< elastic energy released (unit: erg)
  double x = 0.0, y = 0.0;    ///< where: the midpoint of its polygons' centroids at the break (unit: cm)
};

/// One fragment: polygons connected by intact beams (docs/MODEL.md section 8).
struct Fragment {
  int body = 0;                 ///< 0 = A, 1 = B (a fragment never holds both: no beam joins the discs)
  double mass = 0.0;            ///< (unit: g)
  std::uint32_t polygons = 0;
  double vx = 0.0, vy = 0.0;    ///< centre-of-mass velocity (unit: cm/s)
  double cx = 0.0, cy = 0.0;    ///< centre of mass (unit: cm)
  double kinetic = 0.0;         ///< kinetic energy of its polygons, translation and rotation (unit: erg)
  double spin = 0.0;            ///< rigid angular velocity L / I about its centre of mass (unit: rad/s)
  double K_rot = 0.0;           ///< rigid rotation energy L^2 / (2 I) about its centre of mass (unit: erg)

  /// Translation energy M v^2 / 2 of the centre of mass (unit: erg).
  [[nodiscard]] double K_trans() const { return 0.5 * mass * (vx * vx + vy * vy); }
  /// The rest of its kinetic energy: motion of its polygons relative to its rigid motion,
  /// its internal vibration (unit: erg, >= 0 up to rounding).
  [[nodiscard]] double K_internal() const { return kinetic - K_trans() - K_rot; }
};

}  // namespace fragsim
