// Scaling relations with first-order error propagation; see scaling.hpp.
#include "analysis/scaling.hpp"

#include <cmath>

namespace fragsim::analysis {

namespace {

/// f with df/da and df/db: se = sqrt((df/da se_a)^2 + (df/db se_b)^2).
Value propagate(double f, double dfa, double dfb, Value a, Value b) {
  return Value{f, std::sqrt(dfa * dfa * a.se * a.se + dfb * dfb * b.se * b.se)};
}

}  // namespace

const char* pair_name(ExponentPair p) {
  switch (p) {
    case ExponentPair::tau_beta: return "tau, beta";
    case ExponentPair::tau_gamma: return "tau, gamma";
    case ExponentPair::beta_gamma: return "beta, gamma";
  }
  return "";
}

const char* derived_name(ExponentPair p) {
  switch (p) {
    case ExponentPair::tau_beta: return "gamma";
    case ExponentPair::tau_gamma: return "beta";
    case ExponentPair::beta_gamma: return "tau";
  }
  return "";
}

const Value& ScalingRow::derived() const {
  switch (pair) {
    case ExponentPair::tau_beta: return gamma;
    case ExponentPair::tau_gamma: return beta;
    case ExponentPair::beta_gamma: return tau;
  }
  return tau;
}

ScalingRow derive(ExponentPair pair, Value a, Value b) {
  ScalingRow r;
  r.pair = pair;
  switch (pair) {
    case ExponentPair::tau_beta: {
      const double tau = a.value, beta = b.value, d = tau - 2.0, u = 3.0 - tau;
      r.tau = a;
      r.beta = b;
      // sigma = (tau - 2) / beta
      r.sigma = propagate(d / beta, 1.0 / beta, -d / (beta * beta), a, b);
      // gamma = (3 - tau) beta / (tau - 2); d/dtau = -beta / (tau - 2)^2
      r.gamma = propagate(u * beta / d, -beta / (d * d), u / d, a, b);
      // alpha = 2 - (tau - 1) beta / (tau - 2); d/dtau = beta / (tau - 2)^2
      r.alpha = propagate(2.0 - (tau - 1.0) * beta / d, beta / (d * d), -(tau - 1.0) / d, a, b);
      break;
    }
    case ExponentPair::tau_gamma: {
      const double tau = a.value, gamma = b.value, d = tau - 2.0, u = 3.0 - tau;
      r.tau = a;
      r.gamma = b;
      // sigma = (3 - tau) / gamma
      r.sigma = propagate(u / gamma, -1.0 / gamma, -u / (gamma * gamma), a, b);
      // beta = gamma (tau - 2) / (3 - tau); d/dtau = gamma / (3 - tau)^2
      r.beta = propagate(gamma * d / u, gamma / (u * u), d / u, a, b);
      // alpha = 2 - (tau - 1) gamma / (3 - tau); d/dtau = -2 gamma / (3 - tau)^2
      r.alpha = propagate(2.0 - (tau - 1.0) * gamma / u, -2.0 * gamma / (u * u), -(tau - 1.0) / u, a, b);
      break;
    }
    case ExponentPair::beta_gamma: {
      const double beta = a.value, gamma = b.value, s = beta + gamma;
      r.beta = a;
      r.gamma = b;
      // sigma = 1 / (beta + gamma)
      r.sigma = propagate(1.0 / s, -1.0 / (s * s), -1.0 / (s * s), a, b);
      // tau = 2 + beta / (beta + gamma)
      r.tau = propagate(2.0 + beta / s, gamma / (s * s), -beta / (s * s), a, b);
      // alpha = 2 - (2 beta + gamma)
      r.alpha = propagate(2.0 - (2.0 * beta + gamma), -2.0, -1.0, a, b);
      break;
    }
  }
  return r;
}

ScalingTable scaling_table(Value tau, Value beta, Value gamma) {
  ScalingTable t;
  t.tau = tau;
  t.beta = beta;
  t.gamma = gamma;
  t.rows[0] = derive(ExponentPair::tau_beta, tau, beta);
  t.rows[0].measured = gamma;
  t.rows[1] = derive(ExponentPair::tau_gamma, tau, gamma);
  t.rows[1].measured = beta;
  t.rows[2] = derive(ExponentPair::beta_gamma, beta, gamma);
  t.rows[2].measured = tau;
  for (ScalingRow& r : t.rows) {
    const Value& d = r.derived();
    r.deviation = (d.value - r.measured.value) / std::sqrt(d.se * d.se + r.measured.se * r.measured.se);
  }
  return t;
}

}  // namespace fragsim::analysis
