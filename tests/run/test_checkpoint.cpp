// A run's checkpoints (RunHooks::on_checkpoint, Simulation::run(hooks, &image)): a run resumed
// from any of its checkpoints, on a new Simulation of the same configuration, ends in the same
// state bit for bit as the run that was never stopped, with the same ledger samples, breaks,
// phase ends, fragments and snapshot times. Resumed from checkpoints all along the run: before
// the first contact, in the collision phase between breaks, and in the relaxation phase.
// Cases: breaking head-on, off-centre unequal discs with friction and damping, a wall, an
// explosion. (tests/run/resume_after_kill.py kills the command at random moments.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/base/snapshot.hpp"
#include "run/world_access.hpp"

namespace fragsim {
namespace {

double wave_speed() { return std::sqrt(MaterialDef{}.Y_b / MaterialDef{}.rho); }

template <class T>
void put_raw(std::vector<unsigned char>& out, const T* p, std::size_t n) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  out.insert(out.end(), b, b + n * sizeof(T));
}

/// The end state of the world and everything the result records (not its wall times), as bytes.
std::vector<unsigned char> outcome_bytes(const World& w, const RunResult& r) {
  std::vector<unsigned char> out;
  const Polygons& P = w.poly;
  for (const auto* v : {&P.x, &P.y, &P.phi, &P.vx, &P.vy, &P.w, &P.fx, &P.fy, &P.tq}) put_raw(out, v->data(), v->size());
  put_raw(out, w.beams.id.data(), w.beams.id.size());
  const double scalars[] = {w.E_R, w.E_diss_contact, w.E_diss_relax, w.U_beams, w.U_contacts, w.time,
                            w.wall_impulse.x, w.wall_impulse.y, r.max_rel_error, r.first_contact,
                            r.phase1.time, r.phase1.E_R, r.end.time, r.end.E_R};
  put_raw(out, scalars, std::size(scalars));
  const std::uint64_t counts[] = {w.steps, w.near_list_builds, w.contained_contacts, r.breaks_phase2, r.phase1.broken,
                                  r.phase1.fragments, r.end.broken, r.end.fragments};
  put_raw(out, counts, std::size(counts));
  for (const EnergySample& e : r.energy) put_raw(out, &e, 1);
  for (const BreakRecord& b : r.breaks) {
    const double v[] = {b.time, b.eps, b.theta_i, b.theta_j, b.U, b.x, b.y};
    put_raw(out, v, std::size(v));
    const std::uint64_t k[] = {b.step, b.beam, b.i, b.j};
    put_raw(out, k, std::size(k));
  }
  for (const Fragment& f : r.fragments) {
    const double v[] = {f.mass, f.vx, f.vy};
    put_raw(out, v, std::size(v));
  }
  out.insert(out.end(), r.phase1.rule.begin(), r.phase1.rule.end());
  out.insert(out.end(), r.end.rule.begin(), r.end.rule.end());
  return out;
}

struct Case {
  std::string name;
  RunConfig cfg;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  RunConfig head;
  head.collision.R_A = 4.0;
  head.collision.v0 = 0.04 * wave_speed();
  head.collision.seed = 5;
  head.run.snapshots = 2;
  c.push_back({"breaking head-on, to relaxation", head});
  RunConfig unequal = head;
  unequal.collision.R_B = 2.5;
  unequal.collision.b = 2.0;
  unequal.material.gamma_n = 2e4;
  unequal.material.mu = 0.3;
  c.push_back({"unequal, off-centre, damped, with friction", unequal});
  RunConfig wall = head;
  wall.setup.kind = "wall";
  c.push_back({"wall", wall});
  RunConfig boom = head;
  boom.setup.kind = "explosion";
  boom.collision.v0 = 0.1 * wave_speed();
  c.push_back({"explosion", boom});
  return c;
}

TEST(Checkpoint, ResumingFromAnyCheckpointEndsAsTheRunThatNeverStopped) {
  for (const Case& k : cases()) {
    RunConfig cfg = k.cfg;
    cfg.run.threads = 1;
    std::vector<std::string> images;
    std::vector<std::uint64_t> image_steps;
    std::vector<double> snapshot_times;
    RunHooks hooks;
    hooks.checkpoint_every = 40;
    Simulation ref(cfg);
    hooks.on_checkpoint = [&](const std::string& img) {
      images.push_back(img);
      image_steps.push_back(world_of(ref).steps);
    };
    hooks.on_snapshot = [&](const Snapshot& s) { snapshot_times.push_back(s.time); };
    const RunResult want_r = ref.run(hooks);
    const std::vector<unsigned char> want = outcome_bytes(world_of(ref), want_r);
    ASSERT_GT(want_r.breaks.size(), 0u) << k.name << ": the case must break beams";
    ASSERT_GE(images.size(), 8u) << k.name;
    for (std::size_t q = 1; q < image_steps.size(); ++q) ASSERT_EQ(image_steps[q] - image_steps[q - 1], 40u);
    // Eight checkpoints spread over the run, the first and the last among them.
    for (int m = 0; m < 8; ++m) {
      const std::size_t q = (images.size() - 1) * static_cast<std::size_t>(m) / 7;
      Simulation again(cfg);
      std::vector<double> times;
      RunHooks h2;
      h2.on_snapshot = [&](const Snapshot& s) { times.push_back(s.time); };
      const RunResult got_r = again.run(h2, &images[q]);
      const std::vector<unsigned char> got = outcome_bytes(world_of(again), got_r);
      ASSERT_EQ(got.size(), want.size()) << k.name << ", from step " << image_steps[q];
      EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size()), 0) << k.name << ", from step " << image_steps[q];
      // The snapshots after the checkpoint are those of the uninterrupted run.
      ASSERT_LE(times.size(), snapshot_times.size()) << k.name;
      for (std::size_t s = 0; s < times.size(); ++s)
        EXPECT_EQ(times[s], snapshot_times[snapshot_times.size() - times.size() + s]) << k.name;
    }
    // A phase-2 checkpoint is among those resumed (the relaxation's own state is covered).
    EXPECT_LT(want_r.phase1.time, want_r.end.time) << k.name;
  }
}

TEST(Checkpoint, AnImageOfAnotherRunOrADamagedOneIsRefused) {
  RunConfig cfg = cases()[0].cfg;
  std::string image;
  RunHooks hooks;
  hooks.checkpoint_every = 50;
  hooks.on_checkpoint = [&](const std::string& img) {
    if (image.empty()) image = img;
  };
  Simulation a(cfg);
  a.run(hooks);
  ASSERT_FALSE(image.empty());
  RunConfig bigger = cfg;
  bigger.collision.R_A = 5.0;  // other polygons
  Simulation b(bigger);
  EXPECT_THROW(b.run({}, &image), std::runtime_error);
  Simulation c(cfg);
  const std::string cut = image.substr(0, image.size() / 2);
  EXPECT_THROW(c.run({}, &cut), std::runtime_error);
  Simulation d(cfg);
  const std::string other = "not a checkpoint";
  EXPECT_THROW(d.run({}, &other), std::runtime_error);
}

}  // namespace
}  // namespace fragsim
