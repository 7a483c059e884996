#pragma once
// The scalar fields of EventRecord besides the key, and every field of a Fragment, each in
// one table with the name each is stored under. The tables drive the results store's
// schema, INSERT and SELECT (store.cpp), the migration of an older store (store.cpp), the
// event's JSON between threads and MPI ranks (runner.cpp) and data/fragments.csv
// (analyze.cpp), so a field cannot be written under one name and read from another, nor
// be stored but lost in transit.
// Changing them changes the store's schema: bump ResultsStore::schema_version. A double
// field added later is appended with `added_in_schema` set to the new version, so that a
// store of the previous schema gains its column by ALTER TABLE (NULL in the rows stored
// before, read as NaN) instead of being refused.
#include <cstdint>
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
  /// 0: a column of every store this code reads. N > 0: the column came with schema N; a
  /// store of an older (migratable) schema gains it as a nullable column, NULL in the rows
  /// stored before (a double read back as NaN). Only doubles may be added this way.
  int added_in_schema = 0;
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
    // The set-ups (docs/EXPERIMENTS.md): 2 E_0 / v0^2, so eta can be recomputed from v0.
    {"M_eff", &EventRecord::M_eff, 4},
};

/// The fields of each fragment in the store's `fragments` table (after event_id and rank)
/// and, in this order, in the array of each fragment of an event's JSON: every field of a
/// Fragment. Schema 4 added the last five; a migrated schema-3 store has NULL (NaN) there
/// for the fragments stored before the migration.
inline const FragmentField kStoredFragmentFields[] = {
    {"body", &Fragment::body},
    {"mass", &Fragment::mass},
    {"polygons", &Fragment::polygons},
    {"vx", &Fragment::vx},
    {"vy", &Fragment::vy},
    {"cx", &Fragment::cx, 4},
    {"cy", &Fragment::cy, 4},
    {"kinetic", &Fragment::kinetic, 4},
    {"spin", &Fragment::spin, 4},
    {"K_rot", &Fragment::K_rot, 4},
};

}  // namespace fragsim
