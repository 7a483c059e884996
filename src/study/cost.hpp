#pragma once
// The cost model of a study's tasks (docs/CLUSTER.md): what each event, threshold search
// and picture costs in CPU seconds, how many fragments it stores and how much memory it
// needs, from the event's polygons (estimate_resources), its steps per wave crossing and
// the wave crossings its end rule gives it at its eta; calibrated on measured events, and
// refined from the events already in a store. It orders the tasks (longest first, so that
// the slowest events do not start last), gives the progress line its ETA, and makes the
// plan of `fragsim study --plan N`.
#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "study/store.hpp"
#include "study/study.hpp"

namespace fragsim {

/// The coefficients, each measured on this code (docs/CLUSTER.md, "The cost model").
struct CostModel {
  /// One core's time per polygon per step (unit: s). Measured: BENCHMARKS.md (R = 20, one thread:
  /// 1.87 M polygon-steps/s, 5.3e-7), the quick study's CPU time (at most 4.3e-7: 143 s for its
  /// 3.3e8 polygon-steps) and the critical study's calibration events (4.9e-7).
  double seconds_per_polygon_step = 5.0e-7;
  /// Measured steps per wave crossing over estimate_resources' wave_time / dt (unit: -).
  double steps_scale = 1.0;
  /// Wave crossings of an event to the end of its run, crossings_0 + crossings_per_eta * eta
  /// (unit: -), capped at the run's cap. Measured: the 328 grid events of the sizes study.
  double crossings_0 = 7.4;
  double crossings_per_eta = 7.7;
  /// The eta whose crossings an event given by v0 (not eta) is costed at (unit: -).
  double eta_of_v0_events = 0.7;
  /// Fragments per polygon, fragments_per_polygon * eta^fragments_exponent (at least 2 per
  /// event; unit: -). Measured: the sizes study (0.037 at eta 0.5, 0.13 at 1, 0.23 at 1.5).
  double fragments_per_polygon = 0.13;
  double fragments_exponent = 1.6;
  /// Amdahl's serial fraction of an event on run.threads threads: the speedup of T threads is
  /// T / (1 + f (T - 1)) (unit: -). BENCHMARKS.md: 1.61x on two threads at R = 50, f = 0.24.
  double thread_serial_fraction = 0.24;
  /// Trials of one damage-threshold bisection (unit: -): brackets by factors of two, then
  /// halvings to study.threshold_tol; each trial that breaks stops at its first break.
  double threshold_bracket_trials = 4.0;
  /// Rank 0's time per result: decode its JSON and store it (unit: s). Measured under mpirun.
  double dispatch_seconds = 1.0e-3;
  /// Of which per fragment (unit: s).
  double dispatch_seconds_per_fragment = 2.0e-6;
  /// The store's size (unit: bytes): per event row, per fragment row, and the empty file.
  /// Measured: the quick store (173 events, 6181 fragments: 684 032 bytes) and one of 301
  /// tiny events (969 fragments: 245 760 bytes).
  double store_bytes_per_event = 410.0;
  double store_bytes_per_fragment = 94.0;
  double store_bytes_base = 30.0e3;
  /// Rank 0's memory for the analysis, which holds every event and fragment (unit: bytes).
  double rank0_bytes_base = 64.0e6;
  double rank0_bytes_per_event = 2.0e3;
  double rank0_bytes_per_fragment = 200.0;

  /// Measured mean crossings per (variant, R, eta_index) and per (variant, eta_index).
  std::map<std::tuple<int, double, int>, double> crossings_at;
  std::map<std::pair<int, int>, double> crossings_at_index;
  std::size_t calibrated_on = 0;  ///< stored events the model was refined with (unit: -)
};

/// What one task costs.
struct TaskCost {
  double polygons = 0.0;     ///< (unit: -)
  double steps = 0.0;        ///< (unit: -)
  double cpu_seconds = 0.0;  ///< on one core (unit: s)
  double fragments = 0.0;    ///< stored with it (unit: -)
  double memory = 0.0;       ///< peak of its process (unit: bytes)
  bool event = false;        ///< an event (stored), not a threshold search or a picture
};

/// The speedup of an event on `threads` threads (unit: -).
double thread_speedup(const CostModel& m, int threads);

/// `prior` refined from the stored events of `def`: the time per polygon-step (weighted by
/// cost, so the big events rule), the steps per crossing, the crossings of each grid point
/// and their line in eta, the fragments per polygon. A store without events leaves the prior.
CostModel calibrate_cost_model(const StudyDef& def, const std::vector<StoredTiming>& stored,
                               const CostModel& prior = CostModel{});

/// The cost of one event of `def`.
TaskCost event_cost(const StudyDef& def, const CostModel& m, int variant, double R, int eta_index, double eta);
/// The cost of one task of the runner (JSON text: an event, a threshold search, a picture).
TaskCost task_cost(const StudyDef& def, const CostModel& m, const std::string& task);

/// The time rank 0 takes to hand out a task, receive its result and store it (unit: s).
double dispatch_cost(const CostModel& m, const TaskCost& c);

/// The makespan of `durations` (unit: s) handed out in this order to `workers` workers, one
/// at a time each, by a rank 0 that spends `dispatch[i]` (unit: s) on each result before it
/// takes the next: the scheduler of parallel.cpp. `rank0_busy` receives rank 0's busy time.
double simulate_schedule(const std::vector<double>& durations, const std::vector<double>& dispatch, int workers,
                         double* rank0_busy = nullptr);

/// Sorts `tasks` longest first by the model (a stable sort: equal costs keep their order).
void order_longest_first(const StudyDef& def, const CostModel& m, std::vector<std::string>& tasks);

}  // namespace fragsim
