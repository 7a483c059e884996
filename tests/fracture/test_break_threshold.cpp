// The breaking rule at its edge (MODEL.md section 3): a beam breaks when p >= 1, so a
// load of exactly 1 breaks it and a load just below 1 does not.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

// Two unit squares (centroids 0.5 and 1.5 cm apart by L0 = 1 cm), t_eps = 0.5. Moving the
// second square by s gives eps = s exactly (all numbers are dyadic), so p = (2 s)^2.
World pulled_pair(double s) {
  static const BodyGeometry row = scenes::square_row(2);
  MaterialDef m;
  m.t_eps = 0.5;
  m.t_theta_deg = 1e9;
  const BodyPlacement p[] = {{&row, {0, 0}, {0, 0}}};
  World w(p, m);
  w.set_dt(1e-8);
  w.poly.x[1] += s;
  return w;
}

TEST(BreakThreshold, LoadOfExactlyOneBreaksAndJustBelowDoesNot) {
  World at = pulled_pair(0.5);
  ASSERT_EQ(at.rule.load(0.5, 0.0, 0.0), 1.0);  // the state really is on the threshold
  at.compute_forces();
  EXPECT_EQ(at.breaks.size(), 1u) << "p = 1 must break the beam (p >= 1)";

  World below = pulled_pair(0.5 - std::ldexp(1.0, -40));  // p = (1 - 2^-39)^2 < 1, exactly representable
  below.compute_forces();
  EXPECT_TRUE(below.breaks.empty());
}

}  // namespace
}  // namespace fragsim
