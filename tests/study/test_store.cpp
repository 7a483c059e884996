// The results store: round trips bit for bit, and refuses every file it must not
// use (another study, corrupt, not SQLite, locked) without changing it; a process
// killed while writing leaves only complete events.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "study/event_fields.hpp"
#include "study/event_fixtures.hpp"
#include "study/store.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using namespace testing_events;

const std::string kHash = kFixtureHash;
const std::string kText =
    "[material]\n"
    "Y = 5.9e9\n"
    "[grid]\n"
    "R = [10, 20]\n"
    "eta = [0.1, 0.2, 0.3]\n"
    "n_events = 4\n";

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Runs `body`, expects a StoreError and returns its message.
template <class Fn>
std::string store_error(Fn&& body) {
  try {
    body();
  } catch (const StoreError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a StoreError";
  return {};
}

/// A raw connection, for doing to the file what another program would.
struct RawDb {
  sqlite3* db = nullptr;
  explicit RawDb(const fs::path& p) { EXPECT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK); }
  ~RawDb() { sqlite3_close(db); }
  int exec(const std::string& sql) { return sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr); }
  std::int64_t scalar(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    std::int64_t v = -1;
    if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return v;
  }
};

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fragsim_store_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = dir_ / "study.sqlite";
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A closed store holding `n` events of `n_frag` fragments each.
  void fill(std::size_t n, std::size_t n_frag) {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    for (std::size_t i = 0; i < n; ++i) s.put(make_event(i, n_frag));
  }

  /// Expects opening to fail with a message naming the path, and the file untouched.
  std::string expect_refused_unchanged(const std::string& hash, const std::string& text,
                                       bool new_study) {
    const std::string before = read_bytes(db_);
    const std::string msg = store_error([&] { ResultsStore::open(db_, hash, text, new_study); });
    EXPECT_NE(msg.find(db_.string()), std::string::npos) << msg;
    EXPECT_EQ(read_bytes(db_), before) << "the refused file was changed";
    return msg;
  }

  fs::path dir_, db_;
};

// A reader with the store open when the writer closes (fragsim.open_study polling a running
// study) kept SQLite from checkpointing its log on close: results.db alone, copied without its
// -wal, then held no event. The writer checkpoints the log itself when it closes.
TEST_F(StoreTest, ClosedWriterLeavesEveryEventInTheFileWhileAReaderHoldsItOpen) {
  RawDb* reader = nullptr;
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    reader = new RawDb(db_);  // an idle connection, as a polling reader leaves it between reads
    EXPECT_EQ(reader->scalar("SELECT count(*) FROM events"), 0);
    for (std::size_t i = 0; i < 6; ++i) s.put(make_event(i, 3));
    s.put_meta("E_s_calibration", "1.5e6");
  }
  const fs::path copy = dir_ / "copy.sqlite";
  fs::copy_file(db_, copy);  // the file alone, as a user copying results.db would
  delete reader;
  ASSERT_FALSE(fs::exists(dir_ / "copy.sqlite-wal"));
  RawDb c(copy);
  EXPECT_EQ(c.scalar("SELECT count(*) FROM events"), 6);
  EXPECT_EQ(c.scalar("SELECT count(*) FROM fragments"), 18);
  EXPECT_EQ(c.scalar("SELECT count(*) FROM meta WHERE key = 'E_s_calibration'"), 1);
}

TEST_F(StoreTest, CreatePutReopenLoadAllEqualsWhatWasPut) {
  std::vector<EventRecord> put;
  put.push_back(make_event(5, 3, 20.0, 1));
  put.push_back(make_event(2, 0, 10.0, 2));  // an event without fragments is legal
  put.push_back(make_event(9, 7, 10.0, 0));
  put.push_back(make_event(1, 4, 10.0, 2));
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    EXPECT_EQ(s.info().config_hash, kHash);
    EXPECT_EQ(s.info().config_text, kText);
    EXPECT_FALSE(s.info().code_version.empty());
    EXPECT_EQ(s.info().created_utc.size(), 20u);  // 2024-05-01T12:00:00Z
    EXPECT_EQ(s.size(), 0u);
    for (const auto& r : put) {
      EXPECT_FALSE(s.has(r.key));
      s.put(r);
      EXPECT_TRUE(s.has(r.key));
    }
    EXPECT_FALSE(s.has(make_event(3, 0, 10.0, 2).key));             // other seed
    EXPECT_FALSE(s.has(make_event(5, 0, 20.0, 2).key));             // other eta_index
    EXPECT_FALSE(s.has(make_event(5, 0, 20.5, 1).key));             // other R
    EXPECT_FALSE(s.has(make_event(5, 0, 20.0, 1, "hash-b").key));   // other study
  }
  auto s = ResultsStore::open(db_, kHash, kText, false);
  EXPECT_EQ(s.size(), put.size());
  // Deterministic order: R, then eta_index, then seed.
  std::vector<EventRecord> expected = {put[2], put[3], put[1], put[0]};
  const auto loaded = s.load_all();
  ASSERT_EQ(loaded.size(), expected.size());
  for (std::size_t k = 0; k < loaded.size(); ++k) {
    SCOPED_TRACE("event " + std::to_string(k));
    expect_same(loaded[k], expected[k]);
  }
  const auto keys = s.keys();
  ASSERT_EQ(keys.size(), expected.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    EXPECT_EQ(keys[k].seed, expected[k].key.seed);
    EXPECT_EQ(keys[k].eta_index, expected[k].key.eta_index);
    EXPECT_EQ(bits(keys[k].R), bits(expected[k].key.R));
    EXPECT_EQ(keys[k].config_hash, kHash);
    EXPECT_TRUE(s.has(keys[k]));
  }
  // The columns by name, as a reader using SQL sees them (make_event: odd seeds are capped).
  RawDb raw(db_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE end_rule = 'time cap' AND relaxed = 0"), 3);
  EXPECT_EQ(raw.scalar("SELECT phase1_broken + phase1_fragments + breaks_phase2 FROM events WHERE seed = 9"),
            145 + 227 + 318);
  EXPECT_EQ(raw.scalar("SELECT contained_contacts FROM events WHERE seed = 2"), 1'000'000'000'026);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE phase1_rule = 'quiet'"), 1);  // seed 9
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE E_diss_relax > 0 AND wave_time > 0 AND "
                       "phase1_time > 0 AND phase1_E_R > 0"), 4);
}

TEST_F(StoreTest, DoublesAndIntegersRoundTripBitForBit) {
  const double tricky[] = {0.1,
                           1.0 / 3.0,
                           1e-300,
                           -0.0,
                           0.0,
                           2.0,
                           -7.0,
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::epsilon(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           9007199254740993.0,  // 2^53 + 1 rounds: an integral double near the int64 edge
                           9.2233720368547758e18,
                           std::nextafter(1.0, 2.0),
                           3.141592653589793};
  std::vector<EventRecord> put;
  std::uint64_t seed = (std::uint64_t{1} << 63) + 12345;  // > 2^63: negative as int64
  for (const double v : tricky) {
    EventRecord r = make_event(seed++, 2, 1.0 / 3.0, 1);
    r.eta_nominal = r.v0 = r.M_A = r.M_B = r.M_tot = r.E_0 = r.E_R = v;
    EnergySample& l = r.final_energy;
    l.K = l.U_beams = l.U_contacts = l.E_diss = l.E_diss_relax = r.ledger_error = r.max_rel_error = v;
    r.t_sim = r.wave_time = r.wall = r.phase1.time = r.phase1.E_R = v;
    r.fragments[0].mass = r.fragments[0].vx = r.fragments[0].vy = v;
    r.fragments[0].cx = r.fragments[0].cy = r.fragments[0].kinetic = r.fragments[0].spin = r.fragments[0].K_rot = v;
    r.fragments[1].vy = r.fragments[1].spin = r.fragments[1].cy = -v;
    r.steps = std::numeric_limits<std::uint64_t>::max() - seed;
    r.N_c_breakable = r.broken = std::numeric_limits<std::uint32_t>::max();
    r.phase1.broken = r.phase1.fragments = r.breaks_phase2 = std::numeric_limits<std::uint32_t>::max();
    r.contained_contacts = std::numeric_limits<std::uint64_t>::max() - 2 * seed;  // >= 2^63 for some
    r.phase1.rule = seed % 2 ? "" : "t_1 \"quoted\" ü";  // empty and awkward text
    r.fragments[1].polygons = std::numeric_limits<std::uint32_t>::max();
    r.fragments[1].body = -1;
    put.push_back(r);
  }
  EventRecord nan_event = make_event(3, 1);
  nan_event.ledger_error = std::numeric_limits<double>::quiet_NaN();
  nan_event.phase1.E_R = std::numeric_limits<double>::quiet_NaN();
  nan_event.fragments[0].vx = std::numeric_limits<double>::quiet_NaN();
  nan_event.fragments[0].spin = std::numeric_limits<double>::quiet_NaN();
  put.push_back(nan_event);
  EventRecord max_seed = make_event(std::numeric_limits<std::uint64_t>::max(), 1, -0.0, -3);
  put.push_back(max_seed);
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    for (const auto& r : put) s.put(r);
  }
  auto s = ResultsStore::open(db_, kHash, kText, false);
  auto loaded = s.load_all();
  ASSERT_EQ(loaded.size(), put.size());
  for (const auto& r : put) {
    const auto it = std::find_if(loaded.begin(), loaded.end(), [&](const EventRecord& l) {
      return l.key.seed == r.key.seed && l.key.eta_index == r.key.eta_index;
    });
    ASSERT_NE(it, loaded.end()) << "seed " << r.key.seed;
    SCOPED_TRACE("seed " + std::to_string(r.key.seed));
    expect_same(*it, r);
    EXPECT_TRUE(s.has(r.key));
  }
  // Raw SQL sees IEEE reals (not integers) even for integral values such as -0.0.
  RawDb raw(db_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE typeof(U_contacts) NOT IN ('real', 'null')"), 0);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE ledger_error IS NULL"), 1);  // the NaN
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE phase1_E_R IS NULL"), 1);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE typeof(phase1_time) NOT IN ('real', 'null')"), 0);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments WHERE typeof(K_rot) NOT IN ('real', 'null')"), 0);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments WHERE spin IS NULL"), 1);  // the NaN
}

TEST_F(StoreTest, SeedsAboveTwoToThe63AreOrderedAsUnsigned) {
  const std::uint64_t big = std::uint64_t{1} << 63;
  const std::vector<std::uint64_t> seeds = {big + 1, 1, std::numeric_limits<std::uint64_t>::max(),
                                            big - 1, 0, big};
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    for (const auto seed : seeds) s.put(make_event(seed, 1));
  }
  auto s = ResultsStore::open(db_, kHash, kText, false);
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint64_t> got;
  for (const auto& r : s.load_all()) got.push_back(r.key.seed);
  EXPECT_EQ(got, sorted);
  got.clear();
  for (const auto& k : s.keys()) got.push_back(k.seed);
  EXPECT_EQ(got, sorted);
}

TEST_F(StoreTest, DuplicateOrForeignEventIsRefusedAndNothingChanges) {
  auto s = ResultsStore::open(db_, kHash, kText, false);
  const EventRecord first = make_event(4, 3);
  s.put(first);
  EventRecord again = make_event(4, 5);  // same key, other content
  std::string msg = store_error([&] { s.put(again); });
  EXPECT_NE(msg.find("already stored"), std::string::npos) << msg;
  EXPECT_NE(msg.find(db_.string()), std::string::npos) << msg;
  msg = store_error([&] { s.put(make_event(5, 2, 10.0, 0, "hash-b")); });
  EXPECT_NE(msg.find("hash-b"), std::string::npos) << msg;
  msg = store_error([&] { s.put(make_event(6, 2, std::numeric_limits<double>::quiet_NaN())); });
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  const auto loaded = s.load_all();
  ASSERT_EQ(loaded.size(), 1u);
  expect_same(loaded[0], first);
  RawDb raw(db_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments"), 3);
}

TEST_F(StoreTest, PutManyStoresABatchInOneTransactionOrNothing) {
  auto s = ResultsStore::open(db_, kHash, kText, false);
  const std::vector<EventRecord> batch = {make_event(1, 2), make_event(2, 0), make_event(3, 4)};
  s.put_many(batch);
  EXPECT_EQ(s.size(), 3u);
  // A batch with one event already stored is refused whole: the new events are not stored.
  const std::vector<EventRecord> bad = {make_event(7, 1), make_event(2, 3), make_event(8, 1)};
  const std::string msg = store_error([&] { s.put_many(bad); });
  EXPECT_NE(msg.find("already stored"), std::string::npos) << msg;
  EXPECT_FALSE(s.has(make_event(7, 1).key));
  EXPECT_FALSE(s.has(make_event(8, 1).key));
  const auto loaded = s.load_all();
  ASSERT_EQ(loaded.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) expect_same(loaded[k], batch[k]);
  RawDb raw(db_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments"), 6);
  // The timings of the cost model: one per event, in key order, with their wall times.
  const auto t = s.timings();
  ASSERT_EQ(t.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(t[k].key.seed, batch[k].key.seed);
    EXPECT_EQ(bits(t[k].wall), bits(batch[k].wall));
    EXPECT_EQ(t[k].steps, batch[k].steps);
    EXPECT_EQ(t[k].n_fragments, batch[k].fragments.size());
    EXPECT_EQ(bits(t[k].t_sim), bits(batch[k].t_sim));
  }
}

TEST_F(StoreTest, MetaStoresReplacesAndPersists) {
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    EXPECT_FALSE(s.get_meta("E_s").has_value());
    s.put_meta("E_s", "1.5e4");
    s.put_meta("E_d", "17");
    s.put_meta("E_s", "1.25e4");  // re-measured after the sweep
  }
  auto s = ResultsStore::open(db_, kHash, kText, false);
  EXPECT_EQ(s.get_meta("E_s").value_or(""), "1.25e4");
  EXPECT_EQ(s.get_meta("E_d").value_or(""), "17");
  EXPECT_FALSE(s.get_meta("eta_c").has_value());
}

TEST_F(StoreTest, AnotherConfigurationIsRefusedWithTheDifferingLines) {
  fill(2, 3);
  std::string other = kText;
  other.replace(other.find("R = [10, 20]"), 12, "R = [10, 30]");
  other += "extra = true\n";
  const std::string msg = expect_refused_unchanged("hash-b", other, false);
  EXPECT_NE(msg.find("\n  -R = [10, 20]\n  +R = [10, 30]\n"), std::string::npos) << msg;
  EXPECT_NE(msg.find("+extra = true"), std::string::npos) << msg;
  // Only the differing lines are listed.
  EXPECT_EQ(msg.find("Y = 5.9e9"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("eta = [0.1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--new-study"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hash-a"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hash-b"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 events"), std::string::npos) << msg;

  // The same, asking for a new study: never reuse the file.
  const std::string msg2 = expect_refused_unchanged("hash-b", other, true);
  EXPECT_NE(msg2.find("another store path"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("-R = [10, 20]"), std::string::npos) << msg2;

  // Identical texts with different hashes still refuse, and say so.
  const std::string msg3 = expect_refused_unchanged("hash-c", kText, false);
  EXPECT_NE(msg3.find("identical"), std::string::npos) << msg3;

  auto s = ResultsStore::open(db_, kHash, kText, false);  // the stored study still resumes
  EXPECT_EQ(s.size(), 2u);
}

TEST_F(StoreTest, NewStudyRefusesAStoreWithResultsButCreatesOrReusesAnEmptyOne) {
  {
    auto s = ResultsStore::open(db_, kHash, kText, true);  // missing file: created
    EXPECT_EQ(s.size(), 0u);
  }
  {
    auto s = ResultsStore::open(db_, kHash, kText, true);  // same study, nothing stored yet
    s.put(make_event(1, 2));
  }
  std::string msg = expect_refused_unchanged(kHash, kText, true);
  EXPECT_NE(msg.find("already holds 1 event and 0 study results"), std::string::npos) << msg;
  EXPECT_NE(msg.find("another store path"), std::string::npos) << msg;
  EXPECT_NE(msg.find("drop --new-study"), std::string::npos) << msg;

  const fs::path meta_only = dir_ / "meta_only.sqlite";
  ResultsStore::open(meta_only, kHash, kText, false).put_meta("E_s", "1");
  msg = store_error([&] { ResultsStore::open(meta_only, kHash, kText, true); });
  EXPECT_NE(msg.find("0 events and 1 study result "), std::string::npos) << msg;

  auto s = ResultsStore::open(db_, kHash, kText, false);
  EXPECT_EQ(s.size(), 1u);
}

TEST_F(StoreTest, EmptyFileBecomesAStore) {
  write_bytes(db_, "");
  auto s = ResultsStore::open(db_, kHash, kText, false);
  s.put(make_event(1, 1));
  EXPECT_EQ(s.size(), 1u);
}

TEST_F(StoreTest, MissingDirectoryIsAnError) {
  const fs::path p = dir_ / "no" / "such" / "dir" / "study.sqlite";
  const std::string msg = store_error([&] { ResultsStore::open(p, kHash, kText, false); });
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(StoreTest, NonDatabaseFilesAreRefusedUnchanged) {
  write_bytes(db_, "[material]\nY = 5.9e9\n# a configuration passed as --db by mistake\n");
  std::string msg = expect_refused_unchanged(kHash, kText, false);
  EXPECT_NE(msg.find("not a SQLite database"), std::string::npos) << msg;
  msg = expect_refused_unchanged(kHash, kText, true);
  EXPECT_NE(msg.find("not a SQLite database"), std::string::npos) << msg;

  std::mt19937_64 rng(42);
  std::string noise(10000, '\0');
  for (auto& c : noise) c = static_cast<char>(rng() & 0xff);
  write_bytes(db_, noise);
  msg = expect_refused_unchanged(kHash, kText, false);
  EXPECT_NE(msg.find("not a SQLite database"), std::string::npos) << msg;
}

TEST_F(StoreTest, CorruptDatabasesAreRefusedUnchanged) {
  fill(40, 100);
  const std::string good = read_bytes(db_);
  ASSERT_GT(good.size(), 20u * 4096u);  // many pages, so the damage below hits data
  const std::size_t page = 4096;  // SQLite's default page size
  std::mt19937_64 rng(7);

  // Truncated in the middle of a page.
  write_bytes(db_, good.substr(0, (good.size() / page / 2) * page + page / 2));
  std::string msg = expect_refused_unchanged(kHash, kText, false);
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;

  // Pages overwritten with random bytes (a disk error, a stray write).
  std::string damaged = good;
  for (std::size_t p = 3; p * page < good.size(); p += 4)
    for (std::size_t k = 0; k < page; ++k) damaged[p * page + k] = static_cast<char>(rng() & 0xff);
  write_bytes(db_, damaged);
  msg = expect_refused_unchanged(kHash, kText, false);
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;

  // A valid SQLite header followed by garbage.
  std::string garbage = good.substr(0, 100);
  for (std::size_t k = 100; k < 8 * page; ++k) garbage += static_cast<char>(rng() & 0xff);
  write_bytes(db_, garbage);
  msg = expect_refused_unchanged(kHash, kText, false);
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;

  // The whole file random after its 16-byte magic.
  std::string noise = good.substr(0, 16);
  for (std::size_t k = 16; k < good.size(); ++k) noise += static_cast<char>(rng() & 0xff);
  write_bytes(db_, noise);
  expect_refused_unchanged(kHash, kText, false);

  EXPECT_FALSE(fs::exists(db_.string() + "-journal"));
}

TEST_F(StoreTest, OtherSqliteFilesAndSchemaVersionsAreRefusedUnchanged) {
  {
    RawDb raw(db_);
    ASSERT_EQ(raw.exec("CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT);"
                       "INSERT INTO photos (name) VALUES ('holiday')"),
              SQLITE_OK);
  }
  std::string msg = expect_refused_unchanged(kHash, kText, false);
  EXPECT_NE(msg.find("another application"), std::string::npos) << msg;

  // Stores of the schemas before the migrated one (1: before the two-phase end of a run;
  // 2: before variants and the energy split) and one of a newer fragsim: refused,
  // unchanged, saying what to do. (Schema 3 is migrated: SchemaThreeStore* below.)
  static_assert(ResultsStore::schema_version == 4);
  static_assert(ResultsStore::oldest_migrated_schema == 3);
  for (const int v : {1, 2, 5}) {
    SCOPED_TRACE("user_version " + std::to_string(v));
    fs::remove(db_);
    fill(1, 1);
    {
      RawDb raw(db_);
      ASSERT_EQ(raw.exec("PRAGMA user_version = " + std::to_string(v)), SQLITE_OK);
    }
    msg = expect_refused_unchanged(kHash, kText, false);
    EXPECT_NE(msg.find("has schema version " + std::to_string(v)), std::string::npos) << msg;
    EXPECT_NE(msg.find("reads schema version 4 (and migrates schema 3)"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("newer fragsim") != std::string::npos, v > 4) << msg;
    EXPECT_NE(msg.find("0.1.0"), std::string::npos) << msg;  // which fragsim wrote it
    EXPECT_NE(msg.find("use another study folder"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--new-study"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("two-phase end") != std::string::npos, v == 1) << msg;
    EXPECT_EQ(msg.find("schema 3 added variants") != std::string::npos, v < 3) << msg;
    // open_existing (fragsim analyze, report) refuses it the same way.
    const std::string again = store_error([&] { ResultsStore::open_existing(db_); });
    EXPECT_NE(again.find("has schema version " + std::to_string(v)), std::string::npos) << again;
  }
}

// ------------------------------------------------------------------ schema 3

/// The fragments table of a schema-3 store, exactly as schema 3 wrote it (sqlite3 .schema of a
/// store of the sizes study): five fields per fragment.
const std::string kSchema3Fragments =
    "CREATE TABLE fragments (\n"
    "  event_id INTEGER NOT NULL REFERENCES events(id) ON DELETE CASCADE,\n"
    "  rank INTEGER NOT NULL CHECK (rank >= 0),\n"
    "  body INTEGER NOT NULL,\n"
    "  mass CHECK (typeof(mass) IN ('real', 'null')),\n"
    "  polygons INTEGER NOT NULL CHECK (polygons BETWEEN 0 AND 4294967295),\n"
    "  vx CHECK (typeof(vx) IN ('real', 'null')),\n"
    "  vy CHECK (typeof(vy) IN ('real', 'null')),\n"
    "  PRIMARY KEY (event_id, rank)\n"
    ") WITHOUT ROWID;\n";

/// Turns the store at `db` into the store that schema 3 wrote for the same events: its
/// fragments table with the five fields of schema 3, the events table without the columns
/// added since (kEventFields with added_in_schema > 3: appended, so dropping them leaves the
/// schema-3 table), study.schema_version and user_version 3.
void downgrade_to_schema3(const fs::path& db) {
  RawDb raw(db);
  std::string drop_event_columns;
  for (const EventField& f : kEventFields)
    if (f.added_in_schema > 3) drop_event_columns += std::string("ALTER TABLE events DROP COLUMN ") + f.column + ";";
  ASSERT_EQ(raw.exec("BEGIN;"
                     "CREATE TEMP TABLE keep AS SELECT event_id, rank, body, mass, polygons, vx, vy FROM fragments;"
                     "DROP TABLE fragments;" +
                     kSchema3Fragments +
                     "INSERT INTO fragments SELECT * FROM keep;"
                     "DROP TABLE keep;" +
                     drop_event_columns +
                     "UPDATE study SET schema_version = 3;"
                     "PRAGMA user_version = 3;"
                     "COMMIT;"),
            SQLITE_OK)
      << sqlite3_errmsg(raw.db);
  ASSERT_EQ(raw.scalar("PRAGMA user_version"), 3);
  ASSERT_EQ(raw.scalar("SELECT count(*) FROM pragma_table_info('fragments')"), 7);
  // The events table of schema 3: the key, its 38 fields, n_fragments, stored_utc.
  ASSERT_EQ(raw.scalar("SELECT count(*) FROM pragma_table_info('events')"), 6 + 38 + 2);
}

/// What a schema-3 store holds of `e`: every field but those of schema 4 (NaN): the five
/// fragment fields and the event fields added since (kEventFields with added_in_schema > 3).
EventRecord as_stored_by_schema3(EventRecord e) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (Fragment& f : e.fragments) f.cx = f.cy = f.kinetic = f.spin = f.K_rot = nan;
  for (const EventField& f : kEventFields)
    if (f.added_in_schema > 3) std::get<Member<EventRecord, double>>(f.member)(e) = nan;
  return e;
}

const EventRecord& by_seed(const std::vector<EventRecord>& v, std::uint64_t seed) {
  const auto it = std::find_if(v.begin(), v.end(), [&](const EventRecord& e) { return e.key.seed == seed; });
  if (it == v.end()) throw std::runtime_error("no event of seed " + std::to_string(seed));
  return *it;
}

TEST_F(StoreTest, SchemaThreeStoreIsMigratedOnceAndResumes) {
  std::vector<EventRecord> old_events;
  for (std::uint64_t i = 0; i < 5; ++i)
    old_events.push_back(make_event(i, 3 + i, 10.0 + static_cast<double>(i % 2)));  // 3 + 4 + 5 + 6 + 7 fragments
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    for (const auto& e : old_events) s.put(e);
    s.put_meta("E_s", "1.5e4");
  }
  downgrade_to_schema3(db_);

  // The study's writer opens it: migrated, and said once.
  std::vector<EventRecord> new_events;
  {
    auto s = ResultsStore::open(db_, kHash, kText, false);
    EXPECT_EQ(s.file_schema(), 4);
    const std::string& n = s.notice();
    EXPECT_EQ(n.rfind("results store \"" + db_.string() + "\" had schema version 3: migrated to schema version 4 "
                      "in one transaction.", 0), 0u) << n;
    EXPECT_NE(n.find("fragments.cx, fragments.cy, fragments.kinetic, fragments.spin, fragments.K_rot are NULL"),
              std::string::npos) << n;
    EXPECT_NE(n.find("in the 5 events and 25 fragments stored before"), std::string::npos) << n;
    // It resumes: what was stored is there, and a stored event is still not stored twice.
    EXPECT_EQ(s.size(), 5u);
    for (const auto& e : old_events) EXPECT_TRUE(s.has(e.key));
    EXPECT_EQ(s.get_meta("E_s").value_or(""), "1.5e4");
    EXPECT_NE(store_error([&] { s.put(old_events[0]); }).find("already stored"), std::string::npos);
    for (std::uint64_t i = 5; i < 8; ++i) {
      new_events.push_back(make_event(i, 4, 20.0));
      s.put(new_events.back());
    }
  }
  {
    RawDb raw(db_);
    EXPECT_EQ(raw.scalar("PRAGMA user_version"), 4);
    EXPECT_EQ(raw.scalar("SELECT schema_version FROM study"), 4);
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM pragma_table_info('fragments')"), 12);
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments WHERE cx IS NULL AND cy IS NULL AND kinetic IS NULL AND "
                         "spin IS NULL AND K_rot IS NULL"), 25);  // the fragments stored before
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments WHERE cx IS NOT NULL AND cy IS NOT NULL AND kinetic IS NOT "
                         "NULL AND spin IS NOT NULL AND K_rot IS NOT NULL"), 12);  // 3 new events of 4
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments WHERE typeof(spin) NOT IN ('real', 'null')"), 0);
  }
  // Reopened: nothing left to migrate, nothing said; every field as it was stored.
  auto s = ResultsStore::open(db_, kHash, kText, false);
  EXPECT_EQ(s.notice(), "");
  const auto loaded = s.load_all();
  ASSERT_EQ(loaded.size(), 8u);
  for (const auto& e : old_events) {
    SCOPED_TRACE("old event " + std::to_string(e.key.seed));
    expect_same(by_seed(loaded, e.key.seed), as_stored_by_schema3(e));
  }
  for (const auto& e : new_events) {
    SCOPED_TRACE("new event " + std::to_string(e.key.seed));
    expect_same(by_seed(loaded, e.key.seed), e);
  }
}

TEST_F(StoreTest, SchemaThreeStoreIsReadAsItIsUntilWrittenTo) {
  fill(3, 2);
  downgrade_to_schema3(db_);
  const std::string before = read_bytes(db_);
  {
    // fragsim analyze and report: read, new fields NaN, the file unchanged.
    auto s = ResultsStore::open_existing(db_);
    EXPECT_EQ(s.file_schema(), 3);
    EXPECT_EQ(s.notice(), "");
    const auto loaded = s.load_all();
    ASSERT_EQ(loaded.size(), 3u);
    for (std::uint64_t i = 0; i < 3; ++i) expect_same(by_seed(loaded, i), as_stored_by_schema3(make_event(i, 2)));
  }
  EXPECT_EQ(read_bytes(db_), before) << "reading a schema-3 store changed it";

  // A handle that reads it as schema 3 while the study's writer migrates it and stores an event.
  auto reader = ResultsStore::open_existing(db_);
  EXPECT_EQ(reader.file_schema(), 3);
  {
    auto writer = ResultsStore::open(db_, kHash, kText, false);
    EXPECT_NE(writer.notice().find("migrated to schema version 4"), std::string::npos) << writer.notice();
    writer.put(make_event(7, 3));
  }
  const auto loaded = reader.load_all();  // reads the new columns once they are there
  EXPECT_EQ(reader.file_schema(), 4);
  ASSERT_EQ(loaded.size(), 4u);
  expect_same(by_seed(loaded, 7), make_event(7, 3));
  expect_same(by_seed(loaded, 1), as_stored_by_schema3(make_event(1, 2)));
  reader.put(make_event(8, 2));  // no second migration
  EXPECT_EQ(reader.notice(), "");
  expect_same(by_seed(reader.load_all(), 8), make_event(8, 2));

  // A put through a handle that read a schema-3 store migrates it first.
  fs::remove(db_);
  fill(1, 2);
  downgrade_to_schema3(db_);
  auto s = ResultsStore::open_existing(db_);
  s.put(make_event(5, 2));
  EXPECT_EQ(s.file_schema(), 4);
  EXPECT_NE(s.notice().find("in the 1 event and 2 fragments stored before"), std::string::npos) << s.notice();
  const auto after = s.load_all();
  expect_same(by_seed(after, 0), as_stored_by_schema3(make_event(0, 2)));
  expect_same(by_seed(after, 5), make_event(5, 2));
}

TEST_F(StoreTest, SchemaThreeStoreThatIsRefusedStaysSchemaThree) {
  fill(2, 2);
  downgrade_to_schema3(db_);
  // Every refusal comes before the migration: the file is left as it was.
  std::string msg = expect_refused_unchanged("hash-b", kText + "extra = true\n", false);
  EXPECT_NE(msg.find("holds another study"), std::string::npos) << msg;
  msg = expect_refused_unchanged(kHash, kText, true);
  EXPECT_NE(msg.find("already holds 2 events"), std::string::npos) << msg;
  RawDb raw(db_);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), 3);
}

TEST_F(StoreTest, SchemaThreeMigrationIsOneTransaction) {
  fill(2, 2);
  downgrade_to_schema3(db_);
  {
    // A column that the migration adds is there already (added by hand): the ALTER TABLE of
    // fragments.spin fails after those of cx, cy and kinetic.
    RawDb raw(db_);
    ASSERT_EQ(raw.exec("ALTER TABLE fragments ADD COLUMN spin"), SQLITE_OK);
  }
  const std::string msg = store_error([&] { ResultsStore::open(db_, kHash, kText, false); });
  EXPECT_NE(msg.find("migrating: adding the column fragments.spin failed"), std::string::npos) << msg;
  RawDb raw(db_);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), 3);
  EXPECT_EQ(raw.scalar("SELECT schema_version FROM study"), 3);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM pragma_table_info('fragments')"), 8);  // schema 3 and the hand-made one
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM pragma_table_info('fragments') WHERE name IN ('cx', 'cy', 'kinetic')"), 0);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments"), 4);
}

TEST_F(StoreTest, LockedDatabaseGivesAnErrorAndLeavesTheDataUnchanged) {
  const EventRecord first = make_event(1, 4);
  auto s = ResultsStore::open(db_, kHash, kText, false, 150ms);
  s.put(first);
  s.put_meta("E_s", "1");
  {
    RawDb other(db_);
    ASSERT_EQ(other.exec("BEGIN EXCLUSIVE"), SQLITE_OK);
    ASSERT_EQ(other.exec("INSERT INTO meta (key, value, updated_utc) VALUES ('x', 'y', 'z')"), SQLITE_OK);
    const auto t0 = std::chrono::steady_clock::now();
    std::string msg = store_error([&] { s.put(make_event(2, 4)); });
    const auto waited = std::chrono::steady_clock::now() - t0;
    EXPECT_NE(msg.find("another process"), std::string::npos) << msg;
    EXPECT_NE(msg.find("another fragsim may be writing"), std::string::npos) << msg;
    EXPECT_NE(msg.find(db_.string()), std::string::npos) << msg;
    EXPECT_GE(waited, 100ms);  // the busy timeout was honoured before giving up
    msg = store_error([&] { s.put_meta("E_s", "2"); });
    EXPECT_NE(msg.find("another process"), std::string::npos) << msg;
    // Reading is not blocked by a writer (WAL).
    EXPECT_TRUE(s.has(first.key));
    ASSERT_EQ(other.exec("ROLLBACK"), SQLITE_OK);
  }
  EXPECT_FALSE(s.has(make_event(2, 4).key));
  const auto loaded = s.load_all();
  ASSERT_EQ(loaded.size(), 1u);
  expect_same(loaded[0], first);
  EXPECT_EQ(s.get_meta("E_s").value_or(""), "1");
  s.put(make_event(2, 4));  // works again once the lock is gone
  EXPECT_EQ(s.size(), 2u);
}

TEST_F(StoreTest, LockedWhileCreatingGivesAnError) {
  RawDb other(db_);  // creates the (empty) file and holds its write lock
  ASSERT_EQ(other.exec("BEGIN EXCLUSIVE"), SQLITE_OK);
  ASSERT_EQ(other.exec("CREATE TABLE t (x)"), SQLITE_OK);
  const std::string msg = store_error([&] { ResultsStore::open(db_, kHash, kText, false, 100ms); });
  EXPECT_NE(msg.find("another process"), std::string::npos) << msg;
  ASSERT_EQ(other.exec("ROLLBACK"), SQLITE_OK);
}

// A study killed with SIGKILL at an arbitrary instant: every stored event must be
// complete, no fragment may be orphaned, and every acknowledged put must survive.
TEST_F(StoreTest, KilledWriterLeavesOnlyCompleteEvents) {
  auto n_frag = [](std::uint64_t i) { return static_cast<std::size_t>(200 + (i * 397) % 1500); };
  std::uint64_t acknowledged = 0;
  for (int round = 0; round < 6; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // Child: resume the study and write events until killed; one byte per commit.
      ::close(fds[0]);
      try {
        auto s = ResultsStore::open(db_, kHash, kText, false);
        for (std::uint64_t i = s.size();; ++i) {
          s.put(make_event(i, n_frag(i)));
          const char c = 1;
          if (::write(fds[1], &c, 1) != 1) ::_exit(3);
        }
      } catch (...) {
        ::_exit(2);
      }
    }
    ::close(fds[1]);
    const int want = 3 + 2 * round;
    int got = 0;
    char c;
    while (got < want && ::read(fds[0], &c, 1) == 1) ++got;
    ASSERT_EQ(got, want) << "the writer died early";
    // Vary the instant of the kill across the next transaction.
    std::this_thread::sleep_for(std::chrono::microseconds(300 * round));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
    while (::read(fds[0], &c, 1) == 1) ++got;  // commits acknowledged before the kill
    ::close(fds[0]);
    acknowledged += static_cast<std::uint64_t>(got);

    auto s = ResultsStore::open(db_, kHash, kText, false);
    const auto loaded = s.load_all();
    ASSERT_GE(loaded.size(), acknowledged) << "an acknowledged event was lost";
    ASSERT_LE(loaded.size(), acknowledged + 1);
    acknowledged = loaded.size();  // the one in flight may have committed unacknowledged
    for (std::size_t k = 0; k < loaded.size(); ++k) {
      ASSERT_EQ(loaded[k].key.seed, k) << "events are not the prefix the writer wrote";
      ASSERT_EQ(loaded[k].fragments.size(), n_frag(k)) << "partial event " << k;
    }
    for (const std::size_t k : {std::size_t{0}, loaded.size() - 1}) {
      SCOPED_TRACE("event " + std::to_string(k));
      expect_same(loaded[k], make_event(k, n_frag(k)));
    }
    RawDb raw(db_);
    EXPECT_EQ(raw.scalar("PRAGMA foreign_key_check"), -1);  // no rows: no orphan fragment
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM fragments WHERE event_id NOT IN (SELECT id FROM events)"), 0);
    EXPECT_EQ(raw.scalar("SELECT count(*) FROM events e WHERE n_fragments != "
                         "(SELECT count(*) FROM fragments f WHERE f.event_id = e.id)"),
              0);
  }
  EXPECT_GT(acknowledged, 20u);
}

}  // namespace
}  // namespace fragsim
