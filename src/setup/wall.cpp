// setup.kind = "wall": disc A moves at v0, at wall.alpha_deg from the normal, onto a rigid,
// immovable, frictionless wall {x > x_w}. The disc starts with its smallest gap along the
// motion equal to gap_rel * a.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "base/random.hpp"
#include "setup/setup.hpp"

namespace fragsim {
namespace {

Vec2 direction(const RunConfig& cfg) {
  const double alpha = cfg.wall.alpha_deg * std::numbers::pi / 180.0;
  return {std::cos(alpha), std::sin(alpha)};
}

class WallSetup final : public Setup {
 public:
  [[nodiscard]] SetupPlan plan(const RunConfig& cfg) const override {
    const CollisionDef& col = cfg.collision;
    SetupPlan p;
    p.bodies.push_back(
        make_disc(cfg.lattice, col.R_A, col.seed, static_cast<std::uint64_t>(Stream::lattice_body_A)));
    const Vec2 d = direction(cfg);
    p.placements = {{&p.bodies[0], {0.0, 0.0}, col.v0 * d}};
    // The wall's line x = x_w sits gap cos(alpha) beyond the disc's rightmost vertex, so that
    // this vertex travels gap = gap_rel * a along the motion before it reaches the wall.
    double x_max = -std::numeric_limits<double>::infinity();
    for (const Cell& c : p.bodies[0].cells)
      for (const Vec2 v : c.verts) x_max = std::max(x_max, v.x);
    const double gap = col.gap_rel * cfg.lattice.a;
    p.walls.push_back(HalfPlaneWall{{x_max + gap * d.x, 0.0}, {-1.0, 0.0}});
    p.size = extent(cfg).size;
    return p;
  }

  [[nodiscard]] SetupExtent extent(const RunConfig& cfg) const override { return one_disc_extent(cfg); }

  [[nodiscard]] std::string title(const RunConfig& cfg) const override {
    char buf[200];
    std::snprintf(buf, sizeof buf, "wall at %g deg: R = %g cm, v0 = %g cm/s", cfg.wall.alpha_deg, cfg.collision.R_A,
                  cfg.collision.v0);
    return buf;
  }

  void set_speed(World& w, const RunConfig& cfg, double v0) const override {
    const Vec2 d = direction(cfg);
    Polygons& P = w.poly;
    for (std::size_t k = 0; k < P.size(); ++k) {
      P.vx[k] = v0 * d.x;
      P.vy[k] = v0 * d.y;
      P.w[k] = 0.0;
    }
  }

  /// The disc moves at v0: E_0 = M_A v0^2 / 2.
  [[nodiscard]] double effective_mass(const World& w, double /*v0*/) const override { return w.mass_per_body[0]; }
};

}  // namespace

std::unique_ptr<Setup> wall_setup() { return std::make_unique<WallSetup>(); }

}  // namespace fragsim
