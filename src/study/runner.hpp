#pragma once
// Runs a study: E_s calibration, damage-threshold search, the grid of events, the
// final-state pictures. Events run in parallel (run.threads each, results identical
// whatever the number of threads), longest first by the cost model (study/cost.hpp); one
// thread writes the store as results arrive: each event in its own transaction when no
// other result waits, else up to 32 in one, so a killed study loses only the events in
// flight and at most one such batch.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fragsim/run/run.hpp"
#include "fragsim/study/study.hpp"
#include "study/event.hpp"
#include "study/refine.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fragsim {

struct StudyOptions {
  int jobs = 0;                                   ///< worker threads; 0 means every core
  std::filesystem::path pictures_dir;             ///< where the final-state pictures go; empty: none
  std::function<void(const StudyProgress&)> on_progress;
};

/// What rank 0 (or the thread that writes the store) spent on the results (docs/CLUSTER.md).
struct RankZeroStats {
  std::size_t results = 0;       ///< results received, events or not (unit: -)
  std::size_t events = 0, fragments = 0, transactions = 0;  ///< stored (unit: -)
  double consume_seconds = 0.0;  ///< handling the results: decoding, storing, counting (unit: s)
  double decode_seconds = 0.0;   ///< of which decoding the events' JSON (unit: s)
  double store_seconds = 0.0;    ///< of which the store's transactions (unit: s)
  double stage_wall = 0.0;       ///< wall time of the stages that ran tasks (unit: s)
};

struct StudyOutcome {
  double E_s_calibration = 0.0;  ///< of the base configuration, variant 0 (unit: erg)
  std::vector<double> E_s_variants;  ///< per variant (unit: erg)
  std::size_t events_run = 0, events_skipped = 0, events_failed = 0;
  std::string first_failure;     ///< message of the first failed event
  /// [study.refine]: every round planned so far (this run or stored), by variant, R, round.
  std::vector<RefineRound> refinements;
  /// Rounds of a (variant, R) not planned because events they start from are missing (failed).
  std::size_t refine_deferred = 0;
  RankZeroStats rank0;
};

/// Runs what the store does not hold yet: calibration, thresholds, the grid, then each
/// round of [study.refine] (planned from the stored events, stored before its events run).
StudyOutcome run_study(const StudyDef& def, ResultsStore& store, const StudyOptions& opt);

/// The tasks of one stage that the store does not hold yet (for the plan, docs/CLUSTER.md).
struct PendingStage {
  std::string name;                ///< "calibration", "threshold", "events", "refine 1", ...
  std::vector<std::string> tasks;  ///< as run_study would hand them out
  bool estimated = false;          ///< a refinement round not planned yet: its points are a guess
};
/// Every stage's pending tasks, from what `store` holds; runs nothing and writes nothing.
std::vector<PendingStage> pending_stages(const StudyDef& def, ResultsStore& store);

/// One event of the study: the collision of two discs of radius R with the given seed, in
/// the configuration of key.variant, at speed v0 (when > 0) or at eta with
/// v0 = eta sqrt(2 N_c E_s / M) from its own N_c, M (speed_for).
EventRecord run_event(const StudyDef& def, const EventKey& key, double eta, double v0, double E_s);

/// v0 = eta sqrt(2 N_c E_s / M): the speed of each disc at control value eta (STUDY.md
/// section 1), from the event's own beam count N_c and total mass M (unit: cm/s).
double speed_for(double eta, std::uint32_t N_c, double M, double E_s);
/// Its inverse: the eta of an event that ran at v0 (eta = v0 / sqrt(2 N_c E_s / M)).
double eta_for(double v0, std::uint32_t N_c, double M, double E_s);

/// The per-event quantities of a run: the record that the store keeps.
EventRecord record_of(const EventKey& key, double eta, const RunResult& r, const RunConfig& cfg);

/// An event as the JSON text that carries it between threads and MPI ranks, and back:
/// event_from_json(event_to_json(e)) equals e field by field (finite doubles bit for bit).
std::string event_to_json(const EventRecord& e);
EventRecord event_from_json(const std::string& text);

/// Computes one task of a study (JSON text; an event, a threshold search, a picture) into
/// its result (JSON text). Every MPI rank runs tasks through this function.
std::string execute_study_task(const StudyDef& def, const std::string& task);

/// Key of the stored damage threshold of one (variant, R, seed) in the store's meta table.
std::string threshold_meta_key(double R, std::uint64_t seed, int variant = 0);
/// Key of the calibrated E_s of a variant in the store's meta table.
std::string calibration_meta_key(int variant = 0);

/// The study's control value of every grid index (eta, or v0 for a study given in v0).
double grid_value(const StudyDef& def, int index);

}  // namespace fragsim
