// Bond percolation on finite square lattices (STUDY.md section 7); see percolation.hpp.
#include "analysis/percolation.hpp"

#include <algorithm>
#include <functional>

#include "analysis/fragments.hpp"  // UnionFind (header-only)
#include "base/random.hpp"

namespace fragsim::analysis {

std::vector<std::uint32_t> bond_percolation_clusters(int L, double p, std::uint64_t seed, std::uint64_t index) {
  const auto n = static_cast<std::uint32_t>(L);
  UnionFind uf(static_cast<std::size_t>(n) * n);
  // Stream id 201 = percolation bonds.
  Rng rng(seed, static_cast<Stream>(kPercolationStream), index);
  for (std::uint32_t y = 0; y < n; ++y) {  // horizontal bonds (x, y) - (x + 1, y)
    for (std::uint32_t x = 0; x + 1 < n; ++x) {
      if (rng.uniform() < p) uf.unite(y * n + x, y * n + x + 1);
    }
  }
  for (std::uint32_t y = 0; y + 1 < n; ++y) {  // vertical bonds (x, y) - (x, y + 1)
    for (std::uint32_t x = 0; x < n; ++x) {
      if (rng.uniform() < p) uf.unite(y * n + x, (y + 1) * n + x);
    }
  }
  std::vector<std::uint32_t> size(static_cast<std::size_t>(n) * n, 0);
  for (std::uint32_t s = 0; s < n * n; ++s) ++size[uf.find(s)];
  std::vector<std::uint32_t> out;
  for (std::uint32_t c : size) {
    if (c > 0) out.push_back(c);
  }
  std::sort(out.begin(), out.end(), std::greater<>());
  return out;
}

Event percolation_event(int L, double p, int point, std::uint64_t seed, std::uint64_t index) {
  Event e;
  e.R = L;
  e.point = point;
  e.eta = 1.0 - p;
  e.M_tot = static_cast<double>(L) * L;
  e.unit_mass = 1.0;  // one site
  const std::vector<std::uint32_t> c = bond_percolation_clusters(L, p, seed, index);
  e.fragments.reserve(c.size());
  for (std::uint32_t s : c) e.fragments.push_back(Piece{0, static_cast<double>(s)});
  return e;
}

Series percolation_series(const PercolationStudy& st) {
  SeriesBuilder b(1.0);
  for (std::size_t i = 0; i < st.p.size(); ++i) {
    for (int r = 0; r < st.realisations; ++r) {
      const std::uint64_t index = (static_cast<std::uint64_t>(i) << 32) + static_cast<std::uint64_t>(r);
      b.add(percolation_event(st.L, st.p[i], static_cast<int>(i), st.seed, index));
    }
  }
  std::vector<Series> s = b.finish();
  return s.empty() ? Series{} : std::move(s.front());
}

}  // namespace fragsim::analysis
