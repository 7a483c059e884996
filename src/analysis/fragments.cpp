#include "analysis/fragments.hpp"

#include <algorithm>

#include "dynamics/world.hpp"

namespace fragsim {

Components connected_components(std::size_t n, std::span<const std::uint32_t> ei,
                                 std::span<const std::uint32_t> ej) {
  UnionFind uf(n);
  for (std::size_t e = 0; e < ei.size(); ++e) uf.unite(ei[e], ej[e]);
  Components c;
  c.label.assign(n, -1);
  std::vector<std::int32_t> root_label(n, -1);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t r = uf.find(k);
    if (root_label[r] < 0) root_label[r] = static_cast<std::int32_t>(c.count++);
    c.label[k] = root_label[r];
  }
  return c;
}

FragmentSet find_fragments(const World& w) {
  const Polygons& P = w.poly;
  const Components comp = connected_components(P.size(), w.beams.i, w.beams.j);
  std::vector<Fragment> f(comp.count);
  for (std::size_t k = 0; k < P.size(); ++k) {
    Fragment& g = f[comp.label[k]];
    const double m = P.m[k];
    g.body = P.body[k];
    g.mass += m;
    ++g.polygons;
    g.cx += m * P.x[k];
    g.cy += m * P.y[k];
    g.vx += m * P.vx[k];
    g.vy += m * P.vy[k];
    g.kinetic += 0.5 * (m * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k]);
  }
  for (Fragment& g : f) {
    g.cx /= g.mass;
    g.cy /= g.mass;
    g.vx /= g.mass;
    g.vy /= g.mass;
  }
  // Labels follow the smallest polygon index, so a stable sort by mass breaks ties by it.
  std::vector<std::int32_t> order(comp.count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return f[a].mass > f[b].mass; });
  std::vector<std::int32_t> rank(comp.count);
  FragmentSet out;
  out.fragments.reserve(comp.count);
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = static_cast<std::int32_t>(r);
    out.fragments.push_back(f[order[r]]);
  }
  out.of_polygon.resize(P.size());
  for (std::size_t k = 0; k < P.size(); ++k) out.of_polygon[k] = rank[comp.label[k]];
  return out;
}

}  // namespace fragsim
