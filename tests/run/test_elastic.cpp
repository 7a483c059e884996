// Statics and dynamics agree: the effective Young's modulus of an intact bar measured by
// slow uniaxial compression, and the speed of a compressive front along the same bar,
// satisfy c = sqrt(E_eff / rho) within 10 %. The figures are printed for docs/MATERIAL.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "base/random.hpp"
#include "dynamics/world.hpp"
#include "scenes.hpp"

namespace fragsim {
namespace {

constexpr double kLength = 40.0, kWidth = 4.0;  // bar (unit: cm)

struct Bar {
  std::unique_ptr<World> w;
  std::vector<std::size_t> left, right;  // end columns, moved by hand
  double area = 0.0;
};

Bar make_bar() {
  static const BodyGeometry g =
      make_rectangle(LatticeDef{}, kLength, kWidth, 21, static_cast<std::uint64_t>(Stream::lattice_body_A));
  const BodyPlacement p[] = {{&g, {0.0, 0.0}, {0.0, 0.0}}};
  Bar bar;
  bar.w = std::make_unique<World>(p, scenes::unbreakable());
  World& w = *bar.w;
  w.set_dt(0.1 * w.dt_estimate());
  for (std::size_t k = 0; k < w.poly.size(); ++k) {
    bar.area += w.poly.area[k];
    const bool l = w.poly.x[k] < 1.0, r = w.poly.x[k] > kLength - 1.0;
    if (l) bar.left.push_back(k);
    if (r) bar.right.push_back(k);
    if (l || r) {  // kinematic: forces do not move them
      w.poly.inv_m[k] = 0.0;
      w.poly.inv_J[k] = 0.0;
    }
  }
  w.compute_forces();
  return bar;
}

double mean_x(const World& w, const std::vector<std::size_t>& ks) {
  double s = 0.0;
  for (std::size_t k : ks) s += w.poly.x[k];
  return s / static_cast<double>(ks.size());
}

double static_modulus(double* strain_reached) {
  Bar bar = make_bar();
  World& w = *bar.w;
  const double L = mean_x(w, bar.right) - mean_x(w, bar.left);
  const double W = bar.area / kLength;  // mean width of the cut bar
  const double c0 = std::sqrt(MaterialDef{}.Y_b / MaterialDef{}.rho);
  const double T = 40.0 * L / c0;          // slow: many wave transits
  const double strain_max = 2e-3;
  const double v_d = strain_max * L / T;   // right end moves left at v_d after a smooth ramp
  const double T_ramp = 8.0 * L / c0;
  // Least squares of reaction force against displacement over the second half.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  double u = 0.0;
  const double x_right0 = mean_x(w, bar.right);
  while (w.time < T) {
    const double ramp = w.time < T_ramp ? 0.5 * (1.0 - std::cos(std::numbers::pi * w.time / T_ramp)) : 1.0;
    for (std::size_t k : bar.right) w.poly.vx[k] = -v_d * ramp;
    w.step();
    u = x_right0 - mean_x(w, bar.right);
    if (w.time > 0.5 * T) {
      double F = 0.0;  // force the bar exerts on the right end (positive: pushing right)
      for (std::size_t k : bar.right) F += w.poly.fx[k];
      sx += u;
      sy += F;
      sxx += u * u;
      sxy += u * F;
      ++n;
    }
  }
  *strain_reached = u / L;
  const double k = (n * sxy - sx * sy) / (n * sxx - sx * sx);  // dyn/cm
  return k * L / (W * MaterialDef{}.h);
}

double front_speed() {
  Bar bar = make_bar();
  World& w = *bar.w;
  const double v_p = 10.0;  // left end pushed right at 10 cm/s, a step
  for (std::size_t k : bar.left) w.poly.vx[k] = v_p;
  std::vector<std::size_t> s1, s2;
  const double x1 = 12.0, x2 = 28.0;
  for (std::size_t k = 0; k < w.poly.size(); ++k) {
    if (std::fabs(w.poly.x[k] - x1) < 1.0) s1.push_back(k);
    if (std::fabs(w.poly.x[k] - x2) < 1.0) s2.push_back(k);
  }
  auto mean_vx = [&](const std::vector<std::size_t>& ks) {
    double s = 0.0;
    for (std::size_t k : ks) s += w.poly.vx[k];
    return s / static_cast<double>(ks.size());
  };
  double t1 = -1, t2 = -1;
  const double c0 = std::sqrt(MaterialDef{}.Y_b / MaterialDef{}.rho);
  while (w.time < 3.0 * kLength / c0 && t2 < 0) {
    w.step();
    if (t1 < 0 && mean_vx(s1) >= 0.5 * v_p) t1 = w.time;
    if (t2 < 0 && mean_vx(s2) >= 0.5 * v_p) t2 = w.time;
  }
  if (t1 < 0 || t2 < 0) return 0.0;
  return (x2 - x1) / (t2 - t1);
}

TEST(ElasticConstants, StaticModulusAndWaveSpeedAgree) {
  double strain = 0.0;
  const double E_eff = static_modulus(&strain);
  const double c = front_speed();
  const double rho = MaterialDef{}.rho;
  const double c_static = std::sqrt(E_eff / rho);
  std::printf("[elastic] Y_b = %.4e dyn/cm^2: E_eff = %.4e dyn/cm^2 (E_eff / Y_b = %.3f) at strain %.2e; "
              "front speed c = %.4e cm/s; sqrt(E_eff / rho) = %.4e cm/s; ratio %.3f\n",
              MaterialDef{}.Y_b, E_eff, E_eff / MaterialDef{}.Y_b, strain, c, c_static, c / c_static);
  EXPECT_GT(strain, 1e-3);
  EXPECT_GT(E_eff, 0.0);
  ASSERT_GT(c, 0.0);
  EXPECT_NEAR(c / c_static, 1.0, 0.10);
}

}  // namespace
}  // namespace fragsim
