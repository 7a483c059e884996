#pragma once
// Scaling relations of percolation-like transitions (STUDY.md section 4):
//   sigma = (tau - 2) / beta = (3 - tau) / gamma = 1 / (beta + gamma)
//   gamma = (3 - tau) beta / (tau - 2),   beta = gamma (tau - 2) / (3 - tau)
//   tau   = 2 + beta / (beta + gamma)
//   alpha = 2 - (tau - 1) / sigma = 2 - (2 beta + gamma)
// From each pair of measured exponents the third exponent, sigma and alpha are derived
// with first-order (linear) error propagation, the two inputs taken as independent:
// se_f^2 = (df/da)^2 se_a^2 + (df/db)^2 se_b^2.
#include <array>
#include <limits>

namespace fragsim::analysis {

/// A value with its standard error (NaN when unknown).
struct Value {
  double value = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();
};

/// Which pair of measured exponents a row starts from.
enum class ExponentPair { tau_beta, tau_gamma, beta_gamma };

/// "tau, beta", "tau, gamma" or "beta, gamma".
const char* pair_name(ExponentPair p);
/// The exponent a pair derives: "gamma", "beta" or "tau".
const char* derived_name(ExponentPair p);

struct ScalingRow {
  ExponentPair pair = ExponentPair::tau_beta;
  Value tau, beta, gamma;   ///< the two inputs as given, the third derived
  Value sigma, alpha;       ///< derived
  Value measured;           ///< the measured value of the derived exponent (from the table's inputs)
  /// (derived - measured) / sqrt(se_derived^2 + se_measured^2); NaN when an error is unknown.
  double deviation = std::numeric_limits<double>::quiet_NaN();
  /// The derived exponent of this row (gamma, beta or tau).
  const Value& derived() const;
};

/// One row from a pair of measured exponents (a, b in the order of the pair's name).
ScalingRow derive(ExponentPair pair, Value a, Value b);

/// The table of STUDY.md section 4: rows (tau, beta), (tau, gamma), (beta, gamma).
struct ScalingTable {
  Value tau, beta, gamma;               ///< the measured exponents
  std::array<ScalingRow, 3> rows;
};
ScalingTable scaling_table(Value tau, Value beta, Value gamma);

}  // namespace fragsim::analysis
