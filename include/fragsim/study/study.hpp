#pragma once
// A study of the transition from damage to fragmentation (docs/STUDY.md), run in a study
// folder: DIR/results.db (the SQLite store, one transaction per event or per batch of events), DIR/pictures/ and
// DIR/report/ (the analysis data, the figures and index.html). A study is resumable: the
// same request on the same folder runs only what the store does not hold yet.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/analysis/study_analysis.hpp"
#include "fragsim/output/resources.hpp"

namespace fragsim {

/// A results store that cannot be used as asked (another study, corrupt, locked, not
/// SQLite, another schema, a full disk). The file is left unchanged; what() says what to do.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Progress of one stage of a study, for a progress line.
struct StudyProgress {
  std::string stage;          ///< "calibration", "threshold", "events", "pictures"
  std::size_t done = 0, total = 0, failed = 0, skipped = 0;
  double wall = 0.0;          ///< time in this stage (unit: s)
  double per_minute = 0.0;    ///< tasks finished per minute in this stage (unit: 1/min)
  double eta_seconds = 0.0;   ///< estimated time left in this stage (unit: s)
};

/// What to run and where.
struct StudyRequest {
  std::filesystem::path study_file;  ///< a study file (TOML), or
  std::string preset;                ///< the name of a built-in study (study_preset_names()): exactly one of the two
  std::filesystem::path out_dir;     ///< the study folder; empty: studies/<the study's name>
  int jobs = 0;                      ///< events run at once on this machine; 0: every core
  bool new_study = false;            ///< start a new store; an existing results.db is kept, renamed results-<time>.db
  ResourceLimits limits;             ///< refuse a study whose largest event would not fit (out is ignored)
  bool report = true;                ///< draw the report (gnuplot) after the analysis
  std::function<void(const StudyProgress&)> on_progress;  ///< called from the calling thread
  std::function<void(const std::string&)> on_note;        ///< one line each: the study, the store, MPI
};

/// What a study request did.
struct StudyResult {
  std::filesystem::path dir, db;     ///< the study folder and its results.db
  std::filesystem::path report_dir;  ///< DIR/report: data/analysis.json, the figures, index.html
  double E_s_calibration = 0.0;      ///< the energy per broken beam that fixes the eta axis (unit: erg)
  std::size_t events_run = 0, events_skipped = 0, events_failed = 0;  ///< skipped: already stored
  std::string first_failure;         ///< the message of the first failed event, if any
  StudyAnalysis analysis;            ///< the analysis: data/analysis.json is analysis_json(analysis)
};

/// Runs (or resumes) the study of `request` in its folder, then analyses the store and,
/// with request.report, draws the report. One writer per folder: a second request on a
/// folder whose study is running is refused. Bad input: ConfigError; an unusable store:
/// StoreError; a failed event is counted in events_failed, not thrown.
StudyResult run_study_folder(const StudyRequest& request);

/// What a study will cost (`fragsim study --plan N`, docs/CLUSTER.md), from the cost model
/// calibrated on measured events and refined from the events its store already holds.
/// Nothing runs and nothing is written.
struct StudyPlan {
  struct Stage {
    std::string name;            ///< "calibration", "threshold", "events", "refine 1", ...
    std::size_t tasks = 0;       ///< left to run (unit: -)
    bool estimated = false;      ///< a refinement round not planned yet: its points are guessed
    double cpu_seconds = 0.0;    ///< one core per thread (unit: s)
    double wall_seconds = 0.0;   ///< makespan on the plan's ranks (unit: s)
  };
  std::string study;             ///< its name
  int ranks = 1;                 ///< MPI ranks; 1: the threads of one machine (unit: -)
  int workers = 1;               ///< events at once: ranks - 1 (rank 0 writes the store), or jobs (unit: -)
  int threads = 1;               ///< per event, run.threads (unit: -)
  std::size_t events_stored = 0; ///< in the store now (unit: -)
  std::size_t calibrated_on = 0; ///< stored events the cost model was refined with (unit: -)
  double seconds_per_polygon_step = 0.0;  ///< the model's, one core (unit: s)
  double steps_scale = 0.0;      ///< the model's measured steps per crossing / the estimate's (unit: -)
  double crossings_0 = 0.0, crossings_per_eta = 0.0;  ///< the model's crossings = c0 + c1 eta (unit: -)
  double fragments_per_polygon = 0.0;  ///< the model's, at eta = 1 (unit: -)
  std::vector<Stage> stages;
  double cpu_seconds = 0.0;          ///< left to run, one core per thread (unit: s)
  double cpu_seconds_stored = 0.0;   ///< measured: the stored events' wall times x their threads (unit: s)
  double wall_seconds = 0.0;         ///< on `ranks` ranks, the stages one after the other (unit: s)
  double allocation_core_hours = 0.0;  ///< the cores held x wall: ranks x threads under MPI, workers x threads on one machine (unit: h)
  double efficiency = 0.0;           ///< cpu_seconds / (workers x threads x wall) (unit: -)
  double rank0_busy_seconds = 0.0;   ///< rank 0's time on results (unit: s)
  double memory_per_rank = 0.0;      ///< a compute rank: its largest event (unit: bytes)
  double memory_rank0 = 0.0;         ///< rank 0: every event and fragment in the analysis (unit: bytes)
  double store_bytes = 0.0;          ///< the store at the end (unit: bytes)
  std::string note;                  ///< what the plan rests on, when it is not the obvious
};

/// The plan of `request` on `ranks` ranks (>= 1; 1 means request.jobs threads of this machine).
/// Reads the study folder's store when there is one (never writes it). Bad input: ConfigError.
StudyPlan plan_study(const StudyRequest& request, int ranks);
/// The plan as the lines `fragsim study --plan` prints.
std::string plan_text(const StudyPlan& plan);

/// The names of the built-in studies ("quick", "sizes", "critical", "paper", "sensitivity", "offcentre", "unequal").
std::vector<std::string> study_preset_names();

/// Analyses the store at `db` into `report_dir`/data (analysis.json and the CSV of every
/// figure) and returns the analysis (analysis.json is analysis_json of it). `bins_per_decade`: bins per decade of mass of F(m) (unit: -).
StudyAnalysis analyze_study_store(const std::filesystem::path& db, const std::filesystem::path& report_dir,
                                   double bins_per_decade = 5.0);

/// MPI (docs/ARCHITECTURE.md, "Studies"): a study started under mpirun runs its events on
/// every rank but 0, which writes the store. Every process calls mpi_init first and
/// mpi_finish last; the ranks > 0 call serve_study instead of run_study_folder.
bool mpi_built();                      ///< fragsim was built with MPI
int mpi_init(int* argc, char*** argv);  ///< returns this process's rank (0 without MPI)
int mpi_size();                        ///< the number of ranks (1 without MPI)
void mpi_finish();
/// A rank > 0: runs the events that rank 0 hands out, until it says the study is done.
void serve_study(const StudyRequest& request);

}  // namespace fragsim
