#pragma once
// One event of a study (STUDY.md sections 1 and 2): what is stored per collision.
#include <cstdint>
#include <string>
#include <vector>

namespace fragsim {

/// The key of an event in the results store.
struct EventKey {
  std::string config_hash;     ///< hash of the study configuration (material, lattice, grid)
  double R = 0.0;              ///< disc radius (unit: cm)
  int eta_index = 0;           ///< index into the study's eta (or v0) list
  std::uint64_t seed = 0;      ///< seed of the event
};

struct EventFragment {
  int body = 0;                ///< 0 = A, 1 = B
  double mass = 0.0;           ///< (unit: g)
  std::uint32_t polygons = 0;
  double vx = 0.0, vy = 0.0;   ///< centre-of-mass velocity (unit: cm/s)
};

struct EventRecord {
  EventKey key;
  // Inputs.
  double eta_nominal = 0.0;    ///< requested eta (from the calibration E_s); 0 when given in v0
  double v0 = 0.0;             ///< (unit: cm/s)
  std::string code_version;
  // Per-event quantities (STUDY.md section 2).
  std::uint32_t N_c = 0;       ///< beams of both intact discs
  double M_A = 0.0, M_B = 0.0, M_tot = 0.0;  ///< (unit: g)
  double E_0 = 0.0, E_R = 0.0; ///< (unit: erg)
  std::uint32_t broken = 0;
  double K = 0.0, U_beams = 0.0, U_contacts = 0.0, E_diss = 0.0, ledger_error = 0.0;  ///< final ledger (unit: erg)
  double max_rel_error = 0.0;
  double t_sim = 0.0;          ///< (unit: s)
  std::uint64_t steps = 0;
  double wall = 0.0;           ///< (unit: s)
  bool relaxed = false;
  std::vector<EventFragment> fragments;  ///< heaviest first
};

}  // namespace fragsim
