#pragma once
// The results store of a study (STUDY.md sections 1 and 2): one SQLite file that
// receives every event as soon as it finishes, so that a killed study resumes
// where it stopped. The store never deletes or overwrites an event: a file that
// cannot be used as asked (another study, corrupt, locked, not SQLite) is refused
// with a StoreError and left byte-for-byte unchanged.
//
// Opening (ResultsStore::open), by the state of the file at `db`:
//   missing, empty (0 bytes) or a SQLite database without tables
//       -> created: schema + the `study` row (config hash, configuration text,
//          code version, creation time), whatever `new_study` says.
//   a store of the same config_hash, new_study = false
//       -> resumed (keys() lists what is done).
//   a store of the same config_hash, new_study = true
//       -> opened if it holds no events and no meta entries (nothing to lose);
//          refused if it holds any ("pass another --db path").
//   a store of another config_hash
//       -> refused, with the configuration lines that differ; with new_study
//          false the message says to pass --new-study with another --db path,
//          with new_study true it says to pass another --db path.
//   a store of schema 3 (the previous schema: fragments without cx, cy, kinetic, spin,
//   K_rot), after every check above
//       -> open(), the study's writer: migrated in one transaction (ALTER TABLE
//          ADD COLUMN for each column with added_in_schema = 4 in event_fields.hpp,
//          NULL in the rows stored so far, read back as NaN; study.schema_version
//          and user_version = 4);
//          notice() says so, and the caller shows it once.
//          open_existing() (analyze, report): read as it is, not changed; the first
//          put() through that handle migrates it.
//   not SQLite, corrupt (PRAGMA quick_check), another application's database,
//   a schema older than 3 or newer than this code's, locked beyond the busy timeout
//       -> refused; the message names the path and what to do (for an older
//          schema: read it with the fragsim that wrote it, or start a new store).
//
// Durability: journal_mode=WAL, synchronous=NORMAL. Every put() and every
// put_many() is one transaction, so a process killed at any instant leaves each
// event (each batch) either complete or absent; a committed event survives the death of the process (a
// power cut may lose the last few commits, never the file's consistency). A writer
// checkpoints the log into results.db when it closes, also while readers hold the store
// open, so that a finished study's results.db alone holds every event.
//
// Storage of values (also for readers using sqlite3 or Python directly):
//   * doubles are bound with sqlite3_bind_double and stored as IEEE doubles, bit
//     for bit. Their columns are declared without a type on purpose: a column of
//     REAL (or NUMERIC) affinity stores integral doubles as integers and so turns
//     -0.0 into 0.0. A CHECK constraint keeps them 'real'. SQLite cannot hold a
//     NaN (it binds NaN as NULL): a NaN is stored as NULL and read back as a quiet
//     NaN. The key R must not be NaN.
//   * uint64 values (seed, steps) are stored as INTEGER holding the int64 with the
//     same bits (seeds >= 2^63 appear negative in SQL; cast back to uint64).
//   * bool as INTEGER 0/1; uint32 as INTEGER.
//
// Thread safety: one ResultsStore may be shared by threads; its calls are
// serialised by an internal mutex. Several processes may open the same file;
// a write waits up to the busy timeout for another process's transaction.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fragsim/study/study.hpp"
#include "study/event.hpp"

namespace fragsim {

/// A results store that cannot be used as asked. what() is a complete message for
/// the user: it names the file and says what to do.
/// The `study` row: what the store was created for.
struct StoreInfo {
  std::string config_hash;
  std::string config_text;   ///< the full configuration (TOML) as given at creation
  std::string code_version;  ///< fragsim version that created the store
  std::string created_utc;   ///< creation time, ISO 8601 UTC ("2024-05-01T12:00:00Z")
};

/// The cost of one stored event: its key and what its run took.
struct StoredTiming {
  EventKey key;
  double eta_nominal = 0.0;   ///< (unit: -; 0 for an event given by v0)
  double t_sim = 0.0;         ///< simulated time (unit: s)
  double wave_time = 0.0;     ///< one wave crossing 2R/c (unit: s)
  std::uint64_t steps = 0;    ///< time steps (unit: -)
  double wall = 0.0;          ///< wall-clock time of its run (unit: s)
  std::uint64_t n_fragments = 0;  ///< (unit: -)
};

class ResultsStore {
 public:
  /// Schema version written to PRAGMA user_version (and study.schema_version). A store of
  /// schema 3 is migrated (see the table above); one of another version is refused: the
  /// event fields added by schemas 2 and 3 cannot be filled in afterwards, and a newer
  /// store may hold what this code drops.
  ///   1: the first store.
  ///   2: the two-phase end of a run (MODEL.md section 7, revision 2): end_rule, phase1_*,
  ///      breaks_phase2, E_diss_relax, contained_contacts; and wave_time.
  ///   3: variants (the key gains `variant`); the energy split K_trans, K_rot, K_internal;
  ///      the jets (jet_fragments, jet_mass, jet_K); the breaking modes (breaks_bending,
  ///      breaks_compression).
  ///   4: every field of a fragment: cx, cy, kinetic, spin, K_rot join body, mass,
  ///      polygons, vx, vy; and any event column with added_in_schema = 4 (event_fields.hpp).
  static constexpr int schema_version = 4;
  /// The oldest schema that open() migrates to schema_version.
  static constexpr int oldest_migrated_schema = 3;

  /// Opens or creates the store at `db` for the study identified by `config_hash`
  /// (see the table at the top of this file). `busy_timeout` bounds how long any
  /// call waits for another process's write lock before throwing StoreError.
  static ResultsStore open(const std::filesystem::path& db, const std::string& config_hash,
                           const std::string& config_text, bool new_study,
                           std::chrono::milliseconds busy_timeout = std::chrono::milliseconds{2000});

  /// Opens an existing store for reading and further writing, whatever its study (for
  /// `fragsim analyze` and `report`): the same checks as open(); a missing file is an error.
  /// A schema-3 store is read as it is (the new fragment fields NaN) and left unchanged
  /// unless put() is called, which migrates it first.
  static ResultsStore open_existing(const std::filesystem::path& db,
                                    std::chrono::milliseconds busy_timeout = std::chrono::milliseconds{2000});

  ResultsStore(ResultsStore&&) noexcept;
  ResultsStore& operator=(ResultsStore&&) noexcept;
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;
  ~ResultsStore();

  const std::filesystem::path& path() const;
  const StoreInfo& info() const;

  /// The schema version of the file now: schema_version, or oldest_migrated_schema for a
  /// store that open_existing() reads without migrating.
  int file_schema() const;
  /// What this handle did to the file that the user should hear of, once: the migration
  /// from an older schema, or empty. The store writes nothing to the terminal itself;
  /// run_study_folder passes it to StudyRequest::on_note.
  const std::string& notice() const;

  /// Whether the event with this key is stored.
  bool has(const EventKey& key);
  /// Keys of all stored events, ordered by (variant, R, eta_index, seed) with seed as uint64.
  std::vector<EventKey> keys();
  /// Number of stored events.
  std::size_t size();

  /// Stores one event and all its fragments in one transaction (BEGIN IMMEDIATE ...
  /// COMMIT). Refused (StoreError, nothing written) when the key is already stored,
  /// when key.config_hash is not the store's, or when key.R is NaN. A store not yet
  /// migrated (open_existing of a schema-3 store) is migrated first.
  void put(const EventRecord& record);
  /// Stores several events in one transaction: all of them or, when any is refused (as
  /// put() refuses), none. A killed process loses only the batch being written.
  void put_many(std::span<const EventRecord> records);

  /// What each stored event cost, without its fragments (for the cost model of --plan and
  /// of the order of the tasks): in the order of keys().
  std::vector<StoredTiming> timings();

  /// Every stored event, ordered by (variant, R, eta_index, seed as uint64), fragments by
  /// rank (the order given to put()). A fragment stored before a migration to schema 4 has
  /// NaN in cx, cy, kinetic, spin and K_rot.
  std::vector<EventRecord> load_all();

  /// Study-level results (e.g. the calibrated E_s, the damage threshold): one value
  /// per key; put_meta replaces an existing value.
  void put_meta(const std::string& key, const std::string& value);
  std::optional<std::string> get_meta(const std::string& key);

 private:
  struct Impl;
  explicit ResultsStore(std::unique_ptr<Impl> impl);
  /// open() with `migrate` (the writer) or without it (open_existing: reads an older schema as it is).
  static ResultsStore open_store(const std::filesystem::path& db, const std::string& config_hash,
                                 const std::string& config_text, bool new_study,
                                 std::chrono::milliseconds busy_timeout, bool migrate);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragsim
