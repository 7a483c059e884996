#include "analysis/fragments.hpp"

#include <algorithm>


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

FragmentSet find_fragments(const PolygonsView& P) {
  const Components comp = connected_components(P.m.size(), P.beam_i, P.beam_j);
  std::vector<Fragment> f(comp.count);
  for (std::size_t k = 0; k < P.m.size(); ++k) {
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
  // Angular momentum and moment of inertia about each centre of mass: the rigid part
  // of the rotation.
  std::vector<double> L(comp.count, 0.0), I(comp.count, 0.0);
  for (std::size_t k = 0; k < P.m.size(); ++k) {
    const std::int32_t c = comp.label[k];
    const Fragment& g = f[c];
    const double m = P.m[k], rx = P.x[k] - g.cx, ry = P.y[k] - g.cy;
    L[c] += m * (rx * (P.vy[k] - g.vy) - ry * (P.vx[k] - g.vx)) + P.J[k] * P.w[k];
    I[c] += m * (rx * rx + ry * ry) + P.J[k];
  }
  for (std::uint32_t c = 0; c < comp.count; ++c) {
    f[c].spin = I[c] > 0.0 ? L[c] / I[c] : 0.0;
    f[c].K_rot = I[c] > 0.0 ? 0.5 * L[c] * L[c] / I[c] : 0.0;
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
  out.of_polygon.resize(P.m.size());
  for (std::size_t k = 0; k < P.m.size(); ++k) out.of_polygon[k] = rank[comp.label[k]];
  return out;
}

}  // namespace fragsim
