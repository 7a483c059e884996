#include "study/runner.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "fragsim/run.hpp"
#include "fragsim/version.hpp"
#include "io/picture.hpp"
#include "io/snapshot.hpp"

namespace fragsim {

namespace {

using Clock = std::chrono::steady_clock;

RunConfig event_config(const StudyDef& def, double R, std::uint64_t seed) {
  RunConfig c = def.base;
  c.collision.R_A = R;
  c.collision.R_B = 0.0;
  c.collision.seed = seed;
  return c;
}

double speed_for(const Collision& col, double eta, double E_s) {
  return eta * std::sqrt(2.0 * static_cast<double>(col.N_c()) * E_s / col.total_mass());
}

EventRecord record_of(const EventKey& key, double eta, const RunResult& r) {
  EventRecord e;
  e.key = key;
  e.eta_nominal = eta;
  e.code_version = std::string(code_version());
  e.N_c = r.N_c_A + r.N_c_B;
  e.M_A = r.M_A;
  e.M_B = r.M_B;
  e.M_tot = r.M_A + r.M_B;
  e.E_0 = r.E_0;
  e.E_R = r.E_R;
  e.broken = r.broken_A + r.broken_B;
  e.K = r.final_energy.K;
  e.U_beams = r.final_energy.U_beams;
  e.U_contacts = r.final_energy.U_contacts;
  e.E_diss = r.final_energy.E_diss;
  e.ledger_error = r.final_energy.error;
  e.max_rel_error = r.max_rel_error;
  e.t_sim = r.t_sim;
  e.steps = r.steps;
  e.wall = r.wall;
  e.relaxed = r.relaxed;
  for (const FragmentInfo& f : r.fragments) e.fragments.push_back({f.body, f.mass, f.polygons, f.vx, f.vy});
  return e;
}

/// Runs work(task) for every task on `jobs` threads; consume(task, result) runs on the
/// calling thread, in completion order, so that one thread alone writes the store.
template <class Task, class Result>
void run_parallel(const std::vector<Task>& tasks, int jobs, const std::string& stage,
                  const std::function<Result(const Task&)>& work,
                  const std::function<void(const Task&, Result&)>& consume,
                  const std::function<void(const StudyProgress&)>& on_progress, StudyOutcome& out) {
  if (tasks.empty()) return;
  struct Done {
    std::size_t index;
    std::optional<Result> result;
    std::string error;
  };
  std::mutex mu;
  std::condition_variable cv;
  std::deque<Done> finished;
  std::atomic<std::size_t> next{0};
  const auto t0 = Clock::now();
  auto worker = [&]() {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      Done d{i, std::nullopt, {}};
      try {
        d.result = work(tasks[i]);
      } catch (const std::exception& e) {
        d.error = e.what();
      }
      {
        std::lock_guard<std::mutex> lock(mu);
        finished.push_back(std::move(d));
      }
      cv.notify_one();
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  std::vector<std::thread> threads;
  for (int k = 0; k < n; ++k) threads.emplace_back(worker);
  StudyProgress p;
  p.stage = stage;
  p.total = tasks.size();
  std::exception_ptr consume_error;
  for (std::size_t got = 0; got < tasks.size(); ++got) {
    Done d;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return !finished.empty(); });
      d = std::move(finished.front());
      finished.pop_front();
    }
    if (d.result) {
      if (!consume_error) {
        try {
          consume(tasks[d.index], *d.result);
        } catch (...) {
          consume_error = std::current_exception();  // e.g. the store failed: stop after the threads
          next = tasks.size();
        }
      }
      ++p.done;
    } else {
      ++p.failed;
      if (out.first_failure.empty()) out.first_failure = d.error;
    }
    p.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double finished_n = static_cast<double>(p.done + p.failed);
    p.per_minute = finished_n / std::max(p.wall, 1e-9) * 60.0;
    p.eta_seconds = (static_cast<double>(p.total) - finished_n) * p.wall / std::max(finished_n, 1.0);
    if (on_progress) on_progress(p);
  }
  for (auto& t : threads) t.join();
  if (consume_error) std::rethrow_exception(consume_error);
}

double geometric_middle(const std::vector<double>& v) { return std::sqrt(v.front() * v.back()); }

}  // namespace

double grid_value(const StudyDef& def, int index) {
  return def.in_v0() ? def.v0.at(static_cast<std::size_t>(index)) : def.eta.at(static_cast<std::size_t>(index));
}

EventRecord run_event(const StudyDef& def, const EventKey& key, double eta, double v0, double E_s) {
  Collision col(event_config(def, key.R, key.seed));
  col.set_speed(v0 > 0.0 ? v0 : speed_for(col, eta, E_s));
  const RunResult r = col.run();
  EventRecord e = record_of(key, v0 > 0.0 ? 0.0 : eta, r);
  e.v0 = col.config().collision.v0;
  return e;
}

namespace {

/// Smallest E_0 at which a beam breaks, for one (R, seed): bisection on v0.
struct Threshold {
  double v0 = 0.0, E_0 = 0.0;
  std::uint32_t N_c = 0;
  double M = 0.0;
};

Threshold damage_threshold(const StudyDef& def, double R, std::uint64_t seed, double E_s) {
  auto breaks_at = [&](double v0, double* E_0) {
    Collision col(event_config(def, R, seed));
    col.set_speed(v0);
    *E_0 = col.E_0();
    RunHooks h;
    h.stop_at_first_break = true;
    const RunResult r = col.run(h);
    return r.broken_A + r.broken_B > 0;
  };
  Collision probe(event_config(def, R, seed));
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
  return {hi, E_hi, probe.N_c(), probe.total_mass()};
}

}  // namespace

StudyOutcome run_study(const StudyDef& def, ResultsStore& store, const StudyOptions& opt) {
  StudyOutcome out;
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string hash = store.info().config_hash;
  const double R_max = def.radii.back();

  // 1. Calibration of E_s at the largest radius (STUDY.md section 1).
  double E_s = 0.0;
  if (auto m = store.get_meta("E_s_calibration")) {
    E_s = std::stod(*m);
  } else {
    const double prior = prior_E_s(def.base);
    std::vector<EventKey> tasks;
    for (int j = 0; j < def.calibration_events; ++j) {
      EventKey k{hash, R_max, -1, def.seed + static_cast<std::uint64_t>(j)};
      if (!store.has(k)) tasks.push_back(k);
    }
    const double eta_cal = def.calibration_eta > 0 ? def.calibration_eta
                           : def.in_v0()           ? 0.0
                                                   : geometric_middle(def.eta);
    const double v_cal = def.in_v0() ? geometric_middle(def.v0) : 0.0;
    run_parallel<EventKey, EventRecord>(
        tasks, jobs, "calibration", [&](const EventKey& k) { return run_event(def, k, eta_cal, v_cal, prior); },
        [&](const EventKey&, EventRecord& e) { store.put(e); }, opt.on_progress, out);
    double ER = 0.0, NB = 0.0;
    for (const EventRecord& e : store.load_all()) {
      if (e.key.eta_index != -1) continue;
      ER += e.E_R;
      NB += e.broken;
    }
    if (NB == 0.0) {
      throw std::runtime_error("the calibration broke no beam, so E_s cannot be measured: raise study.calibration_eta "
                               "(or the study's eta or v0 values)");
    }
    E_s = ER / NB;
    std::ostringstream s;
    s.precision(17);
    s << E_s;
    store.put_meta("E_s_calibration", s.str());
  }
  out.E_s_calibration = E_s;

  // 2. Damage threshold per radius: bisection on v0 per event.
  if (def.threshold_events > 0) {
    struct T {
      double R;
      std::uint64_t seed;
    };
    std::vector<T> tasks;
    auto meta_key = [](double R, std::uint64_t seed) {
      std::ostringstream s;
      s.precision(17);
      s << "threshold:R=" << R << ":seed=" << seed;
      return s.str();
    };
    for (double R : def.radii) {
      for (int j = 0; j < def.threshold_events; ++j) {
        const std::uint64_t seed = def.seed + static_cast<std::uint64_t>(j);
        if (!store.get_meta(meta_key(R, seed))) tasks.push_back({R, seed});
      }
    }
    run_parallel<T, Threshold>(
        tasks, jobs, "threshold", [&](const T& t) { return damage_threshold(def, t.R, t.seed, E_s); },
        [&](const T& t, Threshold& th) {
          nlohmann::json j = {{"R", t.R}, {"seed", t.seed}, {"v0", th.v0}, {"E_0", th.E_0}, {"N_c", th.N_c}, {"M", th.M},
                              {"tol", def.threshold_tol}};
          store.put_meta(meta_key(t.R, t.seed), j.dump());
        },
        opt.on_progress, out);
  }

  // 3. The grid.
  std::vector<EventKey> tasks;
  for (double R : def.radii) {
    for (int i = 0; i < static_cast<int>(def.n_values()); ++i) {
      for (int j = 0; j < def.n_events; ++j) {
        EventKey k{hash, R, i, def.seed + static_cast<std::uint64_t>(j)};
        if (store.has(k)) {
          ++out.events_skipped;
        } else {
          tasks.push_back(k);
        }
      }
    }
  }
  run_parallel<EventKey, EventRecord>(
      tasks, jobs, "events",
      [&](const EventKey& k) {
        const double x = grid_value(def, k.eta_index);
        return def.in_v0() ? run_event(def, k, 0.0, x, E_s) : run_event(def, k, x, 0.0, E_s);
      },
      [&](const EventKey&, EventRecord& e) {
        store.put(e);
        ++out.events_run;
      },
      opt.on_progress, out);
  out.events_failed = tasks.size() - out.events_run;

  // 4. Final-state pictures (report figure 1) at the radius nearest picture_R.
  if (!opt.pictures_dir.empty() && !def.picture_eta.empty()) {
    double R_pic = def.radii.front();
    for (double R : def.radii) {
      if (std::fabs(R - def.picture_R) < std::fabs(R_pic - def.picture_R)) R_pic = R;
    }
    std::filesystem::create_directories(opt.pictures_dir);
    std::vector<double> todo;
    auto png_of = [&](double eta) {
      std::ostringstream s;
      s << "final_R" << R_pic << "_eta" << eta << ".png";
      return opt.pictures_dir / s.str();
    };
    for (double eta : def.picture_eta) {
      if (!std::filesystem::exists(png_of(eta))) todo.push_back(eta);
    }
    run_parallel<double, Snapshot>(
        todo, jobs, "pictures",
        [&](const double& eta) {
          Collision col(event_config(def, R_pic, def.seed));
          col.set_speed(speed_for(col, eta, E_s));
          Snapshot snap;
          RunHooks h;
          h.on_final = [&](const Snapshot& s) { snap = s; };
          col.run(h);
          return snap;
        },
        [&](const double& eta, Snapshot& s) {
          PictureOptions po;
          po.width_px = 900;
          std::ostringstream t;
          t << "R = " << R_pic << " cm, eta = " << eta;
          po.title = t.str();
          const auto png = png_of(eta);
          write_picture_svg(s, std::filesystem::path(png).replace_extension(".svg"), po);
          write_picture_png(s, png, po);
        },
        opt.on_progress, out);
  }
  return out;
}

}  // namespace fragsim
