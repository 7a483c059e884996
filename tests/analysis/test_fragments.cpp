// Fragments: union-find on hand-made graphs (MODEL.md section 8).
#include <gtest/gtest.h>

#include <vector>

#include "analysis/fragments.hpp"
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

}  // namespace
}  // namespace fragsim
