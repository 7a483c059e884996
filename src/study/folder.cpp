// A study in its folder (fragsim/study/study.hpp): the writer's lock, the resource check, the
// store opened or resumed, the events, the analysis and the report.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

#include "fragsim/config/config.hpp"
#include "fragsim/report/report.hpp"
#include "fragsim/study/study.hpp"
#include "fragsim/base/version.hpp"
#include "study/analyze.hpp"
#include "study/parallel.hpp"
#include "study/plan.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;

/// One writer per study folder: an exclusive lock on DIR/results.db.lock, held while the
/// study runs (the kernel drops it when the process ends, even on SIGKILL, so a killed
/// study resumes at once). A second study on the same folder is refused; readers (analyze,
/// report) are not affected.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const fs::path lock = dir / "results.db.lock";
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw ConfigError("cannot create " + lock.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {0};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      throw ConfigError("another fragsim study is running in " + dir.string() +
                        (n > 0 ? " (process " + std::string(pid, static_cast<std::size_t>(n)) + ")" : std::string()) +
                        " and writes its results.db. Wait for it to finish (it resumes the same study), stop it, "
                        "or give this study another --out folder.");
    }
    const std::string me = std::to_string(static_cast<long>(::getpid()));
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
      // The pid is only for the message of a second study; the lock is what matters.
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// Refuses a study whose largest events would not fit the machine (the study writes no
/// per-event files, so only memory and time are checked).
void check_study_resources(const StudyDef& def, ResourceLimits limits) {
  limits.out.clear();
  for (std::size_t v = 0; v < def.variants.size(); ++v) {
    RunConfig c = def.variant_config(static_cast<int>(v));
    c.collision.R_A = *std::max_element(def.radii.begin(), def.radii.end());
    c.collision.R_B = 0.0;
    char what[96];
    std::snprintf(what, sizeof what, "an event of the study at R = %g cm", c.collision.R_A);
    check_resources(c, limits, what);
  }
}

/// --new-study on a folder with results: keeps them beside the new store, renamed with
/// the time, never deleted.
void set_aside_previous_results(const fs::path& dir, const fs::path& db, const StudyRequest& rq) {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  const fs::path kept = dir / ("results-" + std::string(stamp) + ".db");
  fs::rename(db, kept);
  for (const char* ext : {"-wal", "-shm"}) {
    if (fs::exists(db.string() + ext)) fs::rename(db.string() + ext, kept.string() + ext);
  }
  if (fs::exists(dir / "pictures")) fs::rename(dir / "pictures", dir / ("pictures-" + std::string(stamp)));
  if (rq.on_note) rq.on_note("--new-study: the previous results are kept as " + kept.string());
}

void note_study_header(const StudyDef& def, ResultsStore& store, const StudyRequest& rq) {
  if (!rq.on_note) return;
  char b[512];
  std::snprintf(b, sizeof b, "fragsim %s: study '%s', %zu variant%s x %zu radii x %zu %s x %s%d events = %zu events%s; store %s holds %zu",
                std::string(code_version()).c_str(), def.name.c_str(), def.variants.size(),
                def.variants.size() == 1 ? "" : "s", def.radii.size(), def.n_values(),
                def.in_v0() ? "speeds" : "eta values", def.n_events_at.empty() ? "" : "up to ", def.n_events,
                def.n_grid_events(), def.refine ? " before the refinement" : "", store.path().string().c_str(),
                store.size());
  rq.on_note(b);
  if (mpi_size() > 1) {
    std::snprintf(b, sizeof b, "MPI: %d ranks, rank 0 writes the store and %d compute", mpi_size(), mpi_size() - 1);
    rq.on_note(b);
  } else if (!mpi_built()) {
    rq.on_note("(built without MPI: this study uses the threads of this machine only)");
  }
}

/// What [study.refine] added, and what waits for missing events.
void note_refinement(const StudyDef& def, const StudyOutcome& o, const StudyRequest& rq) {
  if (!rq.on_note || !def.refine) return;
  std::size_t points = 0, events = 0;
  for (const RefineRound& r : o.refinements) {
    points += r.points.size();
    for (const RefinePoint& p : r.points) events += static_cast<std::size_t>(p.n_events);
  }
  char b[320];
  std::snprintf(b, sizeof b, "refinement: %zu round%s planned, %zu eta points added (%zu events)", o.refinements.size(),
                o.refinements.size() == 1 ? "" : "s", points, events);
  rq.on_note(b);
  if (o.refine_deferred > 0) {
    std::snprintf(b, sizeof b,
                  "refinement: %zu round%s not planned yet, because events they start from failed; run the study "
                  "again to retry them and refine",
                  o.refine_deferred, o.refine_deferred == 1 ? "" : "s");
    rq.on_note(b);
  }
}

/// What rank 0 (the writer) spent on the results: the dispatch overhead and the store's rate
/// that docs/CLUSTER.md's simulation of a cluster starts from.
void note_rank0(const RankZeroStats& r, const StudyRequest& rq) {
  if (!rq.on_note || r.results == 0) return;
  char b[512];
  std::snprintf(b, sizeof b,
                "rank 0: %zu results in %.1f s of stages, %.3f s handling them (%.3g ms each: decoding %.3g, storing %.3g); "
                "store: %zu events and %zu fragments in %zu transactions, %.0f events/s and %.0f fragments/s of its time",
                r.results, r.stage_wall, r.consume_seconds, 1e3 * r.consume_seconds / static_cast<double>(r.results),
                r.events ? 1e3 * r.decode_seconds / static_cast<double>(r.events) : 0.0,
                r.events ? 1e3 * r.store_seconds / static_cast<double>(r.events) : 0.0, r.events, r.fragments,
                r.transactions, r.store_seconds > 0 ? static_cast<double>(r.events) / r.store_seconds : 0.0,
                r.store_seconds > 0 ? static_cast<double>(r.fragments) / r.store_seconds : 0.0);
  rq.on_note(b);
}

/// The study of a request: its file or its preset, exactly one of the two.
StudyDef study_of(const StudyRequest& rq) {
  if (rq.study_file.empty() == rq.preset.empty()) {
    std::string names;
    for (const std::string& n : study_preset_names()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError("give either a study file (fragsim study STUDY.toml) or --preset NAME (" + names + ")");
  }
  StudyDef def = rq.preset.empty() ? load_study(rq.study_file) : study_preset(rq.preset);
  check_study_resources(def, rq.limits);
  return def;
}

}  // namespace

StudyResult run_study_folder(const StudyRequest& rq) {
  const StudyDef def = study_of(rq);
  StudyResult res;
  res.dir = rq.out_dir.empty() ? fs::path("studies") / def.name : rq.out_dir;
  std::error_code ec;
  fs::create_directories(res.dir, ec);
  if (ec) throw ConfigError("--out " + res.dir.string() + " cannot be created: " + ec.message());
  res.db = res.dir / "results.db";
  res.report_dir = res.dir / "report";
  const FolderLock lock(res.dir);
  if (rq.new_study && fs::exists(res.db)) set_aside_previous_results(res.dir, res.db, rq);
  ResultsStore store = ResultsStore::open(res.db, study_hash(def), study_to_toml(def), rq.new_study);
  if (rq.on_note && !store.notice().empty()) rq.on_note(store.notice());  // the migration of an older store
  note_study_header(def, store, rq);
  StudyOptions opt;
  opt.jobs = rq.jobs;
  opt.pictures_dir = res.dir / "pictures";
  opt.on_progress = rq.on_progress;
  const StudyOutcome o = run_study(def, store, opt);
  note_refinement(def, o, rq);
  note_rank0(o.rank0, rq);
  res.E_s_calibration = o.E_s_calibration;
  res.events_run = o.events_run;
  res.events_skipped = o.events_skipped;
  res.events_failed = o.events_failed;
  res.first_failure = o.first_failure;
  res.analysis = analyze_study(store, res.report_dir);
  if (rq.report) write_report(res.report_dir, opt.pictures_dir);
  return res;
}

StudyPlan plan_study(const StudyRequest& rq, int ranks) {
  if (ranks < 1)
    throw ConfigError("--plan " + std::to_string(ranks) + ": the number of ranks must be at least 1 (1 plans the "
                      "threads of this machine; N > 1 plans an MPI job of N ranks, rank 0 writing the store)");
  const StudyDef def = study_of(rq);
  const fs::path dir = rq.out_dir.empty() ? fs::path("studies") / def.name : rq.out_dir;
  const fs::path db = dir / "results.db";
  std::error_code ec;
  std::string note;
  if (fs::exists(db, ec) && fs::file_size(db, ec) > 0) {
    ResultsStore store = ResultsStore::open_existing(db);
    if (store.info().config_hash == study_hash(def)) {
      StudyPlan p = plan_of(def, store, ranks, rq.jobs);
      p.note = "(from the store " + db.string() + ", read only)";
      return p;
    }
    note = "(the store " + db.string() + " holds another study, which this study would refuse: planned as a new store)";
  }
  // No store of this study: plan from an empty one in a temporary folder, removed at once.
  const fs::path tmp = fs::temp_directory_path() / ("fragsim-plan-" + std::to_string(static_cast<long>(::getpid())));
  fs::create_directories(tmp);
  StudyPlan p;
  try {
    ResultsStore empty = ResultsStore::open(tmp / "plan.db", study_hash(def), study_to_toml(def), true);
    p = plan_of(def, empty, ranks, rq.jobs);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(tmp, ec);
  p.note = note;
  return p;
}

void serve_study(const StudyRequest& rq) {
  const StudyDef def = study_of(rq);
  mpi_serve([&def](const std::string& task) { return execute_study_task(def, task); });
}

StudyAnalysis analyze_study_store(const fs::path& db, const fs::path& report_dir, double bins_per_decade) {
  ResultsStore store = ResultsStore::open_existing(db);
  analysis::AnalysisParams params;
  params.bins_per_decade = bins_per_decade;
  return analyze_study(store, report_dir, params);
}

}  // namespace fragsim
