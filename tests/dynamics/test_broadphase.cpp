// The broad phase finds exactly the pairs whose bounding circles overlap, and the
// near-pair list with its skin misses no overlapping pair as the state moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "run/world_access.hpp"
#include "base/random.hpp"
#include "dynamics/broadphase.hpp"
#include "dynamics/overlap.hpp"
#include "dynamics/world.hpp"
#include "fragsim/run/run.hpp"

namespace fragsim {
namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

TEST(BroadPhase, FindsExactlyTheOverlappingCircles) {
  Rng rng(3, Stream::test_velocities);
  const std::size_t n = 3000;
  std::vector<double> x(n), y(n), r(n);
  for (std::size_t k = 0; k < n; ++k) {
    // A dense blob plus points scattered far away (hash collisions of distant cells).
    const bool far = k % 10 == 0;
    x[k] = far ? rng.uniform(-1e4, 1e4) : rng.uniform(-30, 30);
    y[k] = far ? rng.uniform(-1e4, 1e4) : rng.uniform(-30, 30);
    r[k] = rng.uniform(0.2, 1.0);
  }
  BroadPhase bp;
  bp.init(n, 1.0);
  bp.build(x.data(), y.data(), n);
  PairSet found;
  bp.for_each_candidate(x.data(), y.data(), r.data(), [&](std::uint32_t i, std::uint32_t j) {
    EXPECT_LT(i, j);
    EXPECT_TRUE(found.emplace(i, j).second) << "pair reported twice";
  });
  PairSet brute;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], rr = r[i] + r[j];
      if (dx * dx + dy * dy < rr * rr) brute.emplace(i, j);
    }
  }
  EXPECT_GT(brute.size(), 1000u);
  EXPECT_EQ(found, brute);
}

TEST(NearPairList, ContactsEqualBruteForceThroughoutACollision) {
  RunConfig c;
  c.collision.R_A = 4.0;
  c.collision.v0 = 2000.0;
  Simulation col(c);
  World& w = world_of(col);
  w.compute_forces();
  const Polygons& P = w.poly;
  for (int check = 0; check < 6; ++check) {
    for (int s = 0; s < 400; ++s) w.step();
    PairSet brute;
    for (std::uint32_t i = 0; i < P.size(); ++i) {
      for (std::uint32_t j = i + 1; j < P.size(); ++j) {
        Overlap ov;
        const auto bi = P.vbeg[i], bj = P.vbeg[j];
        if (convex_overlap(P.wx.data() + bi, P.wy.data() + bi, static_cast<int>(P.vbeg[i + 1] - bi), P.x[i], P.y[i],
                           P.wx.data() + bj, P.wy.data() + bj, static_cast<int>(P.vbeg[j + 1] - bj), P.x[j], P.y[j],
                           ov)) {
          brute.emplace(i, j);
        }
      }
    }
    const PairSet listed(w.contacts.begin(), w.contacts.end());
    EXPECT_EQ(listed, brute) << "after " << w.steps << " steps";
  }
  EXPECT_GT(w.near_list_builds, 1u);  // the list was rebuilt as the discs moved
}

}  // namespace
}  // namespace fragsim
