// Fragments: union-find on hand-made graphs (MODEL.md section 8).
#include <gtest/gtest.h>

#include <vector>

#include "run/snapshot.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

TEST(UnionFind, ComponentsOfHandMadeGraphs) {
  // 0-1-2   3-4   5   6-7-8-6 (a cycle)
  const std::vector<std::uint32_t> ei = {0, 1, 3, 6, 7, 8};
  const std::vector<std::uint32_t> ej = {1, 2, 4, 7, 8, 6};
  const Components c = connected_components(9, ei, ej);
  EXPECT_EQ(c.count, 4u);
  EXPECT_EQ(c.label[0], c.label[1]);
  EXPECT_EQ(c.label[1], c.label[2]);
  EXPECT_EQ(c.label[3], c.label[4]);
  EXPECT_NE(c.label[2], c.label[3]);
  EXPECT_NE(c.label[5], c.label[4]);
  EXPECT_EQ(c.label[6], c.label[8]);
  // Labels follow the smallest node of each component.
  EXPECT_EQ(c.label[0], 0);
  EXPECT_EQ(c.label[3], 1);
  EXPECT_EQ(c.label[5], 2);
  EXPECT_EQ(c.label[6], 3);
}

TEST(UnionFind, NoEdgesMeansSingletons) {
  const Components c = connected_components(5, {}, {});
  EXPECT_EQ(c.count, 5u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(c.label[k], k);
}

TEST(UnionFind, LongChainIsOneComponent) {
  std::vector<std::uint32_t> ei, ej;
  for (std::uint32_t k = 0; k + 1 < 10000; ++k) {
    ei.push_back(k + 1);  // reversed order to exercise union by size
    ej.push_back(k);
  }
  EXPECT_EQ(connected_components(10000, ei, ej).count, 1u);
}

TEST(Fragments, RankedByMassAndMassesSum) {
  // Two rows of squares, the second with its middle beam removed by breaking.
  const BodyGeometry a = scenes::square_row(5), b = scenes::square_row(3);
  const BodyPlacement p[] = {{&a, {0, 0}, {1, 0}}, {&b, {0, 5}, {-1, 0}}};
  World w(p, MaterialDef{});
  w.poly.x[0] -= 0.1;  // beam 0 of body A stretched 10 %: breaks, leaving {0} and {1..4}
  w.compute_forces();
  const FragmentSet f = find_fragments(w);
  ASSERT_EQ(f.fragments.size(), 3u);
  EXPECT_EQ(f.fragments[0].polygons, 4u);  // {1,2,3,4} of A
  EXPECT_EQ(f.fragments[0].body, 0);
  EXPECT_EQ(f.fragments[1].polygons, 3u);  // B
  EXPECT_EQ(f.fragments[1].body, 1);
  EXPECT_EQ(f.fragments[2].polygons, 1u);
  EXPECT_EQ(f.of_polygon[0], 2);
  EXPECT_EQ(f.of_polygon[5], 1);
  double m = 0.0;
  for (const Fragment& g : f.fragments) m += g.mass;
  EXPECT_DOUBLE_EQ(m, w.mass_per_body[0] + w.mass_per_body[1]);
  EXPECT_NEAR(f.fragments[1].vx, -1.0, 1e-12);
}

TEST(Fragments, CentreOfMassVelocityAndEnergiesByHand) {
  // Three 0.7 x 0.5 cm cells (rho = 2.5, h = 0.3: m = 0.2625 g, J = 0.0161875 g cm^2 each)
  // placed at (2, -1): centroids (2.35, -0.75), (3.05, -0.75), (3.75, -0.75). Cell 2 pulled
  // out by 0.05 cm (eps = 7 %) breaks beam 1; fragments {0, 1} and {2}.
  const BodyGeometry row = scenes::rect_row(3, 0.7, 0.5);
  const BodyPlacement p[] = {{&row, {2.0, -1.0}, {0, 0}}};
  World w(p, scenes::scaled_material());
  w.poly.x[2] += 0.05;
  w.poly.vx = {1.0, 3.0, 5.0};
  w.poly.vy = {2.0, -1.0, 0.0};
  w.poly.w = {3.0, -1.0, 0.5};
  w.compute_forces();
  ASSERT_EQ(w.breaks.size(), 1u);
  const FragmentSet f = find_fragments(w);
  ASSERT_EQ(f.fragments.size(), 2u);
  const double m = 0.2625, J = 0.0161875;
  // {0, 1}: M = 0.525 g at (2.7, -0.75), V = (2, 0.5) cm/s.
  const Fragment& a = f.fragments[0];
  EXPECT_EQ(a.polygons, 2u);
  EXPECT_NEAR(a.mass, 0.525, 1e-14);
  EXPECT_NEAR(a.cx, 2.7, 1e-13);
  EXPECT_NEAR(a.cy, -0.75, 1e-13);
  EXPECT_NEAR(a.vx, 2.0, 1e-13);
  EXPECT_NEAR(a.vy, 0.5, 1e-13);
  // K = sum m v^2 / 2 + J w^2 / 2 = m (1 + 4 + 9 + 1) / 2 + J (9 + 1) / 2 = 2.0496875 erg.
  EXPECT_NEAR(a.kinetic, 0.5 * m * 15.0 + 0.5 * J * 10.0, 1e-13);
  EXPECT_NEAR(a.K_trans(), 0.5 * 0.525 * 4.25, 1e-13);
  // About the centre of mass: r = (-+0.35, 0), relative velocities (-1, 1.5) and (1, -1.5):
  // L = m (-0.525 - 0.525) + J (3 - 1) = -0.24325, I = 2 m 0.35^2 + 2 J = 0.0966875;
  // spin = L / I, K_rot = L^2 / (2 I).
  const double L = m * (-1.05) + J * 2.0, I = 2.0 * m * 0.1225 + 2.0 * J;
  EXPECT_NEAR(a.spin, L / I, 1e-12);
  EXPECT_NEAR(a.K_rot, L * L / (2.0 * I), 1e-12);
  EXPECT_GT(a.K_internal(), 0.0);
  // {2}: one cell at (3.8, -0.75), V = (5, 0); K = m 25 / 2 + J 0.25 / 2; spin = its own w.
  const Fragment& b = f.fragments[1];
  EXPECT_EQ(b.polygons, 1u);
  EXPECT_NEAR(b.mass, m, 1e-14);
  EXPECT_NEAR(b.cx, 3.8, 1e-13);
  EXPECT_NEAR(b.cy, -0.75, 1e-13);
  EXPECT_NEAR(b.kinetic, 0.5 * m * 25.0 + 0.5 * J * 0.25, 1e-13);
  EXPECT_NEAR(b.spin, 0.5, 1e-12);
  EXPECT_NEAR(b.K_rot, 0.5 * J * 0.25, 1e-13);
  EXPECT_NEAR(b.K_internal(), 0.0, 1e-13);
  EXPECT_EQ(f.of_polygon[0], 0);
  EXPECT_EQ(f.of_polygon[1], 0);
  EXPECT_EQ(f.of_polygon[2], 1);
}

}  // namespace
}  // namespace fragsim
