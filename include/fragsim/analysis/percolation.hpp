#pragma once
// The check of the study's analysis on a model whose exponents are known exactly: bond
// percolation on L x L square lattices (docs/STUDY.md section 7), analysed by the same
// code as a study, next to the exact 2-d values.
#include <cstdint>
#include <string>
#include <vector>

namespace fragsim {

/// One measured quantity beside its reference value.
struct PercolationCheckRow {
  std::string name;            ///< "p_c", "tau", "beta", "gamma", "sigma", "mu3/mu2", "mu5/mu2"
  double measured = 0.0, error = 0.0;
  double reference = 0.0;      ///< the exact value, or gap scaling's prediction for the moment slopes
  bool exact = true;           ///< false: `reference` is gap scaling's prediction from the exact tau
};

struct PercolationCheck {
  int L = 0, realisations = 0;
  std::size_t n_p = 0;                    ///< values of p, about p_c = 1/2
  std::vector<PercolationCheckRow> rows;
};

/// Runs `realisations` lattices of side `L` (sites) at each of 23 values of p about
/// p_c = 1/2 and analyses them. Finite L biases beta, gamma and the moment slopes low.
PercolationCheck percolation_check(int L, int realisations, std::uint64_t seed);

/// The 23 values of p of percolation_check.
std::vector<double> percolation_check_p();

}  // namespace fragsim
