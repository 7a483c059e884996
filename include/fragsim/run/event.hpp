#pragma once
// One event (docs/STUDY.md sections 1 and 2): a collision's RunResult and every per-event
// quantity of the study derived from it by event_record(). The same record is what the
// study runs, sends between threads and MPI ranks, stores and analyses.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fragsim/base/params.hpp"
#include "fragsim/base/records.hpp"
#include "fragsim/run/run.hpp"

namespace fragsim {

/// The key of an event in the results store.
struct EventKey {
  std::string config_hash;     ///< hash of the study configuration (material, lattice, grid)
  int variant = 0;             ///< index into the study's variants (0 = the base configuration)
  double R = 0.0;              ///< disc radius (unit: cm)
  int eta_index = 0;           ///< index into the study's eta (or v0) list
  std::uint64_t seed = 0;      ///< seed of the event
};

/// One collision as the study sees it: the run's own result (RunResult, the one record of a
/// run's outcome: the record is one, not a copy field by field), its key, its inputs and the
/// per-event quantities derived from the result. The run makes it (event_record), the study
/// adds the key, the store keeps it: the fields of kEventFields (src/study/event_fields.hpp).
/// A record read from a store or sent between ranks holds those fields only: the series
/// (energy, breaks), the per-body split of the counts and the set-up's sizes are empty or 0.
struct EventRecord : RunResult {
  EventKey key;
  // Inputs.
  double eta_nominal = 0.0;    ///< requested eta (from the calibration E_s); 0 when given in v0
  double v0 = 0.0;             ///< (unit: cm/s)
  std::string code_version;
  // Per-event quantities derived from the result (STUDY.md section 2). The rest are the
  // RunResult's: N_c_breakable (E_b = N_c_breakable E_s), M_A, M_B, M_eff, E_0, E_R, the final
  // ledger (final_energy), max_rel_error, t_sim, wave_time, steps, wall, relaxed, the two-phase
  // end (phase1, end: MODEL.md section 7), breaks_phase2, contained_contacts, fragments.
  double M_tot = 0.0;          ///< M_A + M_B (unit: g)
  std::uint32_t broken = 0;    ///< broken_A + broken_B (a stored record has no split by body)
  double ledger_error = 0.0;   ///< final_energy.error() (unit: erg)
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

  /// M_eff is NaN in a record until it is set: a record stored before M_eff was kept (schema
  /// 3) reads NaN, and then M_tot stands in for it (right for two discs).
  EventRecord() { M_eff = std::numeric_limits<double>::quiet_NaN(); }

  /// The time cap ended the run: such an event is kept in the averages but always flagged.
  [[nodiscard]] bool capped() const { return end.rule == kTimeCapRule; }
  static constexpr const char* kTimeCapRule = "time cap";  ///< PhaseEnd::rule of a capped run
  static constexpr double kJetSpeed = 2.0;  ///< jet threshold in units of v0 (unit: -)
};

/// The record of a finished run: the run's result itself, the per-event quantities of
/// docs/STUDY.md section 2 derived from it (the split of the kinetic energy over the
/// fragments, the jets, the breaking modes), the code version and v0 = cfg.collision.v0. The
/// key and eta_nominal are left for the study to fill in. Pass the result as an rvalue to
/// move it in.
EventRecord event_record(const RunConfig& cfg, RunResult r);

}  // namespace fragsim
