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

#include "base/member.hpp"
#include "study/event.hpp"

namespace fragsim {

/// A field of a record, of one of the types a store column or a JSON value holds.
template <class Record>
using FieldMember = std::variant<Member<Record, double>, Member<Record, std::uint32_t>, Member<Record, std::uint64_t>,
                                 Member<Record, bool>, Member<Record, std::string>, Member<Record, int>>;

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

template <auto... Ms>
inline constexpr auto ev = member<EventRecord, Ms...>;
template <auto... Ms>
inline constexpr auto fr = member<Fragment, Ms...>;

/// The stored fields of an event besides the key: the RunResult's outcome (the final ledger
/// K, U_beams, ... from final_energy, the two-phase end from phase1 and end) and the record's
/// inputs and derived quantities, each under the name it has in the store, the JSON between
/// ranks and data/events.csv.
inline const EventField kEventFields[] = {
    {"eta_nominal", ev<&EventRecord::eta_nominal>},
    {"v0", ev<&EventRecord::v0>},
    {"code_version", ev<&EventRecord::code_version>},
    {"N_c", ev<&RunResult::N_c_breakable>},
    {"M_A", ev<&RunResult::M_A>},
    {"M_B", ev<&RunResult::M_B>},
    {"M_tot", ev<&EventRecord::M_tot>},
    {"E_0", ev<&RunResult::E_0>},
    {"E_R", ev<&RunResult::E_R>},
    {"broken", ev<&EventRecord::broken>},
    {"K", ev<&RunResult::final_energy, &EnergySample::K>},
    {"U_beams", ev<&RunResult::final_energy, &EnergySample::U_beams>},
    {"U_contacts", ev<&RunResult::final_energy, &EnergySample::U_contacts>},
    {"E_diss", ev<&RunResult::final_energy, &EnergySample::E_diss>},
    {"E_diss_relax", ev<&RunResult::final_energy, &EnergySample::E_diss_relax>},
    {"ledger_error", ev<&EventRecord::ledger_error>},
    {"max_rel_error", ev<&RunResult::max_rel_error>},
    {"t_sim", ev<&RunResult::t_sim>},
    {"wave_time", ev<&RunResult::wave_time>},
    {"steps", ev<&RunResult::steps>},
    {"wall", ev<&RunResult::wall>},
    {"relaxed", ev<&RunResult::relaxed>},
    {"end_rule", ev<&RunResult::end, &PhaseEnd::rule>},
    {"phase1_time", ev<&RunResult::phase1, &PhaseEnd::time>},
    {"phase1_rule", ev<&RunResult::phase1, &PhaseEnd::rule>},
    {"phase1_E_R", ev<&RunResult::phase1, &PhaseEnd::E_R>},
    {"phase1_broken", ev<&RunResult::phase1, &PhaseEnd::broken>},
    {"phase1_fragments", ev<&RunResult::phase1, &PhaseEnd::fragments>},
    {"breaks_phase2", ev<&RunResult::breaks_phase2>},
    {"contained_contacts", ev<&RunResult::contained_contacts>},
    {"K_trans", ev<&EventRecord::K_trans>},
    {"K_rot", ev<&EventRecord::K_rot>},
    {"K_internal", ev<&EventRecord::K_internal>},
    {"jet_fragments", ev<&EventRecord::jet_fragments>},
    {"jet_mass", ev<&EventRecord::jet_mass>},
    {"jet_K", ev<&EventRecord::jet_K>},
    {"breaks_bending", ev<&EventRecord::breaks_bending>},
    {"breaks_compression", ev<&EventRecord::breaks_compression>},
    // The set-ups (docs/EXPERIMENTS.md): 2 E_0 / v0^2, so eta can be recomputed from v0.
    {"M_eff", ev<&RunResult::M_eff>, 4},
};

/// The fields of each fragment in the store's `fragments` table (after event_id and rank)
/// and, in this order, in the array of each fragment of an event's JSON: every field of a
/// Fragment. Schema 4 added the last five; a migrated schema-3 store has NULL (NaN) there
/// for the fragments stored before the migration.
inline const FragmentField kStoredFragmentFields[] = {
    {"body", fr<&Fragment::body>},
    {"mass", fr<&Fragment::mass>},
    {"polygons", fr<&Fragment::polygons>},
    {"vx", fr<&Fragment::vx>},
    {"vy", fr<&Fragment::vy>},
    {"cx", fr<&Fragment::cx>, 4},
    {"cy", fr<&Fragment::cy>, 4},
    {"kinetic", fr<&Fragment::kinetic>, 4},
    {"spin", fr<&Fragment::spin>, 4},
    {"K_rot", fr<&Fragment::K_rot>, 4},
};

}  // namespace fragsim
