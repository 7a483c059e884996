#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/fragments.hpp"
#include "base/blob.hpp"
#include "base/random.hpp"
#include "run/snapshot.hpp"
#include "run/world_access.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/config/config.hpp"
#include "setup/setup.hpp"
#include "dynamics/threads.hpp"

namespace fragsim {

/// What a Simulation runs, kept out of the public header: the set-up and the engine.
struct Simulation::Engine {
  std::unique_ptr<Setup> setup;
  std::unique_ptr<World> world;
};

Simulation::Simulation(const RunConfig& cfg) : cfg_(cfg), engine_(std::make_unique<Engine>()) {
  validate(cfg_);
  const MaterialDef& mat = cfg_.material;
  engine_->setup = make_setup(cfg_.setup.kind);
  const SetupPlan plan = engine_->setup->plan(cfg_);
  engine_->world = std::make_unique<World>(plan.placements, mat);
  World& w = *engine_->world;
  // run.threads = 0: OMP_NUM_THREADS or every core, one thread per kPolygonsPerThread
  // polygons at most (a study sets 1 per event unless it says otherwise).
  w.threads = resolve_threads(cfg_.run.threads, w.poly.size());
  for (const HalfPlaneWall& wall : plan.walls) w.add_wall(wall);
  engine_->setup->set_speed(w, cfg_, cfg_.collision.v0);
  engaged_at_start_ = plan.engaged_at_start;

  const double c = std::sqrt(mat.Y_b / mat.rho);
  wave_time_ = plan.size / c;
  const double dt_est = w.dt_estimate();
  if (cfg_.run.dt > 0.0) {
    if (cfg_.run.dt > dt_est) {
      std::ostringstream m;
      m.precision(4);
      m << "run.dt = " << cfg_.run.dt << " s is above the stability estimate " << dt_est
        << " s of this lattice and material. Give run.dt <= " << dt_est
        << " s, or remove run.dt to use the automatic c_dt * estimate = " << cfg_.run.c_dt * dt_est << " s.";
      throw ConfigError(m.str());
    }
    w.set_dt(cfg_.run.dt);
  } else {
    w.set_dt(cfg_.run.c_dt * dt_est);
  }
  t_quiet_ = cfg_.run.t_quiet > 0.0 ? cfg_.run.t_quiet : std::max(500.0 * w.dt, wave_time_);
  t_1_ = cfg_.run.t_1 > 0.0 ? cfg_.run.t_1 : cfg_.run.t_1_crossings * wave_time_;
  t_cap_ = cfg_.run.t_cap > 0.0 ? cfg_.run.t_cap : 40.0 * wave_time_;
  // gamma = 2 c / R with R the larger radius: 2 c / R = 4 / (2 R / c).
  gamma_ = cfg_.run.gamma > 0.0 ? cfg_.run.gamma : 4.0 / wave_time_;
  E_0_ = w.kinetic_energy();
}

Simulation::~Simulation() = default;

World& SimulationAccess::world(Simulation& c) { return *c.engine_->world; }

std::uint32_t Simulation::polygons() const { return static_cast<std::uint32_t>(engine_->world->poly.size()); }
std::uint32_t Simulation::polygons_of(int body) const {
  const auto& n = engine_->world->polys_per_body;
  return body >= 0 && static_cast<std::size_t>(body) < n.size() ? n[static_cast<std::size_t>(body)] : 0;
}
double Simulation::dt() const { return engine_->world->dt; }
double Simulation::dt_estimate() const { return engine_->world->dt_estimate(); }

std::uint32_t Simulation::N_c() const { return engine_->world->n_beams_breakable; }
double Simulation::total_mass() const {
  double m = 0.0;
  for (const double mb : engine_->world->mass_per_body) m += mb;
  return m;
}
double Simulation::effective_mass() const { return engine_->setup->effective_mass(*engine_->world, cfg_.collision.v0); }

void Simulation::set_speed(double v0) {
  if (!(v0 > 0.0) || !std::isfinite(v0)) throw ConfigError("collision.v0 = " + std::to_string(v0) + " must be > 0");
  cfg_.collision.v0 = v0;
  engine_->setup->set_speed(*engine_->world, cfg_, v0);
  E_0_ = engine_->world->kinetic_energy();
}

namespace {

/// The first field of a run's checkpoint image (and its format's version).
const std::string kCheckpointMagic = "fragsim run checkpoint 1";

/// The derived quantities of a run's result, known before it starts.
RunResult result_before_run(const World& w, const Simulation& c, bool damped) {
  RunResult r;
  r.setup = c.config().setup.kind;
  const bool two = w.polys_per_body.size() > 1;
  r.polygons_A = w.polys_per_body[0];
  r.polygons_B = two ? w.polys_per_body[1] : 0;
  r.N_c_A = w.beams_per_body[0];
  r.N_c_B = two ? w.beams_per_body[1] : 0;
  r.N_c_breakable = w.n_beams_breakable;
  r.M_A = w.mass_per_body[0];
  r.M_B = two ? w.mass_per_body[1] : 0.0;
  r.M_eff = c.effective_mass();
  r.E_0 = c.E_0();
  r.dt = w.dt;
  r.dt_estimate = w.dt_estimate();
  r.wave_time = c.wave_time();
  r.t_quiet = c.t_quiet();
  r.t_cap = c.t_cap();
  r.relax = damped ? "damped" : "none";
  r.t_1 = c.t_1();
  r.gamma = c.gamma();
  return r;
}

/// Throws SimulationError, with what to change, when a ledger sample shows a blow-up:
/// a term that is not a number, or terms adding up to more than E_0 by more than the tolerance.
void check_blow_up(const EnergySample& l, const World& w, const RunDef& rd, double E_0) {
  const double excess = E_0 > 0 ? (l.total() - E_0) / E_0 : 0.0;
  if (std::isfinite(l.K) && std::isfinite(l.total()) && excess <= rd.ledger_tol) return;
  std::ostringstream m;
  m.precision(4);
  m << "the simulation blew up at t = " << w.time << " s (step " << w.steps << "): ";
  if (!std::isfinite(l.K)) {
    m << "the kinetic energy is not a number";
  } else {
    m << "the energy has grown by " << 100.0 * excess << "% of E_0, past run.ledger_tol = " << rd.ledger_tol;
  }
  m << ". The time step dt = " << w.dt << " s is probably too large for this state: reduce run.c_dt (now "
    << rd.c_dt << "), e.g. --set run.c_dt=" << rd.c_dt / 2.0 << (rd.dt > 0 ? ", or remove run.dt" : "") << ".";
  throw SimulationError(m.str());
}

/// The outcome of a finished run: counts, breaks, fragments and the stage profile.
void finish_result(RunResult& r, const World& w) {
  r.relaxed = r.end.rule == "relaxed" || r.end.rule == "quiet";
  r.contained_contacts = w.contained_contacts;
  r.steps = w.steps;
  r.t_sim = w.time;
  r.E_R = w.E_R;
  r.wall_impulse_x = w.wall_impulse.x;
  r.wall_impulse_y = w.wall_impulse.y;
  r.final_energy = r.energy.back();
  for (const BreakRecord& b : w.breaks) (b.body == 0 ? r.broken_A : r.broken_B) += 1;
  r.breaks = w.breaks;
  r.fragments = find_fragments(w).fragments;
  r.profile_beams = w.profile.beams;
  r.profile_contacts = w.profile.contacts;
  r.profile_broad = w.profile.broad_phase;
  r.profile_integrate = w.profile.integrate;
}

Progress progress_of(const World& w, int phase, double t_cap, double earliest_end, double wall) {
  Progress p;
  p.time = w.time;
  p.t_cap = t_cap;
  p.earliest_end = earliest_end;
  p.steps = w.steps;
  p.broken = static_cast<std::uint32_t>(w.breaks.size());
  p.phase = phase;
  p.wall = wall;
  p.steps_per_second = static_cast<double>(w.steps) / std::max(p.wall, 1e-9);
  return p;
}

}  // namespace

// The run loop is kept in one piece (about 100 lines): the end-of-run rule of MODEL.md
// section 7 (first contact, quiet, t_1, relaxed, the cap) reads as one sequence over
// the same few counters, and splitting it would pass them all around.
RunResult Simulation::run(const RunHooks& hooks, const std::string* resume) {
  using Clock = std::chrono::steady_clock;
  auto wall0 = Clock::now();
  World& w = *engine_->world;
  const RunDef& rd = cfg_.run;
  const bool damped = rd.relax != "none";
  RunResult r = result_before_run(w, *this, damped);

  const auto sample_every = static_cast<std::uint64_t>(
      rd.sample_every > 0 ? rd.sample_every : std::max(1.0, std::round(wave_time_ / 50.0 / w.dt)));
  const double snapshot_interval = rd.snapshots > 0 ? wave_time_ / rd.snapshots : 0.0;
  double next_snapshot = 0.0;
  const double decay = std::exp(-gamma_ * w.dt);  // relaxation: relative motion per step
  const double stored_limit = rd.E_stored_rel * E_0_;

  std::size_t n_breaks_seen = 0;
  double last_break = 0.0;
  double last_wall_touch = -std::numeric_limits<double>::infinity();
  int phase = 1;
  // The loop's own state, with the world's, is the checkpoint image (same order both ways).
  auto loop_state = [&](auto& b, auto&& phase_end_io) {
    b.vec(r.energy);
    b.pod(r.max_rel_error);
    b.pod(r.first_contact);
    b.pod(r.breaks_phase2);
    phase_end_io(r.phase1);
    b.pod(next_snapshot);
    b.pod(last_break);
    b.pod(last_wall_touch);
    b.pod(phase);
  };
  Components comp;                // fragments of the current beams (recomputed only after a break)
  bool comp_stale = true;
  auto fragments = [&]() -> const Components& {
    if (comp_stale) {
      comp = connected_components(w.poly.size(), w.beams.i, w.beams.j);
      comp_stale = false;
    }
    return comp;
  };
  auto phase_end = [&](const char* rule) {
    PhaseEnd e;
    e.time = w.time;
    e.rule = rule;
    e.E_R = w.E_R;
    e.broken = static_cast<std::uint32_t>(w.breaks.size());
    e.fragments = static_cast<std::uint32_t>(fragments().count);
    return e;
  };
  auto record = [&]() {
    const EnergySample l = w.ledger(E_0_);
    r.energy.push_back(l);
    const double rel = l.rel_error();
    r.max_rel_error = std::max(r.max_rel_error, rel);
    check_blow_up(l, w, rd, E_0_);
  };
  if (resume != nullptr) {
    BlobReader b(*resume);
    if (b.str() != kCheckpointMagic) throw std::runtime_error("this is not a checkpoint of a fragsim run");
    w.load_state(b);
    double wall_before = 0.0;
    b.pod(wall_before);
    wall0 -= std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wall_before));
    loop_state(b, [&](PhaseEnd& e) {
      b.pod(e.time);
      e.rule = b.str();
      b.pod(e.E_R);
      b.pod(e.broken);
      b.pod(e.fragments);
    });
    if (!b.done()) throw std::runtime_error("the checkpoint is longer than this run's state");
    n_breaks_seen = w.breaks.size();
  } else {
    w.compute_forces();
    n_breaks_seen = w.breaks.size();
    record();
    if (engaged_at_start_) r.first_contact = 0.0;  // the explosion: engaged from the start
    if (hooks.on_snapshot && snapshot_interval > 0.0) {
      hooks.on_snapshot(take_snapshot(w));
      next_snapshot = snapshot_interval;
    }
  }
  auto checkpoint = [&]() {
    BlobWriter b;
    b.str(kCheckpointMagic);
    w.save_state(b);
    b.pod(std::chrono::duration<double>(Clock::now() - wall0).count());
    loop_state(b, [&](const PhaseEnd& e) {
      b.pod(e.time);
      b.str(e.rule);
      b.pod(e.E_R);
      b.pod(e.broken);
      b.pod(e.fragments);
    });
    hooks.on_checkpoint(b.bytes());
  };
  auto last_progress = Clock::now();
  while (true) {
    w.step();
    if (phase == 2) {
      const Components& f = fragments();
      w.damp_internal(f.label, f.count, decay);
    }
    if (w.breaks.size() != n_breaks_seen) {
      if (phase == 2) r.breaks_phase2 += static_cast<std::uint32_t>(w.breaks.size() - n_breaks_seen);
      n_breaks_seen = w.breaks.size();
      last_break = w.time;
      comp_stale = true;
      if (hooks.stop_at_first_break) break;
    }
    if ((w.bodies_touch || w.wall_touch) && r.first_contact < 0.0) r.first_contact = w.time;
    if (w.steps % sample_every == 0) record();
    if (hooks.on_snapshot && snapshot_interval > 0.0 && w.time >= next_snapshot) {
      hooks.on_snapshot(take_snapshot(w));
      next_snapshot += snapshot_interval;
    }
    // MODEL.md section 7 (revision 2). Quiet: no break during t_quiet after first contact.
    const bool quiet = r.first_contact >= 0.0 && w.time - std::max(last_break, r.first_contact) >= t_quiet_;
    // A wall is the load, not a fragment: the collision phase also waits until nothing has
    // touched it during t_quiet (docs/EXPERIMENTS.md), or a gentle rebound would be cut off at
    // its deepest point.
    if (w.wall_touch) last_wall_touch = w.time;
    const bool quiet_1 = quiet && w.time - last_wall_touch >= t_quiet_;
    if (phase == 1 && (quiet_1 || (damped && r.first_contact >= 0.0 && w.time >= t_1_))) {
      r.phase1 = phase_end(quiet_1 ? "quiet" : "t_1");
      if (!damped) {
        r.end = r.phase1;
        break;
      }
      phase = 2;
    } else if (phase == 2 && quiet && w.U_beams + w.U_contacts < stored_limit) {
      r.end = phase_end("relaxed");
      break;
    }
    if (w.time >= t_cap_) {
      r.end = phase_end("time cap");
      if (phase == 1) r.phase1 = r.end;
      break;
    }
    if (hooks.on_checkpoint && hooks.checkpoint_every > 0 && w.steps % hooks.checkpoint_every == 0) checkpoint();
    if (hooks.on_progress && (w.steps & 255u) == 0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= 0.5) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - wall0).count();
        hooks.on_progress(progress_of(w, phase, t_cap_, std::max(last_break, std::max(r.first_contact, 0.0)) + t_quiet_,
                                      wall));
      }
    }
  }
  if (w.steps % sample_every != 0) record();
  finish_result(r, w);
  if (hooks.on_final) hooks.on_final(take_snapshot(w));
  r.wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  return r;
}

}  // namespace fragsim
