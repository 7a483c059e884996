// setup.kind = "collision": two discs, A moving +x and B moving -x at v0 each, B's centre
// b above A's, placed so that the smallest gap along the motion is gap_rel * a (MODEL.md 6).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "base/random.hpp"
#include "fragsim/config/config.hpp"
#include "setup/setup.hpp"

namespace fragsim {
namespace {

/// Distance a point moving along +x (dir = +1) or -x (dir = -1) travels before it meets an
/// edge of polygon k; infinity when it misses.
double ray_to_polygon(double px, double py, double dir, const Polygons& P, std::size_t k) {
  double best = std::numeric_limits<double>::infinity();
  const std::uint32_t b0 = P.vbeg[k], b1 = P.vbeg[k + 1];
  for (std::uint32_t v = b0; v < b1; ++v) {
    const std::uint32_t u = (v + 1 < b1) ? v + 1 : b0;
    const double y0 = P.wy[v], y1 = P.wy[u];
    if ((py < std::min(y0, y1)) || (py > std::max(y0, y1)) || y0 == y1) continue;
    const double xq = P.wx[v] + (py - y0) * (P.wx[u] - P.wx[v]) / (y1 - y0);
    const double d = (xq - px) * dir;
    if (d >= 0.0) best = std::min(best, d);
  }
  return best;
}

/// Smallest gap along x between the polygons of body 0 (left, centre cA, radius RA) and
/// body 1 (right, centre cB, radius RB). Only polygons near the surfaces can matter.
/// (The collision keeps its own measure on a probe World, older than gap_along, so that its
/// runs stay the same bit for bit.)
double gap_along_x(const World& w, Vec2 cA, Vec2 cB, double RA, double RB, double a) {
  const Polygons& P = w.poly;
  std::vector<std::size_t> front_A, front_B;
  for (std::size_t k = 0; k < P.size(); ++k) {
    const Vec2 c{P.x[k], P.y[k]};
    // The whole surface ring, not only the facing half: a glancing impact (large b)
    // meets near the top or bottom of the discs.
    if (P.body[k] == 0 && norm(c - cA) > RA - 3.0 * a) front_A.push_back(k);
    if (P.body[k] == 1 && norm(c - cB) > RB - 3.0 * a) front_B.push_back(k);
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t ka : front_A) {
    for (std::size_t kb : front_B) {
      if (std::fabs(P.y[kb] - P.y[ka]) > P.r_bound[ka] + P.r_bound[kb]) continue;
      for (std::uint32_t v = P.vbeg[ka]; v < P.vbeg[ka + 1]; ++v) {
        best = std::min(best, ray_to_polygon(P.wx[v], P.wy[v], +1.0, P, kb));
      }
      for (std::uint32_t v = P.vbeg[kb]; v < P.vbeg[kb + 1]; ++v) {
        best = std::min(best, ray_to_polygon(P.wx[v], P.wy[v], -1.0, P, ka));
      }
    }
  }
  return best;
}

class CollisionSetup final : public Setup {
 public:
  [[nodiscard]] SetupPlan plan(const RunConfig& cfg) const override {
    const LatticeDef& lat = cfg.lattice;
    const CollisionDef& col = cfg.collision;
    const double RA = col.R_A, RB = col.radius_B(), b = col.impact_parameter();
    SetupPlan p;
    p.bodies.push_back(make_disc(lat, RA, col.seed, static_cast<std::uint64_t>(Stream::lattice_body_A)));
    p.bodies.push_back(make_disc(lat, RB, col.seed, static_cast<std::uint64_t>(Stream::lattice_body_B)));
    const BodyGeometry& gA = p.bodies[0];
    const BodyGeometry& gB = p.bodies[1];

    // Place B far to the right, measure the gap along the motion, then move B to the
    // requested gap. Each disc is centred at its own origin by make_disc.
    const double x_far = RA + RB + 4.0 * lat.a;
    const double gap = col.gap_rel * lat.a;
    double shift = 0.0;
    {
      const BodyPlacement probe[2] = {{&gA, {0.0, 0.0}, {0.0, 0.0}}, {&gB, {x_far, b}, {0.0, 0.0}}};
      const World w(probe, cfg.material);
      const double D = gap_along_x(w, {0.0, 0.0}, {x_far, b}, RA, RB, lat.a);
      if (!std::isfinite(D)) {
        std::ostringstream m;
        m << "collision.b = " << b << " cm: the discs (R_A = " << RA << " cm, R_B = " << RB
          << " cm) do not meet. Use an impact parameter |b| < R_A + R_B - 2 a.";
        throw ConfigError(m.str());
      }
      shift = D - gap;
    }
    const double xB = x_far - shift;
    p.placements = {{&gA, {-0.5 * xB, -0.5 * b}, {col.v0, 0.0}}, {&gB, {0.5 * xB, 0.5 * b}, {-col.v0, 0.0}}};
    p.size = extent(cfg).size;
    return p;
  }

  [[nodiscard]] SetupExtent extent(const RunConfig& cfg) const override {
    const double RA = cfg.collision.R_A, RB = cfg.collision.radius_B(), a = cfg.lattice.a;
    return {std::numbers::pi * (RA * RA + RB * RB), disc_lattice_cells(RA, a) + disc_lattice_cells(RB, a),
            2.0 * std::max(RA, RB)};
  }

  [[nodiscard]] std::string title(const RunConfig& cfg) const override {
    char buf[200];
    std::snprintf(buf, sizeof buf, "R = %g cm, v0 = %g cm/s", cfg.collision.R_A, cfg.collision.v0);
    return buf;
  }

  void set_speed(World& w, const RunConfig& /*cfg*/, double v0) const override {
    Polygons& P = w.poly;
    for (std::size_t k = 0; k < P.size(); ++k) {
      P.vx[k] = P.body[k] == 0 ? v0 : -v0;
      P.vy[k] = 0.0;
      P.w[k] = 0.0;
    }
  }

  /// Both discs move at v0: E_0 = (M_A + M_B) v0^2 / 2 exactly.
  [[nodiscard]] double effective_mass(const World& w, double /*v0*/) const override {
    return w.mass_per_body[0] + w.mass_per_body[1];
  }
};

}  // namespace

std::unique_ptr<Setup> collision_setup() { return std::make_unique<CollisionSetup>(); }

}  // namespace fragsim
