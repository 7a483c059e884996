#pragma once
// Bond percolation on finite L x L square lattices with open boundaries: the system
// whose answers are known (STUDY.md section 7), mapped onto the analysis of stats.hpp.
//
// Mapping. In fragmentation a large control value eta means small pieces; in bond
// percolation a large bond probability p means one large cluster. The control
// variable of a percolation event is therefore x = 1 - p:
//   x < x_c = 1 - p_c  <->  eta < eta_c (a large piece survives; order parameter
//                          M_max / M_tot = P_infinity ~ (x_c - x)^beta),
//   x > x_c            <->  eta > eta_c (only small pieces; M_2 / M_1 ~ (x - x_c)^-gamma).
// Clusters are the pieces, their numbers of sites the masses (mass quantum 1), and all
// belong to one body (id 0), so the moments exclude only the largest cluster. A site
// without any bond is a cluster of size 1. There is no energy: E_0 = E_R = NaN, so
// eta_c comes from the maximum of < M_2 / M_1 > (CriticalFrom::M2M1).
// Exact two-dimensional values: tau = 187/91, beta = 5/36, gamma = 43/18,
// sigma = 36/91, p_c = 1/2.
#include <cstdint>
#include <vector>

#include "analysis/stats.hpp"

namespace fragsim::analysis {

/// Random stream of the bonds: Rng(seed, Stream(201), index), stream id 201 =
/// percolation (reserved here; see base/random.hpp for the others).
inline constexpr std::uint64_t kPercolationStream = 201;

/// Sizes (numbers of sites) of the clusters of one realisation, largest first.
/// Every bond (L (L - 1) horizontal, then L (L - 1) vertical) is present with
/// probability p, drawn from Rng(seed, Stream(201), index).
std::vector<std::uint32_t> bond_percolation_clusters(int L, double p, std::uint64_t seed, std::uint64_t index);

/// The realisation as an analysis event: R = L, point = point, eta = 1 - p,
/// M_tot = L^2, every cluster a piece of body 0.
Event percolation_event(int L, double p, int point, std::uint64_t seed, std::uint64_t index);

struct PercolationStudy {
  int L = 128;
  std::vector<double> p;            ///< bond probabilities (one grid point each)
  int realisations = 100;           ///< per p
  std::uint64_t seed = 1;
};
/// All realisations of a study as one series (mass quantum 1). Realisation r at p[i]
/// uses the stream index i * 2^32 + r.
Series percolation_series(const PercolationStudy& st);

/// Exact two-dimensional exponents and threshold.
struct PercolationExact {
  static constexpr double tau = 187.0 / 91.0;
  static constexpr double beta = 5.0 / 36.0;
  static constexpr double gamma = 43.0 / 18.0;
  static constexpr double sigma = 36.0 / 91.0;
  static constexpr double p_c = 0.5;
};

}  // namespace fragsim::analysis
