#include "study/cost.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include <nlohmann/json.hpp>

#include "fragsim/output/resources.hpp"

namespace fragsim {

namespace {

/// The configuration of one event of the study (as runner.cpp builds it).
RunConfig cost_config(const StudyDef& def, int variant, double R) {
  RunConfig c = variant == 0 ? def.base : def.variant_config(variant);
  c.collision.R_A = R;
  c.collision.R_B = 0.0;
  return c;
}

int event_threads(const RunConfig& c) { return std::max(1, c.run.threads); }

/// Polygons and the estimate's steps per wave crossing of an event of radius R.
struct Shape {
  double polygons = 0.0, steps_per_crossing = 0.0, cap_crossings = 40.0, memory = 0.0;
  int threads = 1;
};

Shape shape_of(const StudyDef& def, int variant, double R) {
  const RunConfig c = cost_config(def, variant, R);
  const ResourceEstimate e = estimate_resources(c);
  Shape s;
  s.polygons = e.polygons;
  s.steps_per_crossing = e.wave_time / e.dt;
  s.cap_crossings = e.t_cap / e.wave_time;
  s.memory = e.memory;
  s.threads = event_threads(c);
  return s;
}

double prior_fragments(const CostModel& m, double polygons, double eta) {
  const double per_polygon = std::min(1.0, m.fragments_per_polygon * std::pow(std::max(eta, 0.0), m.fragments_exponent));
  return std::max(2.0, polygons * per_polygon);
}

}  // namespace

double thread_speedup(const CostModel& m, int threads) {
  const double T = std::max(1, threads);
  return T / (1.0 + m.thread_serial_fraction * (T - 1.0));
}

CostModel calibrate_cost_model(const StudyDef& def, const std::vector<StoredTiming>& stored, const CostModel& prior) {
  CostModel m = prior;
  m.crossings_at.clear();
  m.crossings_at_index.clear();
  m.calibrated_on = 0;
  std::map<std::pair<int, double>, Shape> shapes;
  double work = 0.0, cpu = 0.0, steps = 0.0, est_steps = 0.0, frags = 0.0, est_frags = 0.0;
  std::map<std::tuple<int, double, int>, std::pair<double, int>> at;
  std::map<std::pair<int, int>, std::pair<double, int>> at_index;
  std::vector<std::pair<double, double>> eta_crossings;
  for (const StoredTiming& t : stored) {
    if (!(t.wall > 0.0) || !(t.wave_time > 0.0) || !(t.t_sim > 0.0) || t.steps == 0) continue;
    if (t.key.variant < 0 || t.key.variant >= static_cast<int>(def.variants.size())) continue;
    auto it = shapes.find({t.key.variant, t.key.R});
    if (it == shapes.end()) it = shapes.emplace(std::pair{t.key.variant, t.key.R}, shape_of(def, t.key.variant, t.key.R)).first;
    const Shape& s = it->second;
    const double crossings = t.t_sim / t.wave_time, n = static_cast<double>(t.steps);
    work += s.polygons * n;
    cpu += t.wall * thread_speedup(m, s.threads);
    steps += n;
    est_steps += crossings * s.steps_per_crossing;
    auto& a = at[{t.key.variant, t.key.R, t.key.eta_index}];
    a.first += crossings;
    ++a.second;
    auto& b = at_index[{t.key.variant, t.key.eta_index}];
    b.first += crossings;
    ++b.second;
    if (t.eta_nominal > 0.0) {
      eta_crossings.emplace_back(t.eta_nominal, crossings);
      frags += static_cast<double>(t.n_fragments);
      est_frags += prior_fragments(m, s.polygons, t.eta_nominal);
    }
    ++m.calibrated_on;
  }
  if (m.calibrated_on == 0) return m;
  m.seconds_per_polygon_step = cpu / work;
  if (est_steps > 0.0) m.steps_scale = steps / est_steps;
  for (const auto& [k, v] : at) m.crossings_at[k] = v.first / v.second;
  for (const auto& [k, v] : at_index) m.crossings_at_index[k] = v.first / v.second;
  // The line in eta, once the events span a range of eta (least squares; the slope kept >= 0).
  if (eta_crossings.size() >= 5) {
    double mx = 0.0, my = 0.0;
    for (const auto& [x, y] : eta_crossings) mx += x, my += y;
    mx /= static_cast<double>(eta_crossings.size());
    my /= static_cast<double>(eta_crossings.size());
    double sxx = 0.0, sxy = 0.0;
    for (const auto& [x, y] : eta_crossings) sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my);
    if (sxx > 1e-6 * static_cast<double>(eta_crossings.size())) {
      m.crossings_per_eta = std::max(0.0, sxy / sxx);
      m.crossings_0 = std::max(1.0, my - m.crossings_per_eta * mx);
    } else {  // one eta: keep the slope, move the line through the mean
      m.crossings_0 = std::max(1.0, my - m.crossings_per_eta * mx);
    }
  }
  if (est_frags > 0.0) m.fragments_per_polygon *= frags / est_frags;
  return m;
}

TaskCost event_cost(const StudyDef& def, const CostModel& m, int variant, double R, int eta_index, double eta) {
  const Shape s = shape_of(def, variant, R);
  const double x_eta = eta > 0.0 ? eta : m.eta_of_v0_events;
  double crossings = m.crossings_0 + m.crossings_per_eta * x_eta;
  if (const auto it = m.crossings_at.find({variant, R, eta_index}); it != m.crossings_at.end()) {
    crossings = it->second;
  } else if (const auto jt = m.crossings_at_index.find({variant, eta_index}); jt != m.crossings_at_index.end()) {
    crossings = jt->second;
  }
  crossings = std::clamp(crossings, 0.0, s.cap_crossings);
  TaskCost c;
  c.event = true;
  c.polygons = s.polygons;
  c.steps = crossings * s.steps_per_crossing * m.steps_scale;
  c.cpu_seconds = c.polygons * c.steps * m.seconds_per_polygon_step;
  c.fragments = prior_fragments(m, s.polygons, x_eta);
  c.memory = s.memory;
  return c;
}

TaskCost task_cost(const StudyDef& def, const CostModel& m, const std::string& task) {
  const nlohmann::json t = nlohmann::json::parse(task);
  const std::string kind = t.at("kind");
  if (kind == "event") return event_cost(def, m, t.at("variant"), t.at("R"), t.at("eta_index"), t.at("eta"));
  if (kind == "threshold") {
    // Every trial costs about a run at the smallest eta (the ones below the threshold run to
    // their end; those above stop at their first break, sooner): crossings_0 each.
    const Shape s = shape_of(def, t.at("variant"), t.at("R"));
    const double trials = m.threshold_bracket_trials + std::ceil(std::log2(1.0 / def.threshold_tol));
    TaskCost c;
    c.polygons = s.polygons;
    c.memory = s.memory;
    c.steps = trials * m.crossings_0 * s.steps_per_crossing * m.steps_scale;
    c.cpu_seconds = c.polygons * c.steps * m.seconds_per_polygon_step;
    c.fragments = 0.0;
    c.event = false;
    return c;
  }
  // A picture: one event at its radius and eta (not stored).
  TaskCost c = event_cost(def, m, 0, t.at("R"), -3, t.at("eta"));
  c.fragments = 0.0;
  c.event = false;
  return c;
}

double dispatch_cost(const CostModel& m, const TaskCost& c) {
  return c.event ? m.dispatch_seconds + m.dispatch_seconds_per_fragment * c.fragments : m.dispatch_seconds;
}

double simulate_schedule(const std::vector<double>& durations, const std::vector<double>& dispatch, int workers,
                         double* rank0_busy) {
  // Results arrive when their task ends; rank 0 takes them in arrival order, hands that
  // worker its next task at once, then spends dispatch[i] on the result.
  using Arrival = std::pair<double, std::size_t>;  // (time, task)
  std::priority_queue<Arrival, std::vector<Arrival>, std::greater<>> running;
  std::size_t next = 0;
  const std::size_t w = static_cast<std::size_t>(std::max(1, workers));
  for (; next < durations.size() && next < w; ++next) running.emplace(durations[next], next);
  double free_at = 0.0, busy = 0.0;
  while (!running.empty()) {
    const auto [t, i] = running.top();
    running.pop();
    const double handled = std::max(free_at, t);
    if (next < durations.size()) {
      running.emplace(handled + durations[next], next);
      ++next;
    }
    free_at = handled + dispatch[i];
    busy += dispatch[i];
  }
  if (rank0_busy) *rank0_busy = busy;
  return free_at;
}

void order_longest_first(const StudyDef& def, const CostModel& m, std::vector<std::string>& tasks) {
  std::vector<std::pair<double, std::size_t>> cost(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) cost[i] = {task_cost(def, m, tasks[i]).cpu_seconds, i};
  std::stable_sort(cost.begin(), cost.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> sorted;
  sorted.reserve(tasks.size());
  for (const auto& [c, i] : cost) sorted.push_back(std::move(tasks[i]));
  tasks = std::move(sorted);
}

}  // namespace fragsim
