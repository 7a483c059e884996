#pragma once
// The breaking rule of MODEL.md section 3 (a break's record is fragsim/base/records.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace fragsim {

/// Failure thresholds of the beams.
struct BreakRule {
  double inv_t_eps = 1.0 / 0.03;    ///< 1 / t_eps
  double inv_t_theta = 1.0 / 0.0698;///< 1 / t_theta (unit: 1/rad)
  bool compression = false;         ///< compression counts too (eps_+ = |eps|)

  /// The rule of a material: t_eps (-), t_theta (unit: degree), compression counts or not.
  [[nodiscard]] static BreakRule of(double t_eps, double t_theta_deg, bool in_compression) {
    return {1.0 / t_eps, 1.0 / (t_theta_deg * std::numbers::pi / 180.0), in_compression};
  }

  /// The stretching term (eps_+ / t_eps)^2 of the load.
  [[nodiscard]] double stretch_term(double eps) const {
    const double ep = compression ? std::fabs(eps) : std::max(eps, 0.0);
    const double a = ep * inv_t_eps;
    return a * a;
  }
  /// The bending term max(|theta_i|, |theta_j|) / t_theta of the load.
  [[nodiscard]] double bend_term(double theta_i, double theta_j) const {
    return std::max(std::fabs(theta_i), std::fabs(theta_j)) * inv_t_theta;
  }
  /// p of MODEL.md section 3; the beam breaks when p >= 1.
  [[nodiscard]] double load(double eps, double theta_i, double theta_j) const {
    return stretch_term(eps) + bend_term(theta_i, theta_j);
  }
};

}  // namespace fragsim
