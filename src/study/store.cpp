// The results store: SQLite through its C API, wrapped in small RAII types.
// The design rule throughout: refuse rather than repair. Nothing here deletes,
// truncates or rewrites a file that already holds data; an unusable file is
// reported with its path and what the user can do, and left as it was.
#include "study/store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>

#include "fragsim/config/config.hpp"
#include "fragsim/base/version.hpp"
#include "study/event_fields.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;

/// PRAGMA application_id of a fragsim results store ("FRGS"): tells our files from
/// other applications' SQLite databases, which must never be written to.
constexpr std::int32_t kApplicationId = 0x46524753;

std::string quoted(const fs::path& p) { return "\"" + p.string() + "\""; }

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// ------------------------------------------------------------------ RAII wrappers

struct DbCloser {
  // close_v2 defers the close until every statement is finalized, so an
  // exception unwinding in any order cannot leak the connection.
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using DbHandle = std::unique_ptr<sqlite3, DbCloser>;

struct StmtFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using StmtHandle = std::unique_ptr<sqlite3_stmt, StmtFinalizer>;

// ------------------------------------------------------------------ the event columns

// The columns of the events table besides the key come from kEventFields
// (event_fields.hpp), which drives the schema, the INSERT and the SELECT.

// Doubles get no declared type: REAL or NUMERIC affinity would store an
// integral double as an integer and read -0.0 back as +0.0. The CHECK keeps the
// column honest; NULL stands for NaN, which SQLite cannot hold.
std::string double_column(const std::string& c) {
  return c + " CHECK (typeof(" + c + ") IN ('real', 'null'))";
}

/// The column of a field, by the type of its member (the order of FieldMember).
template <class Record>
std::string column_ddl(const Field<Record>& f) {
  const std::string c = f.column;
  switch (f.member.index()) {
    case 0: return double_column(c);
    case 1: return c + " INTEGER NOT NULL CHECK (" + c + " BETWEEN 0 AND 4294967295)";
    case 2: return c + " INTEGER NOT NULL";  // uint64 as the int64 with the same bits
    case 3: return c + " INTEGER NOT NULL CHECK (" + c + " IN (0, 1))";
    case 4: return c + " TEXT NOT NULL";
    default: return c + " INTEGER NOT NULL";  // int
  }
}

template <class Record, std::size_t N>
std::string column_list(const Field<Record> (&fields)[N]) {
  std::string s;
  for (const Field<Record>& f : fields) s += std::string(", ") + f.column;
  return s;
}

std::string schema_sql() {
  std::string events =
      "CREATE TABLE events (\n"
      "  id INTEGER PRIMARY KEY,\n"
      "  config_hash TEXT NOT NULL REFERENCES study(config_hash),\n"
      "  variant INTEGER NOT NULL CHECK (variant >= 0),\n"
      "  R NOT NULL CHECK (typeof(R) = 'real'),\n"
      "  eta_index INTEGER NOT NULL,\n"
      "  seed INTEGER NOT NULL,\n";
  for (const EventField& f : kEventFields) events += "  " + column_ddl(f) + ",\n";
  events +=
      "  n_fragments INTEGER NOT NULL CHECK (n_fragments >= 0),\n"
      "  stored_utc TEXT NOT NULL,\n"
      "  UNIQUE (config_hash, variant, R, eta_index, seed)\n"
      ");\n";
  std::string fragments =
      "CREATE TABLE fragments (\n"
      "  event_id INTEGER NOT NULL REFERENCES events(id) ON DELETE CASCADE,\n"
      "  rank INTEGER NOT NULL CHECK (rank >= 0),\n";
  for (const FragmentField& f : kStoredFragmentFields) fragments += "  " + column_ddl(f) + ",\n";
  fragments +=
      "  PRIMARY KEY (event_id, rank)\n"
      ") WITHOUT ROWID;\n";
  return "CREATE TABLE study (\n"
         "  id INTEGER PRIMARY KEY CHECK (id = 1),\n"
         "  config_hash TEXT NOT NULL UNIQUE,\n"
         "  config_text TEXT NOT NULL,\n"
         "  code_version TEXT NOT NULL,\n"
         "  created_utc TEXT NOT NULL,\n"
         "  schema_version INTEGER NOT NULL\n"
         ");\n" +
         events +
         fragments +
         "CREATE TABLE meta (\n"
         "  key TEXT PRIMARY KEY,\n"
         "  value TEXT NOT NULL,\n"
         "  updated_utc TEXT NOT NULL\n"
         ");\n";
}

std::string event_columns() { return "config_hash, variant, R, eta_index, seed" + column_list(kEventFields); }

/// The columns of `fields` as a store of schema `file_schema` has them: NULL (read as NaN) in
/// place of a column that came with a later schema (an older store read without migrating).
template <class Record, std::size_t N>
std::string select_list(const Field<Record> (&fields)[N], std::int64_t file_schema) {
  std::string s;
  for (const Field<Record>& f : fields) s += std::string(", ") + (f.added_in_schema > file_schema ? "NULL" : f.column);
  return s;
}

/// The columns of `fields` that a store of schema `from` lacks, appended to `out` ("cx, cy, ...").
template <class Record, std::size_t N>
void list_added(const Field<Record> (&fields)[N], std::int64_t from, const char* table, std::string& out) {
  for (const Field<Record>& f : fields)
    if (f.added_in_schema > from) out += (out.empty() ? "" : ", ") + std::string(table) + "." + f.column;
}

// Seeds are int64 in SQL; ordering by (seed < 0, seed) is the uint64 order.
constexpr const char* kEventOrder = " ORDER BY variant, R, eta_index, seed < 0, seed";

// ------------------------------------------------------------------ the configuration diff

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  return lines;
}

/// The lines that differ between `a` (stored) and `b` (given), "-" and "+" in
/// file order, from a longest common subsequence of lines so that one inserted
/// line does not make every later line "differ".
std::vector<std::string> line_diff(const std::string& a_text, const std::string& b_text) {
  const auto a = split_lines(a_text), b = split_lines(b_text);
  std::size_t lo = 0;
  while (lo < a.size() && lo < b.size() && a[lo] == b[lo]) ++lo;
  std::size_t ea = a.size(), eb = b.size();
  while (ea > lo && eb > lo && a[ea - 1] == b[eb - 1]) --ea, --eb;
  const std::size_t n = ea - lo, m = eb - lo;
  std::vector<std::string> out;
  // Configurations are short; past this size a positional listing is good enough
  // and keeps the table small.
  if (n * m > 4'000'000) {
    for (std::size_t i = lo; i < ea; ++i) out.push_back("-" + a[i]);
    for (std::size_t j = lo; j < eb; ++j) out.push_back("+" + b[j]);
    return out;
  }
  // L[i][j]: length of the LCS of a[lo+i..ea) and b[lo+j..eb).
  std::vector<std::uint32_t> L((n + 1) * (m + 1), 0);
  auto at = [&](std::size_t i, std::size_t j) -> std::uint32_t& { return L[i * (m + 1) + j]; };
  for (std::size_t i = n; i-- > 0;)
    for (std::size_t j = m; j-- > 0;)
      at(i, j) = a[lo + i] == b[lo + j] ? at(i + 1, j + 1) + 1 : std::max(at(i + 1, j), at(i, j + 1));
  // Within each run of changes, removals come before additions, as in diff -u.
  std::vector<std::string> minus, plus;
  auto flush = [&] {
    // Appending, not "-" + l, sidesteps a false -Wrestrict of GCC 12.
    for (auto& l : minus) out.push_back(std::string(1, '-').append(l));
    for (auto& l : plus) out.push_back(std::string(1, '+').append(l));
    minus.clear();
    plus.clear();
  };
  std::size_t i = 0, j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[lo + i] == b[lo + j]) {
      flush();
      ++i, ++j;
    } else if (j < m && (i == n || at(i, j + 1) >= at(i + 1, j))) {
      plus.push_back(b[lo + j++]);
    } else {
      minus.push_back(a[lo + i++]);
    }
  }
  flush();
  return out;
}

std::string format_diff(const std::vector<std::string>& lines) {
  constexpr std::size_t kMax = 60;  // enough to see the change, short enough to read
  std::string s;
  for (std::size_t k = 0; k < lines.size() && k < kMax; ++k) s += "  " + lines[k] + "\n";
  if (lines.size() > kMax)
    s += "  ... and " + std::to_string(lines.size() - kMax) + " more differing lines\n";
  return s;
}

// ------------------------------------------------------------------ the connection

/// The connection and what every error message needs: the path and the timeout.
struct Conn {
  fs::path path;
  std::chrono::milliseconds timeout{0};
  DbHandle db;

  std::string locked_message() const {
    return "results store " + quoted(path) +
           " is locked by another process: another fragsim may be writing to it (waited " +
           std::to_string(timeout.count()) +
           " ms for its lock). Wait until that process finishes or stop it, or use another "
           "study folder (fragsim study --out DIR). Nothing was written.";
  }

  /// Throws the StoreError for a failed SQLite call, with a hint chosen by the error.
  [[noreturn]] void fail(int rc, std::string_view doing) const {
    const int primary = rc & 0xff;
    if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) throw StoreError(locked_message());
    std::string msg = "results store " + quoted(path) + ": " + std::string(doing) + " failed: ";
    msg += db ? sqlite3_errmsg(db.get()) : sqlite3_errstr(rc);
    msg += " (" + std::string(sqlite3_errstr(rc)) + "). ";
    // SQLite reports some writes on a full disk (growing the -shm file, say) as I/O errors.
    const bool no_space = primary == SQLITE_FULL || (db && sqlite3_system_errno(db.get()) == ENOSPC);
    switch (no_space ? SQLITE_FULL : primary) {
      case SQLITE_CORRUPT:
      case SQLITE_NOTADB:
        msg += "The file is damaged: restore it from a backup, salvage what is readable with "
               "`sqlite3 " + path.string() + " .recover`, or use another study folder (fragsim study --out DIR).";
        break;
      case SQLITE_FULL:
        msg += "The disk is full: free space and run the study again; it resumes from the "
               "events stored so far.";
        break;
      case SQLITE_READONLY:
      case SQLITE_PERM:
      case SQLITE_CANTOPEN:
      case SQLITE_AUTH:
        msg += "Check that the file and its directory exist and are writable, or use "
               "another study folder (fragsim study --out DIR).";
        break;
      case SQLITE_IOERR:
        msg += "The disk reported an I/O error: check the file system, then run the study "
               "again; it resumes from the events stored so far.";
        break;
      default:
        msg += "If the file is a fragsim results store this is a fragsim bug: please report "
               "it with this message.";
    }
    throw StoreError(msg);
  }

  void exec(const char* sql, std::string_view doing) const {
    const int rc = sqlite3_exec(db.get(), sql, nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) fail(rc, doing);
  }

  StmtHandle prepare(const std::string& sql, bool persistent = false) const {
    sqlite3_stmt* s = nullptr;
    const int rc = sqlite3_prepare_v3(db.get(), sql.c_str(), static_cast<int>(sql.size()),
                                      persistent ? SQLITE_PREPARE_PERSISTENT : 0, &s, nullptr);
    StmtHandle h(s);
    if (rc != SQLITE_OK) fail(rc, "preparing a query");
    return h;
  }

  /// Runs `fn` inside a transaction; rolls back when it throws so a failed
  /// operation leaves nothing behind.
  template <class Fn>
  auto transaction(const char* begin, std::string_view doing, Fn&& fn) const {
    exec(begin, doing);
    try {
      if constexpr (std::is_void_v<decltype(fn())>) {
        fn();
        exec("COMMIT", doing);
      } else {
        auto r = fn();
        exec("COMMIT", doing);
        return r;
      }
    } catch (...) {
      // The rollback's own error, if any, would hide the one that matters.
      sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
};

/// One use of a prepared statement: binds, steps, and resets on scope exit so
/// that no read transaction stays open (it would pin the WAL and block
/// checkpoints) and no binding leaks into the next use.
class Use {
 public:
  Use(const Conn& impl, const StmtHandle& s, std::string doing)
      : impl_(impl), s_(s.get()), doing_(std::move(doing)) {}
  ~Use() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;

  void bind(int i, double v) {
    // sqlite3_bind_double would bind NaN as NULL anyway; doing it here says so.
    check(std::isnan(v) ? sqlite3_bind_null(s_, i) : sqlite3_bind_double(s_, i, v));
  }
  void bind(int i, std::int64_t v) { check(sqlite3_bind_int64(s_, i, static_cast<sqlite3_int64>(v))); }
  void bind(int i, std::uint64_t v) { bind(i, std::bit_cast<std::int64_t>(v)); }
  void bind(int i, const std::string& v) {
    check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  /// True for a row, false when done; any error throws.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    if ((rc & 0xff) == SQLITE_CONSTRAINT && on_constraint_) on_constraint_(rc);
    impl_.fail(rc, doing_);
  }
  /// Called (and expected to throw) on a constraint violation, for a message
  /// that says which event clashed.
  void on_constraint(std::function<void(int)> f) { on_constraint_ = std::move(f); }

  double real(int c) const {
    return sqlite3_column_type(s_, c) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                     : sqlite3_column_double(s_, c);
  }
  std::int64_t i64(int c) const { return static_cast<std::int64_t>(sqlite3_column_int64(s_, c)); }
  std::uint64_t u64(int c) const { return std::bit_cast<std::uint64_t>(i64(c)); }
  std::string text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, c));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s_, c))) : std::string();
  }

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) impl_.fail(rc, doing_);
  }
  const Conn& impl_;
  sqlite3_stmt* s_;
  std::string doing_;
  std::function<void(int)> on_constraint_;
};

/// "1 event", "2 events".
std::string count_of(std::int64_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string describe(const EventKey& k) {
  std::ostringstream s;
  s.precision(17);
  s << "(variant=" << k.variant << ", R=" << k.R << ", eta_index=" << k.eta_index << ", seed=" << k.seed << ")";
  return s.str();
}

/// The first `n` bytes of the file (fewer if it is shorter); nullopt if it cannot be read.
std::optional<std::string> read_prefix(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

std::int64_t pragma_int(const Conn& impl, const char* pragma) {
  auto s = impl.prepare(std::string("PRAGMA ") + pragma);
  Use u(impl, s, "reading the file header");
  return u.step() ? u.i64(0) : 0;
}

const char* const kLeftUnchanged = " The file was left unchanged.";

/// The number of rows of a table.
std::int64_t row_count(const Conn& c, const std::string& table, std::string doing) {
  auto s = c.prepare("SELECT count(*) FROM " + table);
  Use u(c, s, std::move(doing));
  return u.step() ? u.i64(0) : 0;
}

// ------------------------------------------------------------------ the steps of open()

/// What is on disk at the store's path, checked before SQLite touches it.
struct OnDisk {
  bool exists = false;     ///< something is at the path (then a regular file)
  bool has_bytes = false;  ///< a file that is not empty (then it starts with the SQLite header)
};

/// Looks at the file before SQLite opens it: refuses a directory, a missing directory, an
/// unreadable file and a file that is not SQLite.
OnDisk inspect_file(const fs::path& db, const std::string& where) {
  std::error_code ec;
  const auto st = fs::status(db, ec);
  const bool exists = fs::exists(st);
  if (exists && !fs::is_regular_file(st))
    throw StoreError(where + " is not a regular file (a directory?). Give the path of a "
                     "results file, e.g. studies/quick/results.db.");
  if (!exists) {
    const fs::path dir = db.parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec))
      throw StoreError("cannot create " + where + ": directory " + quoted(dir) +
                       " does not exist. Create it, or use another study folder (fragsim study --out DIR).");
  }
  const bool has_bytes = exists && fs::file_size(db, ec) > 0;
  if (has_bytes) {
    // A SQLite file starts with this 16-byte string; anything else is not ours to open
    // (SQLite itself would only notice at the first query).
    static constexpr char kMagic[] = "SQLite format 3";  // + its terminating NUL
    const auto head = read_prefix(db, sizeof kMagic);
    if (!head)
      throw StoreError(where + " exists but cannot be read. Check its permissions, or use "
                       "another study folder (fragsim study --out DIR).");
    if (*head != std::string(kMagic, sizeof kMagic))
      throw StoreError(where + " is not a SQLite database (it does not start with the SQLite "
                       "header), so it is not a fragsim results store." + kLeftUnchanged +
                       " Use another study folder (fragsim study --out DIR), or move that file away.");
  }
  return {exists, has_bytes};
}

/// Opens the connection to c.path (creating the file only when none `exists`), with extended
/// result codes, the busy timeout and foreign keys.
void open_connection(Conn& c, bool exists) {
  sqlite3* raw = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (exists ? 0 : SQLITE_OPEN_CREATE);
  const int orc = sqlite3_open_v2(c.path.c_str(), &raw, flags, nullptr);
  c.db.reset(raw);  // even a failed open returns a handle that must be closed
  if (orc != SQLITE_OK) c.fail(orc, "opening");
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, static_cast<int>(std::min<std::chrono::milliseconds::rep>(
                                c.timeout.count(), std::numeric_limits<int>::max())));
  c.exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
}

/// Refuses a corrupt file (PRAGMA quick_check), reading only.
void refuse_corrupt(const Conn& c, const std::string& where) {
  sqlite3* raw = c.db.get();
  std::string problems;
  int qrc = SQLITE_OK;
  {
    sqlite3_stmt* s = nullptr;
    qrc = sqlite3_prepare_v2(raw, "PRAGMA quick_check(10)", -1, &s, nullptr);
    StmtHandle h(s);
    while (qrc == SQLITE_OK) {
      const int r = sqlite3_step(s);
      if (r == SQLITE_DONE) break;
      if (r != SQLITE_ROW) {
        qrc = r;
        break;
      }
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
      const std::string line = t ? t : "";
      if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
  }
  const int p = qrc & 0xff;
  if (p == SQLITE_BUSY || p == SQLITE_LOCKED) throw StoreError(c.locked_message());
  if (qrc != SQLITE_OK && p != SQLITE_CORRUPT && p != SQLITE_NOTADB) c.fail(qrc, "checking the file");
  if (qrc != SQLITE_OK) problems = sqlite3_errmsg(raw);
  if (!problems.empty())
    throw StoreError(where + " is corrupt (PRAGMA quick_check: " + problems + ")." +
                     kLeftUnchanged +
                     " Restore it from a backup, salvage what is readable with `sqlite3 " +
                     c.path.string() + " .recover`, or use another study folder (fragsim study --out DIR) "
                     "to start the study afresh.");
}

std::int64_t schema_objects(const Conn& c) { return row_count(c, "sqlite_schema", "reading the schema"); }

/// An empty database (a new file, a 0-byte file, or a SQLite file without tables)
/// holds nothing to lose: makes it a store of this study. The check is repeated
/// under the write lock in case another process is creating the same file.
void create_if_empty(const Conn& c, const std::string& config_hash, const std::string& config_text) {
  if (schema_objects(c) != 0 || pragma_int(c, "user_version") != 0) return;
  c.transaction("BEGIN IMMEDIATE", "creating the store", [&] {
    if (schema_objects(c) != 0) return;
    c.exec(schema_sql().c_str(), "creating the tables");
    c.exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
           "writing the application id");
    c.exec(("PRAGMA user_version = " + std::to_string(ResultsStore::schema_version)).c_str(),
           "writing the schema version");
    auto s = c.prepare(
        "INSERT INTO study (id, config_hash, config_text, code_version, created_utc, "
        "schema_version) VALUES (1, ?, ?, ?, ?, ?)");
    Use u(c, s, "recording the study");
    u.bind(1, config_hash);
    u.bind(2, config_text);
    u.bind(3, std::string(code_version()));
    u.bind(4, now_utc());
    u.bind(5, std::int64_t{ResultsStore::schema_version});
    u.step();
  });
}

/// The schema version of the store: this code's, or an older one that open() migrates
/// (ResultsStore::oldest_migrated_schema). Refuses any other, naming the fragsim that wrote it
/// when it can.
std::int64_t check_schema(const Conn& c, const std::string& where) {
  constexpr int schema_version = ResultsStore::schema_version;
  const auto v = pragma_int(c, "user_version");
  if (v >= ResultsStore::oldest_migrated_schema && v <= schema_version) return v;
  std::string writer;
  try {
    auto s = c.prepare("SELECT code_version FROM study WHERE id = 1");
    Use u(c, s, "reading the study");
    if (u.step()) writer = " (" + u.text(0) + ")";
  } catch (const StoreError&) {
    // The version hint is a courtesy; the refusal below is what matters.
  }
  // A store older than schema 3 lacks event columns that cannot be filled in afterwards
  // (they need the events re-run), so it is not migrated; a newer one may hold what this
  // code drops.
  const std::string why =
      v < schema_version
          ? std::string(" Its events lack fields this fragsim stores (") +
                (v < 2 ? "schema 2 added the two-phase end of a run: end rule, phase-1 state, breaks in "
                         "phase 2, E_diss_relax, contained contacts; "
                       : "") +
                "schema 3 added variants, the split of the final kinetic energy, the jets and the "
                "breaking modes), which only re-running them can give."
          : " It was written by a newer fragsim.";
  throw StoreError(where + " has schema version " + std::to_string(v) + ", but this fragsim (" +
                   std::string(code_version()) + ") reads schema version " +
                   std::to_string(schema_version) + " (and migrates schema " +
                   std::to_string(ResultsStore::oldest_migrated_schema) + ")." + why + kLeftUnchanged +
                   " Use the fragsim version that wrote it" + writer +
                   " to analyse or resume it, or use another study folder (fragsim study --out DIR) to run the study "
                   "afresh (fragsim study --new-study keeps the old results.db beside the new one).");
}

/// ALTER TABLE `table` ADD COLUMN for each field of `fields` that a store of schema `from` lacks.
template <class Record, std::size_t N>
void add_columns(const Conn& c, const char* table, const Field<Record> (&fields)[N], std::int64_t from) {
  for (const Field<Record>& f : fields) {
    if (f.added_in_schema <= from) continue;
    // A migrated column holds NULL in the old rows: only a nullable double can.
    if (f.member.index() != 0)
      throw std::logic_error(std::string("field ") + f.column + " added by a schema must be a double");
    c.exec(("ALTER TABLE " + std::string(table) + " ADD COLUMN " + column_ddl(f)).c_str(),
           "migrating: adding the column " + std::string(table) + "." + f.column);
  }
}

/// Migrates a store of schema `from` (checked by check_schema) to this code's schema in one
/// transaction: the columns added since `from` (nullable doubles: NULL in every stored row, read
/// back as NaN), study.schema_version and user_version. Returns the notice for the user; empty
/// when another process migrated the file first.
std::string migrate_schema(const Conn& c, const std::string& where, std::int64_t from) {
  constexpr int to = ResultsStore::schema_version;
  return c.transaction("BEGIN IMMEDIATE", "migrating the store to schema " + std::to_string(to), [&] {
    // Under the write lock: the version may have moved since it was checked.
    const std::int64_t v = pragma_int(c, "user_version");
    if (v == to) return std::string();
    if (v != from)
      throw StoreError(where + " changed its schema version from " + std::to_string(from) + " to " +
                       std::to_string(v) + " while being opened; nothing was migrated. Open it again.");
    add_columns(c, "events", kEventFields, v);
    add_columns(c, "fragments", kStoredFragmentFields, v);
    c.exec(("UPDATE study SET schema_version = " + std::to_string(to) + " WHERE id = 1").c_str(),
           "recording the schema version");
    c.exec(("PRAGMA user_version = " + std::to_string(to)).c_str(), "writing the schema version");
    std::string added;
    list_added(kEventFields, v, "events", added);
    list_added(kStoredFragmentFields, v, "fragments", added);
    const std::int64_t n_ev = row_count(c, "events", "counting the stored events");
    const std::int64_t n_fr = row_count(c, "fragments", "counting the stored fragments");
    return where + " had schema version " + std::to_string(v) + ": migrated to schema version " +
           std::to_string(to) + " in one transaction. New columns " + added + " are NULL (read as NaN) in the " +
           count_of(n_ev, "event") + " and " + count_of(n_fr, "fragment") +
           " stored before, and filled for the events stored from now on. A fragsim that reads schema " +
           std::to_string(v) + " only no longer opens this store.";
  });
}

/// The `study` row; a store without one is refused as damaged.
StoreInfo read_study_record(const Conn& c, const std::string& where) {
  auto s = c.prepare(
      "SELECT config_hash, config_text, code_version, created_utc FROM study WHERE id = 1");
  Use u(c, s, "reading the study");
  if (!u.step())
    throw StoreError(where + " has no study record, so it is damaged." + kLeftUnchanged +
                     " Restore it from a backup, or use another study folder (fragsim study --out DIR).");
  return {u.text(0), u.text(1), u.text(2), u.text(3)};
}

/// For a differing line "+key = ..." of a key added with a new default (ConfigKeyInfo::
/// earlier_value) that the stored text lacks: the stored study has the key at its earlier
/// value (a store older than the key, or one that set it so), which resumes it. Empty when no
/// such line differs.
std::string earlier_key_hint(const std::vector<std::string>& diff) {
  auto key_of = [](const std::string& line) { return line.substr(1, line.find_first_of(" =") - 1); };
  std::string hint;
  for (const ConfigKeyInfo& k : config_keys()) {
    if (k.earlier_value.empty()) continue;
    bool added = false, removed = false;
    for (const std::string& l : diff) {
      if (l.size() < 2 || key_of(l) != k.key) continue;
      added = added || l[0] == '+';
      removed = removed || l[0] == '-';
    }
    if (added && !removed)
      hint += "The stored study has " + k.section + "." + k.key + " = " + k.earlier_value +
              " (the value of every study before the key existed, which its text leaves out): to resume it, add " +
              k.key + " = " + k.earlier_value + " under [" + k.section + "] in the study file.\n";
  }
  return hint;
}

/// The refusal of a store that holds another study (`stored`, with `n_events` events) than
/// the given configuration, with the configuration lines that differ.
std::string another_study_message(const std::string& where, const StoreInfo& stored, std::int64_t n_events,
                                  const std::string& config_hash, const std::string& config_text, bool new_study) {
  const auto diff = line_diff(stored.config_text, config_text);
  std::string msg = where + " holds another study: configuration hash " + stored.config_hash +
                    " (" + count_of(n_events, "event") + ", created " + stored.created_utc +
                    " by fragsim " + stored.code_version +
                    "), while the given configuration has hash " + config_hash + ".\n";
  if (diff.empty())
    msg += "The two configuration texts are identical line by line, so the hashes differ "
           "for another reason (e.g. another code version or preset).\n";
  else
    msg += "Configuration lines that differ (- stored, + given):\n" + format_diff(diff) + earlier_key_hint(diff);
  if (new_study)
    msg += "--new-study never reuses an existing results store: use another store path (or "
           "delete that file yourself if its results are not needed).";
  else
    msg += "To resume the stored study, run it with its own configuration; to run the given "
           "configuration as a new study, run fragsim study with --new-study (it keeps the old "
           "results.db beside the new one) or with another --out folder.";
  msg += kLeftUnchanged;
  return msg;
}

/// --new-study: refuses a store of this configuration that already holds events or meta entries.
void refuse_reuse(const Conn& c, const std::string& where, std::int64_t n_events) {
  const std::int64_t n_meta = row_count(c, "meta", "counting the stored results");
  if (n_events > 0 || n_meta > 0)
    throw StoreError(where + " already holds " + count_of(n_events, "event") + " and " +
                     count_of(n_meta, "study result") + " of this configuration, and "
                     "--new-study refuses to reuse a store so that no result is overwritten." +
                     kLeftUnchanged +
                     " Use another store path, drop --new-study to resume this study, or delete "
                     "that file yourself if its results are not needed.");
}

/// WAL lets readers (a report) run beside the writer; with it, synchronous=NORMAL keeps
/// every commit across a process crash.
void switch_to_wal(const Conn& c, const std::string& where) {
  {
    auto s = c.prepare("PRAGMA journal_mode = WAL");
    Use u(c, s, "switching to WAL");
    const std::string mode = u.step() ? u.text(0) : "";
    if (mode != "wal")
      throw StoreError(where + ": the file system does not support SQLite's WAL mode (journal "
                       "mode is '" + mode + "'); a network file system is the usual cause. "
                       "Use a study folder on a local disk (fragsim study --out DIR).");
  }
  c.exec("PRAGMA synchronous = NORMAL", "setting synchronous");
}

}  // namespace

// The base holds the connection, so the statements below are finalized before it closes.
/// Binds the fields of `r` from parameter `c` on, in the order of `fields`; c ends past them.
template <class Record, std::size_t N>
void bind_fields(Use& u, int& c, const Record& r, const Field<Record> (&fields)[N]) {
  for (const Field<Record>& f : fields) {
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(m(r))>;
          if constexpr (std::is_same_v<T, bool>)
            u.bind(c, std::int64_t{m(r) ? 1 : 0});
          else if constexpr (std::is_same_v<T, std::uint32_t> || std::is_same_v<T, int>)
            u.bind(c, std::int64_t{m(r)});
          else
            u.bind(c, m(r));
        },
        f.member);
    ++c;
  }
}

/// Reads the fields of `r` from column `c` on, in the order of `fields`; c ends past them.
template <class Record, std::size_t N>
void read_fields(const Use& u, int& c, Record& r, const Field<Record> (&fields)[N]) {
  for (const Field<Record>& f : fields) {
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(m(r))>;
          if constexpr (std::is_same_v<T, double>) m(r) = u.real(c);
          else if constexpr (std::is_same_v<T, bool>) m(r) = u.i64(c) != 0;
          else if constexpr (std::is_same_v<T, std::uint32_t>) m(r) = static_cast<std::uint32_t>(u.i64(c));
          else if constexpr (std::is_same_v<T, int>) m(r) = static_cast<int>(u.i64(c));
          else if constexpr (std::is_same_v<T, std::uint64_t>) m(r) = u.u64(c);
          else m(r) = u.text(c);
        },
        f.member);
    ++c;
  }
}

struct ResultsStore::Impl : Conn {
  StoreInfo info;
  std::int64_t file_schema = ResultsStore::schema_version;  ///< the file's user_version
  std::string notice;
  std::mutex mutex;
  StmtHandle has_stmt, insert_event, insert_fragment, put_meta_stmt, get_meta_stmt;
  bool wrote = false;  ///< an event or a meta value was stored through this connection

  /// A writer leaves everything it committed in results.db itself: SQLite checkpoints the log
  /// into the file when its last connection closes, but not while another one is open (a
  /// reader such as fragsim.open_study polling the store), and then results.db alone, copied
  /// without its -wal, would lack the last events. A FULL checkpoint (waiting for readers up
  /// to the busy timeout) does it in any case; a failure leaves the log, which SQLite reads.
  ~Impl() {
    if (!wrote || !db) return;
    has_stmt.reset();
    insert_event.reset();
    insert_fragment.reset();
    put_meta_stmt.reset();
    get_meta_stmt.reset();
    sqlite3_wal_checkpoint_v2(db.get(), nullptr, SQLITE_CHECKPOINT_FULL, nullptr, nullptr);
  }

  /// Migrates the file to this code's schema (a no-op if it has it) and prepares the INSERTs,
  /// which name every column of this schema.
  void migrate(const std::string& where) {
    if (file_schema < ResultsStore::schema_version) {
      notice = migrate_schema(*this, where, file_schema);
      file_schema = ResultsStore::schema_version;
    }
    std::string ins = "INSERT INTO events (" + event_columns() + ", n_fragments, stored_utc) VALUES (?";
    for (std::size_t k = 1; k < 5 + std::size(kEventFields) + 2; ++k) ins += ", ?";
    ins += ")";
    insert_event = prepare(ins, true);
    std::string frag = "INSERT INTO fragments (event_id, rank" + column_list(kStoredFragmentFields) + ") VALUES (?, ?";
    for (std::size_t k = 0; k < std::size(kStoredFragmentFields); ++k) frag += ", ?";
    insert_fragment = prepare(frag + ")", true);
  }

  /// Prepares the statements that every call reuses, but the INSERTs of events and fragments:
  /// those once the file has this code's schema (migrate()).
  void prepare_statements() {
    has_stmt = prepare(
        "SELECT 1 FROM events WHERE config_hash = ? AND variant = ? AND R = ? AND eta_index = ? AND seed = ?", true);
    put_meta_stmt = prepare(
        "INSERT INTO meta (key, value, updated_utc) VALUES (?, ?, ?) "
        "ON CONFLICT (key) DO UPDATE SET value = excluded.value, updated_utc = excluded.updated_utc",
        true);
    get_meta_stmt = prepare("SELECT value FROM meta WHERE key = ?", true);
  }
};

// ------------------------------------------------------------------ open

ResultsStore::ResultsStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ResultsStore::ResultsStore(ResultsStore&&) noexcept = default;
ResultsStore& ResultsStore::operator=(ResultsStore&&) noexcept = default;
ResultsStore::~ResultsStore() = default;

const fs::path& ResultsStore::path() const { return impl_->path; }
const StoreInfo& ResultsStore::info() const { return impl_->info; }
int ResultsStore::file_schema() const { return static_cast<int>(impl_->file_schema); }
const std::string& ResultsStore::notice() const { return impl_->notice; }

ResultsStore ResultsStore::open_existing(const fs::path& db, std::chrono::milliseconds busy_timeout) {
  std::error_code ec;
  if (!fs::is_regular_file(db, ec)) {
    throw StoreError("results store " + quoted(db) + " does not exist. Give the results.db of a study " +
                     "(fragsim study writes it to its --out folder).");
  }
  // Read the study's own hash and text first (read-only), then open as that study, so
  // that every check of open() applies.
  std::string hash, text;
  sqlite3* raw = nullptr;
  if (sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(raw, static_cast<int>(busy_timeout.count()));
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(raw, "SELECT config_hash, config_text FROM study WHERE id = 1", -1, &st, nullptr) ==
            SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      const auto* h = sqlite3_column_text(st, 0);
      const auto* t = sqlite3_column_text(st, 1);
      if (h) hash = reinterpret_cast<const char*>(h);
      if (t) text = reinterpret_cast<const char*>(t);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(raw);
  if (hash.empty()) {
    throw StoreError("results store " + quoted(db) + " holds no fragsim study (not a results store, or damaged)." +
                     kLeftUnchanged + " Give the results.db of a study.");
  }
  return open_store(db, hash, text, false, busy_timeout, false);
}

ResultsStore ResultsStore::open(const fs::path& db, const std::string& config_hash,
                                const std::string& config_text, bool new_study,
                                std::chrono::milliseconds busy_timeout) {
  return open_store(db, config_hash, config_text, new_study, busy_timeout, true);
}

ResultsStore ResultsStore::open_store(const fs::path& db, const std::string& config_hash,
                                      const std::string& config_text, bool new_study,
                                      std::chrono::milliseconds busy_timeout, bool migrate) {
  auto impl = std::make_unique<Impl>();
  Impl& I = *impl;
  I.path = db;
  I.timeout = busy_timeout;
  const std::string where = "results store " + quoted(db);

  // What is on disk decides everything else; look before SQLite touches it.
  const OnDisk disk = inspect_file(db, where);
  open_connection(I, disk.exists);
  // Only reads until the file is known to be a sound store of this study.
  if (disk.has_bytes) refuse_corrupt(I, where);
  create_if_empty(I, config_hash, config_text);

  // A file with data: accept it only if it is a store of this schema and study.
  if (pragma_int(I, "application_id") != kApplicationId)
    throw StoreError(where + " is a SQLite database of another application, not a fragsim "
                     "results store." + kLeftUnchanged + " Use another study folder (fragsim study --out DIR).");
  I.file_schema = check_schema(I, where);
  I.info = read_study_record(I, where);
  const std::int64_t n_events = row_count(I, "events", "counting the stored results");
  if (I.info.config_hash != config_hash)
    throw StoreError(another_study_message(where, I.info, n_events, config_hash, config_text, new_study));
  if (new_study) refuse_reuse(I, where, n_events);

  // Only now may the file be changed.
  switch_to_wal(I, where);
  I.prepare_statements();
  if (migrate || I.file_schema == schema_version) I.migrate(where);
  return ResultsStore(std::move(impl));
}

// ------------------------------------------------------------------ events

bool ResultsStore::has(const EventKey& key) {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  if (std::isnan(key.R)) return false;
  Use u(I, I.has_stmt, "looking up an event");
  u.bind(1, key.config_hash);
  u.bind(2, std::int64_t{key.variant});
  u.bind(3, key.R);
  u.bind(4, std::int64_t{key.eta_index});
  u.bind(5, key.seed);
  return u.step();
}

std::size_t ResultsStore::size() {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  return static_cast<std::size_t>(row_count(I, "events", "counting events"));
}

std::vector<EventKey> ResultsStore::keys() {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  auto s = I.prepare(std::string("SELECT config_hash, variant, R, eta_index, seed FROM events") + kEventOrder);
  Use u(I, s, "listing events");
  std::vector<EventKey> out;
  while (u.step()) out.push_back({u.text(0), static_cast<int>(u.i64(1)), u.real(2), static_cast<int>(u.i64(3)), u.u64(4)});
  return out;
}

void ResultsStore::put(const EventRecord& r) { put_many(std::span<const EventRecord>(&r, 1)); }

void ResultsStore::put_many(std::span<const EventRecord> records) {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  I.wrote = true;
  const std::string where = "results store " + quoted(I.path);
  for (const EventRecord& r : records) {
    if (r.key.config_hash != I.info.config_hash)
      throw StoreError(where + ": event " + describe(r.key) + " has configuration hash " +
                       r.key.config_hash + " but the store holds study " + I.info.config_hash +
                       "; nothing was written. Events of another configuration belong in another "
                       "store (another study folder).");
    if (std::isnan(r.key.R))
      throw StoreError(where + ": event " + describe(r.key) + " has R = NaN, which cannot be a "
                       "key; nothing was written. Check the study grid.");
  }
  if (records.empty()) return;

  if (!I.insert_event) I.migrate(where);  // open_existing of a store of an older schema
  I.transaction("BEGIN IMMEDIATE", records.size() == 1 ? "storing an event" : "storing a batch of events", [&] {
   for (const EventRecord& r : records) {
    {
      Use u(I, I.insert_event, "storing an event");
      u.on_constraint([&](int rc) {
        if (rc == SQLITE_CONSTRAINT_UNIQUE || rc == SQLITE_CONSTRAINT_PRIMARYKEY)
          throw StoreError(where + ": event " + describe(r.key) +
                           " is already stored; the stored event was left unchanged and nothing "
                           "was written. A study skips the events the store already has (has()), "
                           "so this is a fragsim bug: please report it with this message.");
        throw StoreError(where + ": event " + describe(r.key) + " was refused by the schema (" +
                         sqlite3_errmsg(I.db.get()) + "); nothing was written. This is a fragsim "
                         "bug: please report it with this message.");
      });
      int c = 1;
      u.bind(c++, r.key.config_hash);
      u.bind(c++, std::int64_t{r.key.variant});
      u.bind(c++, r.key.R);
      u.bind(c++, std::int64_t{r.key.eta_index});
      u.bind(c++, r.key.seed);
      bind_fields(u, c, r, kEventFields);
      u.bind(c++, static_cast<std::int64_t>(r.fragments.size()));
      u.bind(c++, now_utc());
      u.step();
    }
    const std::int64_t id = sqlite3_last_insert_rowid(I.db.get());
    for (std::size_t k = 0; k < r.fragments.size(); ++k) {
      Use u(I, I.insert_fragment, "storing a fragment");
      u.bind(1, id);
      u.bind(2, static_cast<std::int64_t>(k));
      int c = 3;
      bind_fields(u, c, r.fragments[k], kStoredFragmentFields);
      u.step();
    }
   }
  });
}

std::vector<EventRecord> ResultsStore::load_all() {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  // One read transaction: a consistent snapshot even while another process writes.
  return I.transaction("BEGIN", "reading the events", [&] {
    std::vector<EventRecord> out;
    std::unordered_map<std::int64_t, std::size_t> index;  // event id -> position in out
    std::vector<std::int64_t> expected;                    // n_fragments per event
    // The version under this read transaction: another process may have migrated the file.
    I.file_schema = pragma_int(I, "user_version");
    {
      auto s = I.prepare("SELECT id, config_hash, variant, R, eta_index, seed" + select_list(kEventFields, I.file_schema) +
                         ", n_fragments FROM events" + kEventOrder);
      Use u(I, s, "reading the events");
      while (u.step()) {
        EventRecord r;
        r.key = {u.text(1), static_cast<int>(u.i64(2)), u.real(3), static_cast<int>(u.i64(4)), u.u64(5)};
        int c = 6;
        read_fields(u, c, r, kEventFields);
        expected.push_back(u.i64(c));
        index.emplace(u.i64(0), out.size());
        out.push_back(std::move(r));
      }
    }
    {
      auto s = I.prepare("SELECT event_id, rank" + select_list(kStoredFragmentFields, I.file_schema) +
                         " FROM fragments ORDER BY event_id, rank");
      Use u(I, s, "reading the fragments");
      while (u.step()) {
        const auto it = index.find(u.i64(0));
        if (it == index.end() || u.i64(1) != static_cast<std::int64_t>(out[it->second].fragments.size()))
          throw StoreError("results store " + quoted(I.path) + " is inconsistent: fragment " +
                           std::to_string(u.i64(1)) + " of event id " + std::to_string(u.i64(0)) +
                           " has no event or is out of sequence. Restore the file from a backup, "
                           "or use another study folder (fragsim study --out DIR).");
        int c = 2;
        read_fields(u, c, out[it->second].fragments.emplace_back(), kStoredFragmentFields);
      }
    }
    // The fragment count written with each event guards against a partial event,
    // which the one-transaction put() should make impossible.
    for (std::size_t k = 0; k < out.size(); ++k)
      if (static_cast<std::int64_t>(out[k].fragments.size()) != expected[k])
        throw StoreError("results store " + quoted(I.path) + " is inconsistent: event " +
                         describe(out[k].key) + " has " + std::to_string(out[k].fragments.size()) +
                         " fragments stored but recorded " + std::to_string(expected[k]) +
                         ". Restore the file from a backup, or use another study folder (fragsim study --out DIR).");
    return out;
  });
}

std::vector<StoredTiming> ResultsStore::timings() {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  auto s = I.prepare(std::string("SELECT config_hash, variant, R, eta_index, seed, eta_nominal, t_sim, wave_time, steps, "
                                 "wall, n_fragments FROM events") + kEventOrder);
  Use u(I, s, "reading the events' timings");
  std::vector<StoredTiming> out;
  while (u.step()) {
    StoredTiming t;
    t.key = {u.text(0), static_cast<int>(u.i64(1)), u.real(2), static_cast<int>(u.i64(3)), u.u64(4)};
    t.eta_nominal = u.real(5);
    t.t_sim = u.real(6);
    t.wave_time = u.real(7);
    t.steps = u.u64(8);
    t.wall = u.real(9);
    t.n_fragments = u.u64(10);
    out.push_back(std::move(t));
  }
  return out;
}

// ------------------------------------------------------------------ meta

void ResultsStore::put_meta(const std::string& key, const std::string& value) {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  I.wrote = true;
  // A single statement is its own transaction; the busy timeout applies to it.
  Use u(I, I.put_meta_stmt, "storing a study result");
  u.bind(1, key);
  u.bind(2, value);
  u.bind(3, now_utc());
  u.step();
}

std::optional<std::string> ResultsStore::get_meta(const std::string& key) {
  Impl& I = *impl_;
  std::lock_guard lock(I.mutex);
  Use u(I, I.get_meta_stmt, "reading a study result");
  u.bind(1, key);
  if (!u.step()) return std::nullopt;
  return u.text(0);
}

}  // namespace fragsim
