#pragma once
// The scalar fields of EventRecord besides the key, and the fields of a Fragment that the
// study keeps, each in one table with the name each is stored under. The tables drive the
// results store's schema, INSERT and SELECT (store.cpp) and the event's JSON between
// threads and MPI ranks (runner.cpp), so a field cannot be written under one name and read
// from another, nor be stored but lost in transit.
// Changing them changes the store's schema: bump ResultsStore::schema_version.
#include <cstdint>
#include <limits>
#include <string>
#include <variant>

#include "study/event.hpp"

namespace fragsim {

/// A member of a record, of one of the types a store column or a JSON value holds.
template <class Record>
using FieldMember = std::variant<double Record::*, std::uint32_t Record::*, std::uint64_t Record::*,
                                 bool Record::*, std::string Record::*, int Record::*>;

template <class Record>
struct Field {
  const char* column;   ///< SQL column and JSON key
  FieldMember<Record> member;
};

using EventField = Field<EventRecord>;
using FragmentField = Field<Fragment>;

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

/// The fields of each fragment in the store's `fragments` table (after event_id and rank)
/// and, in this order, in the array of each fragment of an event's JSON. The others
/// (cx, cy, kinetic, spin, K_rot) stay with the run's own outputs (summary.json).
inline const FragmentField kStoredFragmentFields[] = {
    {"body", &Fragment::body},
    {"mass", &Fragment::mass},
    {"polygons", &Fragment::polygons},
    {"vx", &Fragment::vx},
    {"vy", &Fragment::vy},
};

/// A fragment with only the stored fields known: the others are NaN until they are read.
inline Fragment unstored_fragment() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Fragment f;
  f.cx = f.cy = f.kinetic = f.spin = f.K_rot = nan;
  return f;
}

}  // namespace fragsim
