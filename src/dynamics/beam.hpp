#pragma once
// The beam law of MODEL.md section 2 (co-rotational, small strain, Timoshenko
// with the Euler-Bernoulli switch). One small evaluator used by the hot loop,
// the breaking rule, the ledger and the tests alike.
#include <cmath>
#include <numbers>

namespace fragsim {

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (a > std::numbers::pi || a <= -std::numbers::pi) {
    a -= two_pi * std::ceil((a - std::numbers::pi) / two_pi);
  }
  return a;
}

/// Constants of one beam.
struct BeamConst {
  double L0 = 1.0;       ///< rest length (unit: cm)
  double alpha0 = 0.0;   ///< rest angle of c_j - c_i (unit: rad)
  double phi_i0 = 0.0;   ///< rest orientation of polygon i (unit: rad)
  double phi_j0 = 0.0;   ///< rest orientation of polygon j (unit: rad)
  double k_a = 0.0;      ///< Y_b S / L0 (unit: dyn/cm)
  double k_s = 0.0;      ///< 6 Y_b I / (L0 (1 + Phi)) (unit: dyn cm)
  double k_q = 0.0;      ///< 2 Y_b I / L0 (unit: dyn cm)
};

/// Stiffnesses of a beam of rest length L0 and width w (MODEL.md section 2).
inline BeamConst beam_constants(double L0, double w, double h, double Y_b, double G_b, bool euler_bernoulli) {
  const double S = w * h;
  const double I = h * w * w * w / 12.0;
  const double Phi = euler_bernoulli ? 0.0 : 12.0 * Y_b * I / (G_b * S * L0 * L0);
  BeamConst c;
  c.L0 = L0;
  c.k_a = Y_b * S / L0;
  c.k_s = 6.0 * Y_b * I / (L0 * (1.0 + Phi));
  c.k_q = 2.0 * Y_b * I / L0;
  return c;
}

/// Everything the law yields for one state.
struct BeamEval {
  double L = 0.0;                ///< current length (unit: cm)
  double eps = 0.0;              ///< strain (L - L0) / L0, + = stretched
  double theta_i = 0.0, theta_j = 0.0;  ///< end rotations w.r.t. the chord (unit: rad)
  double U = 0.0;                ///< elastic energy (unit: erg)
  double fx_i = 0.0, fy_i = 0.0; ///< force on i (unit: dyn); j receives the opposite
  double T_i = 0.0, T_j = 0.0;   ///< torques on i and j (unit: dyn cm)
};

/// d = x_j - x_i; phi_i, phi_j the polygon orientations.
inline BeamEval eval_beam(double dx, double dy, double phi_i, double phi_j, const BeamConst& c) {
  BeamEval r;
  r.L = std::sqrt(dx * dx + dy * dy);
  const double inv_L = 1.0 / r.L;
  const double ex = dx * inv_L, ey = dy * inv_L;
  const double chord_rot = std::atan2(dy, dx) - c.alpha0;
  r.theta_i = wrap_angle(phi_i - c.phi_i0 - chord_rot);
  r.theta_j = wrap_angle(phi_j - c.phi_j0 - chord_rot);
  const double stretch = r.L - c.L0;
  r.eps = stretch / c.L0;
  const double s = 0.5 * (r.theta_i + r.theta_j);
  const double q = 0.5 * (r.theta_i - r.theta_j);
  // U = k_a (L - L0)^2 / 2 + k_s s^2 + k_q q^2; M_i = dU/dtheta_i, M_j = dU/dtheta_j.
  r.U = 0.5 * c.k_a * stretch * stretch + c.k_s * s * s + c.k_q * q * q;
  const double M_i = c.k_s * s + c.k_q * q;
  const double M_j = c.k_s * s - c.k_q * q;
  const double N = c.k_a * stretch;
  const double V = (M_i + M_j) * inv_L;
  // n = (-e_y, e_x); F_i = N e - V n.
  r.fx_i = N * ex + V * ey;
  r.fy_i = N * ey - V * ex;
  r.T_i = -M_i;
  r.T_j = -M_j;
  return r;
}

}  // namespace fragsim
