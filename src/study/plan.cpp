// The plan of a study (fragsim study --plan N): the pending tasks of every stage costed by
// the model (study/cost.hpp) and scheduled as parallel.cpp would hand them out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "study/cost.hpp"
#include "study/plan.hpp"
#include "study/runner.hpp"

namespace fragsim {

StudyPlan plan_of(const StudyDef& def, ResultsStore& store, int ranks, int jobs) {
  StudyPlan p;
  p.study = def.name;
  p.ranks = std::max(1, ranks);
  p.threads = std::max(1, def.base.run.threads);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  p.workers = p.ranks > 1 ? p.ranks - 1 : (jobs > 0 ? jobs : std::max(1, cores / p.threads));
  const std::vector<StoredTiming> stored = store.timings();
  const CostModel model = calibrate_cost_model(def, stored);
  p.events_stored = stored.size();
  p.calibrated_on = model.calibrated_on;
  p.seconds_per_polygon_step = model.seconds_per_polygon_step;
  p.steps_scale = model.steps_scale;
  p.crossings_0 = model.crossings_0;
  p.crossings_per_eta = model.crossings_per_eta;
  p.fragments_per_polygon = model.fragments_per_polygon;
  double stored_fragments = 0.0;
  for (const StoredTiming& t : stored) {
    stored_fragments += static_cast<double>(t.n_fragments);
    if (t.wall > 0.0) {
      const int th = std::max(1, def.variant_config(t.key.variant).run.threads);
      p.cpu_seconds_stored += t.wall * th;
    }
  }
  double events = static_cast<double>(stored.size()), fragments = stored_fragments, busy_slots = 0.0;
  p.memory_per_rank = 0.0;
  for (const PendingStage& st : pending_stages(def, store)) {
    StudyPlan::Stage s;
    s.name = st.name;
    s.tasks = st.tasks.size();
    s.estimated = st.estimated;
    std::vector<std::string> tasks = st.tasks;
    order_longest_first(def, model, tasks);
    std::vector<double> durations, dispatch;
    for (const std::string& t : tasks) {
      const TaskCost c = task_cost(def, model, t);
      s.cpu_seconds += c.cpu_seconds;
      durations.push_back(c.cpu_seconds / thread_speedup(model, p.threads));
      dispatch.push_back(dispatch_cost(model, c));
      p.memory_per_rank = std::max(p.memory_per_rank, c.memory);
      if (c.event) {
        events += 1.0;
        fragments += c.fragments;
      }
    }
    double busy = 0.0;
    s.wall_seconds = simulate_schedule(durations, dispatch, p.workers, &busy);
    p.rank0_busy_seconds += busy;
    for (double d : durations) busy_slots += d;
    p.cpu_seconds += s.cpu_seconds;
    p.wall_seconds += s.wall_seconds;
    p.stages.push_back(std::move(s));
  }
  // The cores held for the wall time: every rank's threads under MPI (rank 0's too), the workers'
  // on this machine.
  const int held = p.ranks > 1 ? p.ranks * p.threads : p.workers * p.threads;
  p.allocation_core_hours = static_cast<double>(held) * p.wall_seconds / 3600.0;
  p.efficiency = p.wall_seconds > 0.0 ? busy_slots / (static_cast<double>(p.workers) * p.wall_seconds) : 0.0;
  p.memory_rank0 = model.rank0_bytes_base + model.rank0_bytes_per_event * events + model.rank0_bytes_per_fragment * fragments;
  if (p.ranks == 1) p.memory_rank0 = std::max(p.memory_rank0, static_cast<double>(p.workers) * p.memory_per_rank);
  p.store_bytes = model.store_bytes_base + model.store_bytes_per_event * events + model.store_bytes_per_fragment * fragments;
  return p;
}

namespace {

std::string duration(double s) {
  char b[64];
  if (s < 1.0) std::snprintf(b, sizeof b, "%.0f ms", 1e3 * s);
  else if (s < 120.0) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200.0) std::snprintf(b, sizeof b, "%.1f min", s / 60.0);
  else if (s < 172800.0) std::snprintf(b, sizeof b, "%.2f h", s / 3600.0);
  else std::snprintf(b, sizeof b, "%.2f days", s / 86400.0);
  return b;
}

std::string size(double b) {
  char buf[64];
  if (b >= 1e9) std::snprintf(buf, sizeof buf, "%.2f GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  return buf;
}

}  // namespace

std::string plan_text(const StudyPlan& p) {
  std::string out;
  char b[512];
  if (p.ranks > 1) {
    std::snprintf(b, sizeof b, "plan of study '%s' on %d MPI ranks: %d compute, one event at a time each on %d thread%s; rank 0 writes the store\n",
                  p.study.c_str(), p.ranks, p.workers, p.threads, p.threads == 1 ? "" : "s");
  } else {
    std::snprintf(b, sizeof b, "plan of study '%s' on this machine: %d event%s at a time, %d thread%s each\n", p.study.c_str(),
                  p.workers, p.workers == 1 ? "" : "s", p.threads, p.threads == 1 ? "" : "s");
  }
  out += b;
  std::snprintf(b, sizeof b, "cost model: %.3g s per polygon-step on one core, %s\n", p.seconds_per_polygon_step,
                p.calibrated_on > 0 ? ("refined from the " + std::to_string(p.calibrated_on) + " events in the store").c_str()
                                    : "the built-in calibration (no events in the store)");
  out += b;
  std::snprintf(b, sizeof b, "            %.3g x the estimate's steps per wave crossing, %.3g + %.3g eta crossings, %.3g eta^1.6 fragments per polygon\n",
                p.steps_scale, p.crossings_0, p.crossings_per_eta, p.fragments_per_polygon);
  out += b;
  if (p.events_stored > 0) {
    std::snprintf(b, sizeof b, "store: %zu events stored, measured %.3g CPU hours\n", p.events_stored,
                  p.cpu_seconds_stored / 3600.0);
    out += b;
  }
  out += "  stage          tasks left   CPU hours   wall\n";
  for (const StudyPlan::Stage& s : p.stages) {
    std::snprintf(b, sizeof b, "  %-13s %11zu %11.3g   %s%s\n", s.name.c_str(), s.tasks, s.cpu_seconds / 3600.0,
                  duration(s.wall_seconds).c_str(), s.estimated ? "   (points not planned yet: estimated)" : "");
    out += b;
  }
  std::snprintf(b, sizeof b, "CPU time left: %.3g CPU hours (one core per thread)\n", p.cpu_seconds / 3600.0);
  out += b;
  std::snprintf(b, sizeof b, "wall time on %d rank%s: %s, efficiency %.0f %% (allocation %.3g core-hours); rank 0 busy %s\n",
                p.ranks, p.ranks == 1 ? "" : "s", duration(p.wall_seconds).c_str(), 100.0 * p.efficiency,
                p.allocation_core_hours, duration(p.rank0_busy_seconds).c_str());
  out += b;
  std::snprintf(b, sizeof b, "memory: %s per compute rank (its largest event), %s on rank 0 (the analysis holds every event)\n",
                size(p.memory_per_rank).c_str(), size(p.memory_rank0).c_str());
  out += b;
  std::snprintf(b, sizeof b, "store: %s at the end\n", size(p.store_bytes).c_str());
  out += b;
  if (!p.note.empty()) out += p.note + "\n";
  return out;
}

}  // namespace fragsim
