// Bond percolation on finite square lattices (STUDY.md section 7); see percolation.hpp.
#include "analysis/percolation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "analysis/fragments.hpp"  // UnionFind (header-only)
#include "analysis/scaling.hpp"
#include "analysis/stats.hpp"
#include "base/random.hpp"
#include "fragsim/analysis/percolation.hpp"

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

namespace fragsim {

std::vector<double> percolation_check_p() {
  std::vector<double> p;
  for (double d : {0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.055, 0.075, 0.1, 0.13, 0.17}) {
    p.push_back(0.5 + d);
    if (d > 0.0) p.push_back(0.5 - d);
  }
  return p;
}

PercolationCheck percolation_check(int L, int realisations, std::uint64_t seed) {
  namespace an = analysis;
  an::PercolationStudy st;
  st.L = L;
  st.realisations = realisations;
  st.seed = seed;
  st.p = percolation_check_p();
  const an::SeriesAnalysis a = an::analyse(an::percolation_series(st));
  using X = an::PercolationExact;
  auto err = [](const an::ExponentFit& f) { return std::isfinite(f.boot_sd) ? f.boot_sd : f.se; };
  const an::ScalingTable t = an::scaling_table({a.tau.value, a.tau.se}, {a.beta.value, err(a.beta)},
                                               {a.gamma.value, err(a.gamma)});
  PercolationCheck c;
  c.L = L;
  c.realisations = realisations;
  c.n_p = st.p.size();
  c.rows = {
      {"p_c", 1.0 - a.eta_c, a.eta_c_M2M1.boot_sd, X::p_c, true},
      {"tau", a.tau.value, a.tau.se, X::tau, true},
      {"beta", a.beta.value, err(a.beta), X::beta, true},
      {"gamma", a.gamma.value, err(a.gamma), X::gamma, true},
      {"sigma", t.rows[2].sigma.value, t.rows[2].sigma.se, X::sigma, true},
      {"mu3/mu2", a.scatter3.fit.value, err(a.scatter3.fit), (4.0 - X::tau) / (3.0 - X::tau), false},
      {"mu5/mu2", a.scatter5.fit.value, err(a.scatter5.fit), (6.0 - X::tau) / (3.0 - X::tau), false},
  };
  return c;
}

}  // namespace fragsim
