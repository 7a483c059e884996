#pragma once
// One event (docs/STUDY.md sections 1 and 2): a collision and every per-event quantity
// of the study, derived from its RunResult by event_record(). The same record is what
// the study runs, sends between threads and MPI ranks, stores and analyses.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fragsim/params.hpp"
#include "fragsim/records.hpp"
#include "fragsim/run.hpp"

namespace fragsim {

/// The key of an event in the results store.
struct EventKey {
  std::string config_hash;     ///< hash of the study configuration (material, lattice, grid)
  int variant = 0;             ///< index into the study's variants (0 = the base configuration)
  double R = 0.0;              ///< disc radius (unit: cm)
  int eta_index = 0;           ///< index into the study's eta (or v0) list
  std::uint64_t seed = 0;      ///< seed of the event
};

/// One collision as the study sees it: its key, its inputs and every per-event quantity.
/// The run makes it (event_record), the study adds the key, the store keeps it.
struct EventRecord {
  EventKey key;
  // Inputs.
  double eta_nominal = 0.0;    ///< requested eta (from the calibration E_s); 0 when given in v0
  double v0 = 0.0;             ///< (unit: cm/s)
  std::string code_version;
  // Per-event quantities (STUDY.md section 2).
  std::uint32_t N_c = 0;       ///< beams that can break, of the intact bodies (E_b = N_c E_s)
  double M_A = 0.0, M_B = 0.0, M_tot = 0.0;  ///< (unit: g)
  /// 2 E_0 / v0^2, the mass of the set-up's motion: eta = v0 / sqrt(2 N_c E_s / M_eff) (unit: g);
  /// NaN in records stored before it was kept (then M_tot, right for two discs).
  double M_eff = std::numeric_limits<double>::quiet_NaN();
  double E_0 = 0.0, E_R = 0.0; ///< (unit: erg)
  std::uint32_t broken = 0;
  double K = 0.0, U_beams = 0.0, U_contacts = 0.0, E_diss = 0.0, ledger_error = 0.0;  ///< final ledger (unit: erg)
  double E_diss_relax = 0.0;   ///< the relaxation part of E_diss; the rest is contact damping and friction (unit: erg)
  double max_rel_error = 0.0;  ///< largest |ledger error| / E_0 over the run (unit: -)
  double t_sim = 0.0;          ///< simulated time, the end of the run (unit: s)
  double wave_time = 0.0;      ///< 2 R / c with c = sqrt(Y_b / rho): t_sim / wave_time is the run in wave crossings (unit: s)
  std::uint64_t steps = 0;
  double wall = 0.0;           ///< (unit: s)
  bool relaxed = false;        ///< false: the time cap ended the run (see capped())
  // The two-phase end of the run (MODEL.md section 7).
  std::string end_rule;        ///< what ended the run: "relaxed", "quiet" (relax = none) or "time cap"
  double phase1_time = -1.0;   ///< end of the collision phase (unit: s)
  std::string phase1_rule;     ///< what ended it: "quiet", "t_1" or "time cap"
  double phase1_E_R = 0.0;     ///< released energy at the end of phase 1 (unit: erg)
  std::uint32_t phase1_broken = 0;     ///< beams broken by the end of phase 1
  std::uint32_t phase1_fragments = 0;  ///< fragments at the end of phase 1
  std::uint32_t breaks_phase2 = 0;     ///< beams broken in the relaxation phase
  std::uint64_t contained_contacts = 0;  ///< contact evaluations that used the non-conservative containment fallback
  // Where E_0 went (STUDY.md section 2): at the end of the run
  //   E_0 = E_R + K_trans + K_rot + K_internal + U_beams + U_contacts + E_diss + ledger_error,
  // with K = K_trans + K_rot + K_internal split over the final fragments.
  double K_trans = 0.0;        ///< translation of the fragments' centres of mass, sum of M v^2 / 2 (unit: erg)
  double K_rot = 0.0;          ///< rigid rotation of the fragments about their centres of mass (unit: erg)
  double K_internal = 0.0;     ///< the rest of K: motion of polygons relative to their fragment (unit: erg)
  // Jets: fragments whose centre-of-mass speed, relative to the centre of mass of the
  // system, exceeds kJetSpeed v0 (v0 the speed of each disc, so 2 v0 is the impact speed).
  std::uint32_t jet_fragments = 0;
  double jet_mass = 0.0;       ///< (unit: g)
  double jet_K = 0.0;          ///< their kinetic energy, all of it (unit: erg)
  // The breaking modes (MODEL.md section 3): a break is dominated by bending when the
  // bending term of its load exceeds the stretching term; it is under compression when eps < 0.
  std::uint32_t breaks_bending = 0;
  std::uint32_t breaks_compression = 0;
  /// Heaviest first. The results store keeps each fragment's body, mass, polygons, vx and
  /// vy (kStoredFragmentFields); a record read from a store has NaN in the other fields.
  std::vector<Fragment> fragments;

  /// The time cap ended the run: such an event is kept in the averages but always flagged.
  [[nodiscard]] bool capped() const { return end_rule == kTimeCapRule; }
  static constexpr const char* kTimeCapRule = "time cap";  ///< PhaseEnd::rule of a capped run
  static constexpr double kJetSpeed = 2.0;  ///< jet threshold in units of v0 (unit: -)
};

/// The record of a finished run: the per-event quantities of docs/STUDY.md section 2
/// (the final ledger, the split of the kinetic energy over the fragments, the jets, the
/// breaking modes, the fragments), with the code version and v0 = cfg.collision.v0. The key
/// and eta_nominal are left for the study to fill in.
EventRecord event_record(const RunConfig& cfg, const RunResult& r);

}  // namespace fragsim
