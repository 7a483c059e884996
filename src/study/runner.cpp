#include "study/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <type_traits>
#include <variant>

#include <nlohmann/json.hpp>

#include "fragsim/output/outputs.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/base/version.hpp"
#include "fragsim/io/picture.hpp"
#include "fragsim/base/snapshot.hpp"
#include "study/cost.hpp"
#include "study/event_fields.hpp"
#include "study/parallel.hpp"

namespace fragsim {

namespace {

using Clock = std::chrono::steady_clock;

RunConfig event_config(const StudyDef& def, int variant, double R, std::uint64_t seed) {
  RunConfig c = def.variant_config(variant);
  c.collision.R_A = R;
  c.collision.R_B = 0.0;
  c.collision.seed = seed;
  // One thread per event unless the study sets run.threads (the events fill the cores).
  if (c.run.threads == 0) c.run.threads = 1;
  return c;
}

double speed_for(const Simulation& col, double eta, double E_s) {
  return fragsim::speed_for(eta, col.N_c(), col.effective_mass(), E_s);
}

}  // namespace

double speed_for(double eta, std::uint32_t N_c, double M, double E_s) {
  return eta * std::sqrt(2.0 * static_cast<double>(N_c) * E_s / M);
}

double eta_for(double v0, std::uint32_t N_c, double M, double E_s) {
  return v0 / std::sqrt(2.0 * static_cast<double>(N_c) * E_s / M);
}

EventRecord record_of(const EventKey& key, double eta, const RunResult& r, const RunConfig& cfg) {
  EventRecord e = event_record(cfg, r);
  e.key = key;
  e.eta_nominal = eta;
  return e;
}

std::string threshold_meta_key(double R, std::uint64_t seed, int variant) {
  std::ostringstream s;
  s.precision(17);
  s << "threshold:";
  if (variant != 0) s << "variant=" << variant << ":";
  s << "R=" << R << ":seed=" << seed;
  return s.str();
}

std::string calibration_meta_key(int variant) {
  return variant == 0 ? std::string("E_s_calibration") : "E_s_calibration:variant=" + std::to_string(variant);
}

double grid_value(const StudyDef& def, int index) {
  return def.in_v0() ? def.v0.at(static_cast<std::size_t>(index)) : def.eta.at(static_cast<std::size_t>(index));
}

EventRecord run_event(const StudyDef& def, const EventKey& key, double eta, double v0, double E_s) {
  Simulation col(event_config(def, key.variant, key.R, key.seed));
  col.set_speed(v0 > 0.0 ? v0 : speed_for(col, eta, E_s));
  const RunResult r = col.run();
  return record_of(key, v0 > 0.0 ? 0.0 : eta, r, col.config());
}

namespace {

/// Smallest E_0 at which a beam breaks, for one (R, seed): bisection on v0.
struct Threshold {
  double v0 = 0.0, E_0 = 0.0;
  std::uint32_t N_c = 0;
  double M = 0.0;
};

Threshold damage_threshold(const StudyDef& def, int variant, double R, std::uint64_t seed, double E_s) {
  auto breaks_at = [&](double v0, double* E_0) {
    Simulation col(event_config(def, variant, R, seed));
    col.set_speed(v0);
    *E_0 = col.E_0();
    RunHooks h;
    h.stop_at_first_break = true;
    const RunResult r = col.run(h);
    return r.broken_A + r.broken_B > 0;
  };
  Simulation probe(event_config(def, variant, R, seed));
  // Start from eta = 0.1 of the calibrated material and bracket by factors of two.
  double v = speed_for(probe, 0.1, E_s), lo = 0.0, hi = 0.0, E = 0.0, E_hi = 0.0;
  for (int k = 0; k < 40 && (lo == 0.0 || hi == 0.0); ++k) {
    if (breaks_at(v, &E)) {
      hi = v;
      E_hi = E;
      v *= 0.5;
    } else {
      lo = v;
      v *= 2.0;
    }
  }
  if (lo == 0.0 || hi == 0.0) throw std::runtime_error("the damage threshold could not be bracketed");
  while ((hi - lo) > def.threshold_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    if (breaks_at(mid, &E)) {
      hi = mid;
      E_hi = E;
    } else {
      lo = mid;
    }
  }
  return {hi, E_hi, probe.N_c(), probe.effective_mass()};
}

}  // namespace

namespace {

// JSON has no NaN or infinity (nlohmann writes null): such doubles travel as text.
nlohmann::json double_json(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double double_of(const nlohmann::json& j) {
  if (!j.is_string()) return j.get<double>();
  const std::string t = j.get<std::string>();
  if (t == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  throw std::runtime_error("event JSON: '" + t + "' is not a number");
}

}  // namespace

namespace {

/// One field of a record as JSON (doubles through double_json: NaN and infinities survive).
template <class Record>
nlohmann::json field_json(const Record& r, const FieldMember<Record>& member) {
  return std::visit(
      [&](auto m) -> nlohmann::json {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(m(r))>, double>) {
          return double_json(m(r));
        } else {
          return m(r);
        }
      },
      member);
}

template <class Record>
void field_from_json(Record& r, const FieldMember<Record>& member, const nlohmann::json& j) {
  std::visit(
      [&](auto m) {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(m(r))>, double>) {
          m(r) = double_of(j);
        } else {
          j.get_to(m(r));
        }
      },
      member);
}

}  // namespace

std::string event_to_json(const EventRecord& e) {
  nlohmann::json j = {{"hash", e.key.config_hash}, {"variant", e.key.variant}, {"R", double_json(e.key.R)},
                      {"eta_index", e.key.eta_index}, {"seed", e.key.seed}};
  for (const EventField& f : kEventFields) j[f.column] = field_json(e, f.member);
  nlohmann::json& frags = j["fragments"] = nlohmann::json::array();
  for (const Fragment& g : e.fragments) {
    nlohmann::json& row = frags.emplace_back(nlohmann::json::array());
    for (const FragmentField& f : kStoredFragmentFields) row.push_back(field_json(g, f.member));
  }
  return j.dump();
}

EventRecord event_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  EventRecord e;
  e.key = {j.at("hash"), j.at("variant"), double_of(j.at("R")), j.at("eta_index"), j.at("seed")};
  for (const EventField& f : kEventFields) field_from_json(e, f.member, j.at(f.column));
  for (const auto& g : j.at("fragments")) {
    // Every field of a Fragment travels (kStoredFragmentFields); another length is another
    // fragsim (an MPI rank of an older build sends five).
    if (!g.is_array() || g.size() != std::size(kStoredFragmentFields))
      throw std::runtime_error("event JSON: a fragment has " + std::to_string(g.size()) + " fields, not " +
                               std::to_string(std::size(kStoredFragmentFields)) +
                               " (every rank of a study must run the same fragsim)");
    Fragment& frag = e.fragments.emplace_back();
    std::size_t k = 0;
    for (const FragmentField& f : kStoredFragmentFields) field_from_json(frag, f.member, g.at(k++));
  }
  return e;
}

namespace {

std::string event_task(const EventKey& k, double eta, double v0, double E_s) {
  return nlohmann::json{{"kind", "event"}, {"hash", k.config_hash}, {"variant", k.variant}, {"R", k.R},
                        {"eta_index", k.eta_index}, {"seed", k.seed}, {"eta", eta}, {"v0", v0}, {"E_s", E_s}}
      .dump();
}

/// The events of a stage on their way into the store: decoded as they arrive, held while
/// more results wait for rank 0 (at most kMaxBatch), and written in one transaction when
/// none waits, when the batch is full and at the end of the stage. A study that is not
/// rank 0's bottleneck so writes every event the moment it arrives, as before; one whose
/// results queue up writes them kMaxBatch at a time, and a kill loses at most that batch.
class EventBatch {
 public:
  static constexpr std::size_t kMaxBatch = 32;
  EventBatch(ResultsStore& store, StudyOutcome& out, bool count_run) : store_(store), out_(out), count_run_(count_run) {}
  void add(const std::string& json) {
    const auto t0 = Clock::now();
    held_.push_back(event_from_json(json));
    out_.rank0.decode_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    if (held_.size() >= kMaxBatch) flush();
  }
  void flush() {
    if (held_.empty()) return;
    const auto t0 = Clock::now();
    store_.put_many(held_);
    out_.rank0.store_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++out_.rank0.transactions;
    out_.rank0.events += held_.size();
    for (const EventRecord& e : held_) out_.rank0.fragments += e.fragments.size();
    if (count_run_) out_.events_run += held_.size();
    held_.clear();
  }

 private:
  ResultsStore& store_;
  StudyOutcome& out_;
  bool count_run_;
  std::vector<EventRecord> held_;
};

/// Runs tasks, longest first by the cost model, and keeps count; `store_result` takes each
/// successful result, or `events` (for a stage of events) stores them in batches.
void run_stage(const std::string& stage, std::vector<std::string> tasks, int jobs, const StudyDef& def,
               const CostModel& model, const StudyOptions& opt, StudyOutcome& out,
               const std::function<void(const std::string&)>& store_result, EventBatch* events = nullptr,
               bool here = false) {
  StudyProgress p;
  p.stage = stage;
  p.total = tasks.size();
  const auto t0 = Clock::now();
  // Longest first (the cost model: polygons x steps per crossing x crossings at the event's
  // eta), so that the slowest events do not start last; the order changes no result. The
  // ETA weighs what is left by the same costs, at the throughput seen so far.
  // FRAGSIM_TASK_ORDER=built keeps the order the stages build (the order before the cost
  // model: grid by R and eta descending, thresholds and refinement by R ascending), for
  // measuring what the longest-first order gains (docs/CLUSTER.md).
  const char* order = std::getenv("FRAGSIM_TASK_ORDER");
  if (!order || std::string(order) != "built") order_longest_first(def, model, tasks);
  std::vector<double> weight(tasks.size(), 1.0);
  double weight_left = 0.0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    weight[i] = std::max(1e-9, task_cost(def, model, tasks[i]).cpu_seconds);
    weight_left += weight[i];
  }
  double weight_done = 0.0;
  const TaskFn work = [&def](const std::string& t) { return execute_study_task(def, t); };
  const ConsumeFn consume = [&](std::size_t index, const std::string& result, const std::string& error) {
    const auto c0 = Clock::now();
    if (error.empty()) {
      if (events) {
        events->add(result);
      } else {
        store_result(result);
      }
      ++p.done;
    } else {
      ++p.failed;
      if (out.first_failure.empty()) out.first_failure = stage + ": " + error;
    }
    ++out.rank0.results;
    out.rank0.consume_seconds += std::chrono::duration<double>(Clock::now() - c0).count();
    weight_done += weight[index];
    weight_left -= weight[index];
    p.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double n = static_cast<double>(p.done + p.failed);
    p.per_minute = n / std::max(p.wall, 1e-9) * 60.0;
    p.eta_seconds = std::max(0.0, weight_left) * p.wall / std::max(weight_done, 1e-300);
    if (opt.on_progress) opt.on_progress(p);
  };
  const IdleFn idle = [&] {
    if (!events) return;
    const auto c0 = Clock::now();
    events->flush();
    out.rank0.consume_seconds += std::chrono::duration<double>(Clock::now() - c0).count();
  };
  try {
    if (here) {
      run_tasks_here(tasks, jobs, work, consume, idle);
    } else {
      run_tasks(tasks, jobs, work, consume, idle);
    }
  } catch (...) {
    // A result that could not be decoded, or the store failing: keep what was decoded before
    // it if the store still takes it, then stop as before.
    try {
      if (events) events->flush();
    } catch (...) {
    }
    throw;
  }
  if (events) events->flush();
  out.rank0.stage_wall += std::chrono::duration<double>(Clock::now() - t0).count();
}

double picture_radius(const StudyDef& def) {
  double R_pic = def.radii.front();
  for (double R : def.radii) {
    if (std::fabs(R - def.picture_R) < std::fabs(R_pic - def.picture_R)) R_pic = R;
  }
  return R_pic;
}

std::filesystem::path picture_path(const std::filesystem::path& dir, double R, double eta) {
  std::ostringstream s;
  s << "final_R" << R << "_eta" << eta << ".png";
  return dir / s.str();
}

}  // namespace

std::string execute_study_task(const StudyDef& def, const std::string& task) {
  const nlohmann::json t = nlohmann::json::parse(task);
  const std::string kind = t.at("kind");
  if (kind == "event") {
    const EventKey k{t.at("hash"), t.at("variant"), t.at("R"), t.at("eta_index"), t.at("seed")};
    return event_to_json(run_event(def, k, t.at("eta"), t.at("v0"), t.at("E_s")));
  }
  if (kind == "threshold") {
    const double R = t.at("R");
    const std::uint64_t seed = t.at("seed");
    const int variant = t.at("variant");
    const Threshold th = damage_threshold(def, variant, R, seed, t.at("E_s"));
    return nlohmann::json{{"variant", variant}, {"R", R},      {"seed", seed},          {"v0", th.v0},
                          {"E_0", th.E_0},      {"N_c", th.N_c}, {"M", th.M}, {"tol", def.threshold_tol}}
        .dump();
  }
  if (kind == "picture") {
    const double R = t.at("R"), eta = t.at("eta"), E_s = t.at("E_s");
    const std::filesystem::path png = t.at("png").get<std::string>();
    const RunConfig cfg = event_config(def, 0, R, def.seed);
    Simulation col(cfg);
    const double v0 = speed_for(col, eta, E_s);
    col.set_speed(v0);
    RunHooks h;
    h.on_final = [&](const Snapshot& s) {
      PictureOptions po;
      po.width_px = 900;
      std::ostringstream title;
      title << "R = " << R << " cm, eta = " << eta;
      po.title = title.str();
      write_picture_svg(s, std::filesystem::path(png).replace_extension(".svg"), po);
      write_picture_png(s, png, po);
    };
    const RunResult res = col.run(h);
    // Beside the pictures, the run's summary: its eta with the study's E_s (docs/STUDY.md section 6).
    RunConfig shown = cfg;  // the inputs as run: the speed that eta gave
    shown.collision.v0 = v0;
    const StudyOfRun study{def.name, E_s};
    write_summary(std::filesystem::path(png).replace_extension(".json"), run_summary(shown, res, true, &study));
    return "{}";
  }
  throw std::runtime_error("unknown study task '" + kind + "'");
}

namespace {

/// The calibration events still to run: those of every variant whose E_s is not stored yet, at
/// study.calibration_R and eta = calibration_eta of the prior E_s, that the store does not hold.
std::vector<std::string> calibration_tasks(const StudyDef& def, ResultsStore& store, const std::string& hash) {
  const double R_cal = def.calibration_radius();
  std::vector<std::string> cal_tasks;
  for (int var = 0; var < static_cast<int>(def.variants.size()); ++var) {
    if (store.get_meta(calibration_meta_key(var))) continue;
    const double prior = prior_E_s(def.variant_config(var));
    for (int j = 0; j < def.calibration_events; ++j) {
      const EventKey k{hash, var, R_cal, -1, def.seed + static_cast<std::uint64_t>(j)};
      if (!store.has(k)) cal_tasks.push_back(event_task(k, def.calibration_eta, 0.0, prior));
    }
  }
  return cal_tasks;
}

/// E_s of one variant from its stored calibration events, sum E_R / sum N_broken, stored in the meta table.
double measure_E_s(const StudyDef& def, ResultsStore& store, const std::vector<EventRecord>& stored, int var) {
  const double E_s = energy_per_break(
      stored, [var](const EventRecord& e) { return e.key.eta_index == -1 && e.key.variant == var; });
  if (std::isnan(E_s)) {
    throw std::runtime_error("the calibration of variant '" + def.variants[static_cast<std::size_t>(var)].name +
                             "' broke no beam, so E_s cannot be measured: raise study.calibration_eta");
  }
  std::ostringstream s;
  s.precision(17);
  s << E_s;
  store.put_meta(calibration_meta_key(var), s.str());
  return E_s;
}

/// The calibrated E_s of every variant: the stored one, else measured from the calibration events.
std::vector<double> calibrated_E_s(const StudyDef& def, ResultsStore& store) {
  const int n_var = static_cast<int>(def.variants.size());
  std::vector<double> E_s(static_cast<std::size_t>(n_var), 0.0);
  const std::vector<EventRecord> stored = store.load_all();
  for (int var = 0; var < n_var; ++var) {
    if (auto m = store.get_meta(calibration_meta_key(var))) {
      E_s[static_cast<std::size_t>(var)] = std::stod(*m);
      continue;
    }
    E_s[static_cast<std::size_t>(var)] = measure_E_s(def, store, stored, var);
  }
  return E_s;
}

/// The damage-threshold searches of every variant, radius and seed that the store does not hold yet.
std::vector<std::string> threshold_tasks(const StudyDef& def, ResultsStore& store, const std::vector<double>& E_s) {
  std::vector<std::string> tasks;
  for (int var = 0; var < static_cast<int>(def.variants.size()); ++var) {
    for (double R : def.radii) {
      for (int j = 0; j < def.threshold_events; ++j) {
        const std::uint64_t seed = def.seed + static_cast<std::uint64_t>(j);
        if (!store.get_meta(threshold_meta_key(R, seed, var))) {
          tasks.push_back(nlohmann::json{{"kind", "threshold"},
                                         {"variant", var},
                                         {"R", R},
                                         {"seed", seed},
                                         {"E_s", E_s[static_cast<std::size_t>(var)]}}
                              .dump());
        }
      }
    }
  }
  return tasks;
}

/// The grid events that the store does not hold yet; `skipped` counts those it holds.
std::vector<std::string> grid_tasks(const StudyDef& def, ResultsStore& store, const std::string& hash,
                                    const std::vector<double>& E_s, std::size_t& skipped) {
  // Largest radii and values first: the longest events start early, so the last minutes
  // of a study are not one long event on one core. The order changes no result.
  std::vector<std::string> tasks;
  for (auto Rit = def.radii.rbegin(); Rit != def.radii.rend(); ++Rit) {
    const double R = *Rit;
    for (int i = static_cast<int>(def.n_values()) - 1; i >= 0; --i) {
      for (int var = 0; var < static_cast<int>(def.variants.size()); ++var) {
        for (int j = 0; j < def.events_at(static_cast<std::size_t>(i)); ++j) {
          const EventKey k{hash, var, R, i, def.seed + static_cast<std::uint64_t>(j)};
          if (store.has(k)) {
            ++skipped;
            continue;
          }
          const double x = grid_value(def, i), Es = E_s[static_cast<std::size_t>(var)];
          tasks.push_back(def.in_v0() ? event_task(k, 0.0, x, Es) : event_task(k, x, 0.0, Es));
        }
      }
    }
  }
  return tasks;
}

/// The final-state pictures not yet in `dir` (which is created), at the radius nearest study.picture_R.
std::vector<std::string> picture_tasks(const StudyDef& def, const std::filesystem::path& dir, double E_s) {
  const double R_pic = picture_radius(def);
  std::filesystem::create_directories(dir);
  std::vector<std::string> pics;
  for (double eta : def.picture_eta) {
    const auto png = picture_path(dir, R_pic, eta);
    if (!std::filesystem::exists(png)) {
      pics.push_back(
          nlohmann::json{{"kind", "picture"}, {"R", R_pic}, {"eta", eta}, {"E_s", E_s}, {"png", png.string()}}.dump());
    }
  }
  return pics;
}

/// The eta of every point of (variant, R) before round `round`: the coarse grid and the
/// points of the earlier rounds.
std::vector<double> grid_eta_before(const StudyDef& def, const std::vector<RefineRound>& earlier) {
  std::vector<double> eta = def.eta;
  for (const RefineRound& r : earlier)
    for (const RefinePoint& p : r.points) eta.push_back(p.eta);
  return eta;
}

/// Whether every event that round `round` of (variant, R) starts from is stored: the coarse
/// grid's and those of the earlier rounds.
bool refine_inputs_stored(const StudyDef& def, ResultsStore& store, const std::string& hash, int var, double R,
                          const std::vector<RefineRound>& earlier) {
  auto stored = [&](int index, int n) {
    for (int j = 0; j < n; ++j)
      if (!store.has({hash, var, R, index, def.seed + static_cast<std::uint64_t>(j)})) return false;
    return true;
  };
  for (std::size_t i = 0; i < def.n_values(); ++i)
    if (!stored(static_cast<int>(i), def.events_at(i))) return false;
  for (const RefineRound& r : earlier)
    for (const RefinePoint& p : r.points)
      if (!stored(p.eta_index, p.n_events)) return false;
  return true;
}

/// The rounds of [study.refine]: per round, every (variant, R) whose inputs are stored gets its
/// stored plan, or a new one planned from its stored events and stored before its events run.
void refine_grid(const StudyDef& def, ResultsStore& store, const std::string& hash, const std::vector<double>& E_s,
                 int jobs, const StudyOptions& opt, StudyOutcome& out) {
  const CostModel model = calibrate_cost_model(def, store.timings());
  const int n_var = static_cast<int>(def.variants.size());
  // rounds[var][R index]: the rounds planned so far.
  std::vector<std::vector<std::vector<RefineRound>>> rounds(
      static_cast<std::size_t>(n_var), std::vector<std::vector<RefineRound>>(def.radii.size()));
  std::vector<std::vector<bool>> blocked(static_cast<std::size_t>(n_var), std::vector<bool>(def.radii.size(), false));
  for (int round = 1; round <= def.refine->rounds; ++round) {
    std::vector<EventRecord> all;  // loaded once per round, when a plan is needed
    bool loaded = false;
    std::vector<std::string> tasks;
    for (int var = 0; var < n_var; ++var) {
      for (std::size_t ri = 0; ri < def.radii.size(); ++ri) {
        const double R = def.radii[ri];
        std::vector<RefineRound>& done = rounds[static_cast<std::size_t>(var)][ri];
        if (blocked[static_cast<std::size_t>(var)][ri]) continue;
        const std::string key = refine_meta_key(var, R, round);
        RefineRound plan;
        if (const auto m = store.get_meta(key)) {
          plan = refine_round_from_json(*m);
        } else if (!refine_inputs_stored(def, store, hash, var, R, done)) {
          blocked[static_cast<std::size_t>(var)][ri] = true;
          out.refine_deferred += static_cast<std::size_t>(def.refine->rounds - round + 1);
          continue;
        } else {
          if (!loaded) {
            all = store.load_all();
            loaded = true;
          }
          // Exactly the events the round starts from: the coarse grid's and the earlier rounds'.
          std::set<int> inputs;
          for (std::size_t i = 0; i < def.n_values(); ++i) inputs.insert(static_cast<int>(i));
          for (const RefineRound& r : done)
            for (const RefinePoint& p : r.points) inputs.insert(p.eta_index);
          std::vector<EventRecord> here;
          for (const EventRecord& e : all)
            if (e.key.variant == var && e.key.R == R && inputs.count(e.key.eta_index)) here.push_back(e);
          plan = plan_refinement(def, var, R, round, here, E_s[static_cast<std::size_t>(var)], grid_eta_before(def, done));
          store.put_meta(key, refine_round_to_json(plan));
        }
        for (const RefinePoint& p : plan.points) {
          for (int j = 0; j < p.n_events; ++j) {
            const EventKey k{hash, var, R, p.eta_index, def.seed + static_cast<std::uint64_t>(j)};
            if (store.has(k)) {
              ++out.events_skipped;
            } else {
              tasks.push_back(event_task(k, p.eta, 0.0, E_s[static_cast<std::size_t>(var)]));
            }
          }
        }
        done.push_back(plan);
        out.refinements.push_back(std::move(plan));
      }
    }
    const std::size_t run_before = out.events_run;
    EventBatch batch(store, out, true);
    run_stage("refine " + std::to_string(round), tasks, jobs, def, model, opt, out, {}, &batch);
    out.events_failed += tasks.size() - (out.events_run - run_before);
  }
  std::sort(out.refinements.begin(), out.refinements.end(), [](const RefineRound& a, const RefineRound& b) {
    return std::tie(a.variant, a.R, a.round) < std::tie(b.variant, b.R, b.round);
  });
}

}  // namespace

std::vector<PendingStage> pending_stages(const StudyDef& def, ResultsStore& store) {
  const std::string hash = store.info().config_hash;
  std::vector<PendingStage> stages;
  stages.push_back({"calibration", calibration_tasks(def, store, hash), false});
  // The stored E_s, else the prior (the cost of a task does not depend on it).
  std::vector<double> E_s;
  for (int var = 0; var < static_cast<int>(def.variants.size()); ++var) {
    const auto m = store.get_meta(calibration_meta_key(var));
    E_s.push_back(m ? std::stod(*m) : prior_E_s(def.variant_config(var)));
  }
  if (def.threshold_events > 0) stages.push_back({"threshold", threshold_tasks(def, store, E_s), false});
  std::size_t skipped = 0;
  stages.push_back({"events", grid_tasks(def, store, hash, E_s, skipped), false});
  if (!def.refine) return stages;
  // Each round: its stored plan, else points guessed around eta = kRefineEtaGuess, across
  // the window of both estimates of eta_c taken as +- kRefineWindowGuess, plus half_width.
  constexpr double kRefineEtaGuess = 0.6, kRefineWindowGuess = 0.05;
  for (int round = 1; round <= def.refine->rounds; ++round) {
    PendingStage st{"refine " + std::to_string(round), {}, false};
    for (int var = 0; var < static_cast<int>(def.variants.size()); ++var) {
      for (double R : def.radii) {
        std::vector<RefinePoint> points;
        if (const auto m = store.get_meta(refine_meta_key(var, R, round))) {
          points = refine_round_from_json(*m).points;
        } else {
          st.estimated = true;
          const RefineDef& rd = *def.refine;
          const int half = static_cast<int>(std::ceil((rd.half_width + kRefineWindowGuess) / rd.spacing));
          const int k0 = static_cast<int>(std::lround(kRefineEtaGuess / rd.spacing));
          for (int k = std::max(1, k0 - half); k <= k0 + half && static_cast<int>(points.size()) < rd.max_points; ++k)
            points.push_back({kRefineIndexBase + k, k * rd.spacing, rd.n_events});
        }
        for (const RefinePoint& p : points) {
          for (int j = 0; j < p.n_events; ++j) {
            const EventKey k{hash, var, R, p.eta_index, def.seed + static_cast<std::uint64_t>(j)};
            if (!store.has(k)) st.tasks.push_back(event_task(k, p.eta, 0.0, E_s[static_cast<std::size_t>(var)]));
          }
        }
      }
    }
    stages.push_back(std::move(st));
  }
  return stages;
}

StudyOutcome run_study(const StudyDef& def, ResultsStore& store, const StudyOptions& opt) {
  StudyOutcome out;
  // Every core by default: events at a time = cores / threads per event (run.threads).
  const int per_event = std::max(1, def.base.run.threads);
  const int jobs = opt.jobs > 0 ? opt.jobs
                                : std::max(1, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) / per_event);
  const std::string hash = store.info().config_hash;
  // The cost model, refined from what the store holds (docs/CLUSTER.md): it orders each stage.
  CostModel model = calibrate_cost_model(def, store.timings());

  // 1. Calibration of E_s per variant at study.calibration_R (the largest radius unless set; STUDY.md section 1), at
  // eta = calibration_eta of the prior E_s. The calibrated E_s then fixes the variant's
  // eta axis for the whole study.
  {
    EventBatch calibration(store, out, false);
    run_stage("calibration", calibration_tasks(def, store, hash), jobs, def, model, opt, out, {}, &calibration);
  }
  const std::vector<double> E_s = calibrated_E_s(def, store);
  out.E_s_calibration = E_s.front();
  out.E_s_variants = E_s;

  // 2. Damage threshold per variant, radius and seed: bisection on v0.
  if (def.threshold_events > 0) {
    run_stage("threshold", threshold_tasks(def, store, E_s), jobs, def, model, opt, out, [&](const std::string& r) {
      const nlohmann::json j = nlohmann::json::parse(r);
      store.put_meta(threshold_meta_key(j.at("R"), j.at("seed"), j.at("variant")), r);
    });
  }

  // 3. The grid.
  model = calibrate_cost_model(def, store.timings());
  const std::vector<std::string> tasks = grid_tasks(def, store, hash, E_s, out.events_skipped);
  {
    EventBatch grid(store, out, true);
    run_stage("events", tasks, jobs, def, model, opt, out, {}, &grid);
  }
  out.events_failed = tasks.size() - out.events_run;

  // 3a. The refinement around the transition, round by round.
  if (def.refine) refine_grid(def, store, hash, E_s, jobs, opt, out);

  // 4. Final-state pictures (report figure 1), here: they write files of this machine.
  if (!opt.pictures_dir.empty() && !def.picture_eta.empty()) {
    run_stage("pictures", picture_tasks(def, opt.pictures_dir, E_s.front()), jobs, def, model, opt, out,
              [](const std::string&) {}, nullptr, true);
  }
  return out;
}

}  // namespace fragsim
