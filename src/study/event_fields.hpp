#pragma once
// The scalar fields of EventRecord besides the key, in one table with the name each
// is stored under. It drives the results store's schema, INSERT and SELECT (store.cpp)
// and the event's JSON between threads and MPI ranks (runner.cpp), so a field cannot be
// written under one name and read from another, nor be stored but lost in transit.
// Changing it changes the store's schema: bump ResultsStore::schema_version.
#include <cstdint>
#include <string>
#include <variant>

#include "study/event.hpp"

namespace fragsim {

using EventMember = std::variant<double EventRecord::*, std::uint32_t EventRecord::*,
                                 std::uint64_t EventRecord::*, bool EventRecord::*,
                                 std::string EventRecord::*>;

struct EventField {
  const char* column;   ///< SQL column and JSON key
  EventMember member;
};

inline const EventField kEventFields[] = {
    {"eta_nominal", &EventRecord::eta_nominal},
    {"v0", &EventRecord::v0},
    {"code_version", &EventRecord::code_version},
    {"N_c", &EventRecord::N_c},
    {"M_A", &EventRecord::M_A},
    {"M_B", &EventRecord::M_B},
    {"M_tot", &EventRecord::M_tot},
    {"E_0", &EventRecord::E_0},
    {"E_R", &EventRecord::E_R},
    {"broken", &EventRecord::broken},
    {"K", &EventRecord::K},
    {"U_beams", &EventRecord::U_beams},
    {"U_contacts", &EventRecord::U_contacts},
    {"E_diss", &EventRecord::E_diss},
    {"E_diss_relax", &EventRecord::E_diss_relax},
    {"ledger_error", &EventRecord::ledger_error},
    {"max_rel_error", &EventRecord::max_rel_error},
    {"t_sim", &EventRecord::t_sim},
    {"wave_time", &EventRecord::wave_time},
    {"steps", &EventRecord::steps},
    {"wall", &EventRecord::wall},
    {"relaxed", &EventRecord::relaxed},
    {"end_rule", &EventRecord::end_rule},
    {"phase1_time", &EventRecord::phase1_time},
    {"phase1_rule", &EventRecord::phase1_rule},
    {"phase1_E_R", &EventRecord::phase1_E_R},
    {"phase1_broken", &EventRecord::phase1_broken},
    {"phase1_fragments", &EventRecord::phase1_fragments},
    {"breaks_phase2", &EventRecord::breaks_phase2},
    {"contained_contacts", &EventRecord::contained_contacts},
    {"K_trans", &EventRecord::K_trans},
    {"K_rot", &EventRecord::K_rot},
    {"K_internal", &EventRecord::K_internal},
    {"jet_fragments", &EventRecord::jet_fragments},
    {"jet_mass", &EventRecord::jet_mass},
    {"jet_K", &EventRecord::jet_K},
    {"breaks_bending", &EventRecord::breaks_bending},
    {"breaks_compression", &EventRecord::breaks_compression},
};

}  // namespace fragsim
