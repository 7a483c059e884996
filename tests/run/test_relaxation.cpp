// The relaxation phase of MODEL.md section 7 (revision 2): the internal damping of every
// fragment leaves its rigid motion alone, takes exactly the kinetic energy it removes into
// E_diss, and brings a vibrating body to rest within the documented time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/fragments.hpp"
#include "base/random.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

/// Two unbreakable discs far apart (R = 5 cm and 3 cm), each with its own drift, spin and
/// random vibration; group k is disc k.
struct TwoBodies {
  BodyGeometry a = make_disc(LatticeDef{}, 5.0, 3, static_cast<std::uint64_t>(Stream::lattice_body_A));
  BodyGeometry b = make_disc(LatticeDef{}, 3.0, 4, static_cast<std::uint64_t>(Stream::lattice_body_B));
  std::unique_ptr<World> w;
  std::vector<std::int32_t> label;

  explicit TwoBodies(double vibration) {
    const BodyPlacement p[] = {{&a, {-20.0, 3.0}, {0.0, 0.0}}, {&b, {25.0, -4.0}, {0.0, 0.0}}};
    w = std::make_unique<World>(p, scenes::unbreakable());
    w->set_dt(0.1 * w->dt_estimate());
    Polygons& P = w->poly;
    Rng rng(8, Stream::test_velocities);
    for (std::size_t k = 0; k < P.size(); ++k) {
      const bool first = P.body[k] == 0;
      // Rigid motion of the disc: drift plus spin about its own centre.
      const double cx = first ? -20.0 : 25.0, cy = first ? 3.0 : -4.0;
      const double vx = first ? 120.0 : -40.0, vy = first ? -30.0 : 75.0, om = first ? 9.0 : -14.0;
      P.vx[k] = vx - om * (P.y[k] - cy) + vibration * rng.uniform(-1.0, 1.0);
      P.vy[k] = vy + om * (P.x[k] - cx) + vibration * rng.uniform(-1.0, 1.0);
      P.w[k] = om + vibration * rng.uniform(-1.0, 1.0);
      label.push_back(first ? 0 : 1);
    }
    w->compute_forces();
  }
};

/// Momentum and angular momentum (about the origin) of the polygons of group g.
scenes::Momenta group_momenta(const World& w, const std::vector<std::int32_t>& label, std::int32_t g) {
  return scenes::momenta(w, [&](std::size_t k) { return label[k] == g; });
}

TEST(Relaxation, DampingKeepsEveryFragmentsMomentumAndAngularMomentum) {
  // Spinning, translating, vibrating bodies: after many strong damping steps interleaved
  // with dynamics, each body's momentum and angular momentum are what they were.
  TwoBodies s(40.0);
  World& w = *s.w;
  const scenes::Momenta a0 = group_momenta(w, s.label, 0), b0 = group_momenta(w, s.label, 1);
  const double K0 = w.kinetic_energy();
  for (int step = 0; step < 300; ++step) {
    w.step();
    w.damp_internal(s.label, 2, 0.9);
  }
  for (const auto& [g, m0] : {std::pair{0, a0}, std::pair{1, b0}}) {
    const scenes::Momenta m1 = group_momenta(w, s.label, g);
    EXPECT_NEAR(m1.px, m0.px, 1e-10 * m0.scale_p) << g;
    EXPECT_NEAR(m1.py, m0.py, 1e-10 * m0.scale_p) << g;
    EXPECT_NEAR(m1.L, m0.L, 1e-10 * m0.scale_L) << g;
  }
  EXPECT_GT(w.E_diss_relax, 0.0);
  EXPECT_LT(w.kinetic_energy(), K0);
}

TEST(Relaxation, RigidMotionIsNotDamped) {
  // No vibration: every polygon moves with its body's rigid motion, so nothing is taken.
  TwoBodies s(0.0);
  World& w = *s.w;
  const double K0 = w.kinetic_energy();
  w.damp_internal(s.label, 2, 0.5);
  EXPECT_NEAR(w.kinetic_energy(), K0, 1e-12 * K0);
  EXPECT_LT(std::fabs(w.E_diss_relax), 1e-12 * K0);
}

TEST(Relaxation, EdissEqualsTheWorkOfTheDamping) {
  // The energy the damping takes is exactly the kinetic energy it removes, and with the
  // dynamics in between the ledger K + U + E_diss stays at its start to the integrator's
  // error (a damping step that lost or made energy would show here).
  TwoBodies s(40.0);
  World& w = *s.w;
  const double K_before = w.kinetic_energy();
  w.damp_internal(s.label, 2, 0.7);
  EXPECT_NEAR(K_before - w.kinetic_energy(), w.E_diss_relax, 1e-12 * K_before);
  EXPECT_GT(w.E_diss_relax, 1e-3 * K_before);
  const double E0 = scenes::total_energy(w);
  double worst = 0.0;
  for (int step = 0; step < 2000; ++step) {
    w.step();
    w.damp_internal(s.label, 2, 0.995);
    worst = std::max(worst, std::fabs(scenes::total_energy(w) - E0));
  }
  EXPECT_GT(w.E_diss_relax, 0.2 * (E0 - w.kinetic_energy()));
  EXPECT_LT(worst, 1e-4 * E0);
}

TEST(Relaxation, VibratingR10BodyComesToRestWithinThreeWaveCrossings) {
  // A vibrating R = 10 cm disc, damped at the default rate gamma = 2 c / R with the exact
  // decay exp(-gamma dt) per step: its stored elastic energy falls below 1e-3 of its value
  // at the start of the damping within 3 wave crossings 2R/c (docs/MATERIAL.md).
  const BodyGeometry g = make_disc(LatticeDef{}, 10.0, 5, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const BodyPlacement p[] = {{&g, {0.0, 0.0}, {0.0, 0.0}}};
  const MaterialDef mat = scenes::unbreakable();
  World w(p, mat);
  w.set_dt(0.1 * w.dt_estimate());
  scenes::randomise_velocities(w, 30.0, 30.0, 6, 50.0, 20.0, 4.0);
  w.compute_forces();
  for (int step = 0; step < 500; ++step) w.step();  // let the vibration spread into the beams
  const double c = std::sqrt(mat.Y_b / mat.rho), R = 10.0;
  const double wave_time = 2.0 * R / c, gamma = 2.0 * c / R;
  const std::vector<std::int32_t> one(w.poly.size(), 0);
  const double U0 = w.U_beams + w.U_contacts;
  ASSERT_GT(U0, 0.0);
  const double factor = std::exp(-gamma * w.dt);
  double t = 0.0;
  while (w.U_beams + w.U_contacts >= 1e-3 * U0 && t < 10.0 * wave_time) {
    w.step();
    w.damp_internal(one, 1, factor);
    t += w.dt;
  }
  std::printf("[relaxation] R = 10 cm: stored energy below 1e-3 of its start after %.2f wave crossings\n",
              t / wave_time);
  EXPECT_LT(t, 3.0 * wave_time);
  EXPECT_GT(t, 0.1 * wave_time);  // it does take time: the damping is a rate, not a reset
}

}  // namespace
}  // namespace fragsim
