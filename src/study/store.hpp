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
//   not SQLite, corrupt (PRAGMA quick_check), another application's database,
//   another schema version, locked beyond the busy timeout
//       -> refused; the message names the path and what to do (for an older
//          schema: read it with the fragsim that wrote it, or start a new store).
//
// Durability: journal_mode=WAL, synchronous=NORMAL. Every put() is one
// transaction, so a process killed at any instant leaves each event either
// complete or absent; a committed event survives the death of the process (a
// power cut may lose the last few commits, never the file's consistency).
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
#include <stdexcept>
#include <string>
#include <vector>

#include "fragsim/study.hpp"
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

class ResultsStore {
 public:
  /// Schema version written to PRAGMA user_version; a file of another version is refused
  /// (there is no migration: the fields added by a version cannot be filled in afterwards).
  ///   1: the first store.
  ///   2: the two-phase end of a run (MODEL.md section 7, revision 2): end_rule, phase1_*,
  ///      breaks_phase2, E_diss_relax, contained_contacts; and wave_time.
  ///   3: variants (the key gains `variant`); the energy split K_trans, K_rot, K_internal;
  ///      the jets (jet_fragments, jet_mass, jet_K); the breaking modes (breaks_bending,
  ///      breaks_compression).
  static constexpr int schema_version = 3;

  /// Opens or creates the store at `db` for the study identified by `config_hash`
  /// (see the table at the top of this file). `busy_timeout` bounds how long any
  /// call waits for another process's write lock before throwing StoreError.
  static ResultsStore open(const std::filesystem::path& db, const std::string& config_hash,
                           const std::string& config_text, bool new_study,
                           std::chrono::milliseconds busy_timeout = std::chrono::milliseconds{2000});

  /// Opens an existing store for reading and further writing, whatever its study (for
  /// `fragsim analyze` and `report`): the same checks as open(); a missing file is an error.
  static ResultsStore open_existing(const std::filesystem::path& db,
                                    std::chrono::milliseconds busy_timeout = std::chrono::milliseconds{2000});

  ResultsStore(ResultsStore&&) noexcept;
  ResultsStore& operator=(ResultsStore&&) noexcept;
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;
  ~ResultsStore();

  const std::filesystem::path& path() const;
  const StoreInfo& info() const;

  /// Whether the event with this key is stored.
  bool has(const EventKey& key);
  /// Keys of all stored events, ordered by (variant, R, eta_index, seed) with seed as uint64.
  std::vector<EventKey> keys();
  /// Number of stored events.
  std::size_t size();

  /// Stores one event and all its fragments in one transaction (BEGIN IMMEDIATE ...
  /// COMMIT). Refused (StoreError, nothing written) when the key is already stored,
  /// when key.config_hash is not the store's, or when key.R is NaN.
  void put(const EventRecord& record);

  /// Every stored event, ordered by (variant, R, eta_index, seed as uint64), fragments by
  /// rank (the order given to put()).
  std::vector<EventRecord> load_all();

  /// Study-level results (e.g. the calibrated E_s, the damage threshold): one value
  /// per key; put_meta replaces an existing value.
  void put_meta(const std::string& key, const std::string& value);
  std::optional<std::string> get_meta(const std::string& key);

 private:
  struct Impl;
  explicit ResultsStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragsim
