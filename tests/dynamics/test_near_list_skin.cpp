// The near-pair list stays complete between rebuilds (MODEL.md section 4; World::broad_phase):
// it holds every pair within r_i + r_j + skin when built, and is rebuilt once any polygon
// has moved skin / 2, so two polygons closing on each other can close at most one skin
// before the list is renewed. The hardest case for that rule: two squares turned by 45
// degrees, approaching corner to corner along x, where the bounding circles (r = a / sqrt 2)
// touch exactly where the polygons do, so the circles give no margin beyond the skin.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dynamics/overlap.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

bool overlap_now(const World& w) {
  const Polygons& P = w.poly;
  Overlap ov;
  const std::uint32_t b0 = P.vbeg[0], b1 = P.vbeg[1];
  return convex_overlap(P.wx.data() + b0, P.wy.data() + b0, static_cast<int>(P.vbeg[1] - b0), P.x[0], P.y[0],
                        P.wx.data() + b1, P.wy.data() + b1, static_cast<int>(P.vbeg[2] - b1), P.x[1], P.y[1], ov);
}

TEST(NearPairList, CornerToCornerApproachIsNeverMissed) {
  static const BodyGeometry square = scenes::square_row(1);
  const double r = std::sqrt(0.5);  // circumradius of the unit square
  int cases_that_touch = 0;
  // Initial gaps between the corners from 0 to 4 tenths of the cell size: the skin is a
  // tenth of the mean polygon size (World::skin), so gaps of one to two skins are among them.
  for (int g = 0; g <= 40; ++g) {
    const double gap = 0.01 * g;
    const double v = 100.0;  // cm/s each, towards each other
    const BodyPlacement p[] = {{&square, {0.0, 0.0}, {v, 0.0}}, {&square, {2.0 * r + gap, 0.0}, {-v, 0.0}}};
    World w(p, scenes::unbreakable());
    w.poly.phi[0] = w.poly.phi[1] = 0.25 * std::numbers::pi;  // corners along +-x
    w.set_dt(1e-5);  // each polygon moves 1e-3 cm per step: 1 % of the skin
    w.compute_forces();
    bool touched = false;
    for (int step = 0; step < 400 && !touched; ++step) {
      w.step();
      if (overlap_now(w)) {
        touched = true;
        // The first step with an overlap must also be a step with a contact.
        EXPECT_EQ(w.contacts.size(), 1u) << "initial gap " << gap << " cm, step " << step;
      }
    }
    cases_that_touch += touched;
  }
  EXPECT_EQ(cases_that_touch, 41) << "every case must reach contact within the 400 steps";
}

}  // namespace
}  // namespace fragsim
