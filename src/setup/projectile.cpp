// setup.kind = "projectile": a free rectangular block (body 0, width x height, cut from its
// own lattice by the centroid rule, centred at the origin) at rest, struck on its top face by
// disc B (body 1, radius R_B) moving at v0, at projectile.alpha_deg from the face's normal,
// on a path through the point x_hit of the face. The projectile starts with its smallest gap
// along the motion equal to gap_rel * a. A rigid projectile's beams never break.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "base/random.hpp"
#include "fragsim/config/config.hpp"
#include "setup/setup.hpp"

namespace fragsim {
namespace {

/// The projectile's direction of motion: down (-y), turned by alpha towards +x.
Vec2 direction(const RunConfig& cfg) {
  const double alpha = cfg.projectile.alpha_deg * std::numbers::pi / 180.0;
  return {std::sin(alpha), -std::cos(alpha)};
}

class ProjectileSetup final : public Setup {
 public:
  [[nodiscard]] SetupPlan plan(const RunConfig& cfg) const override {
    const CollisionDef& col = cfg.collision;
    const ProjectileDef& pr = cfg.projectile;
    const double W = pr.block_width(col.R_A), H = pr.block_height(col.R_A), RB = col.radius_B();
    const double a = cfg.lattice.a;
    SetupPlan p;
    p.bodies.push_back(make_rectangle(cfg.lattice, W, H, col.seed, static_cast<std::uint64_t>(Stream::lattice_body_A)));
    p.bodies.push_back(make_disc(cfg.lattice, RB, col.seed, static_cast<std::uint64_t>(Stream::lattice_body_B)));
    const Vec2 block_off{-0.5 * W, -0.5 * H};
    const Vec2 d = direction(cfg);
    // Start the projectile wholly above the block on the path through (x_hit, H / 2), measure
    // the gap along the path, then move it forward to the requested gap.
    const Vec2 aim{pr.x_hit, 0.5 * H};
    const double s = (RB + 4.0 * a) / std::max(-d.y, 1e-3);
    const Vec2 start = aim - s * d;
    const double D = gap_along(p.bodies[1], start, p.bodies[0], block_off, d);
    if (!std::isfinite(D)) {
      std::ostringstream m;
      m << "projectile.x_hit = " << pr.x_hit << " cm, projectile.alpha_deg = " << pr.alpha_deg
        << ": the projectile (R_B = " << RB << " cm) misses the block (" << W << " x " << H
        << " cm). Aim at the top face: |x_hit| < width / 2 and a smaller |alpha_deg|.";
      throw ConfigError(m.str());
    }
    const Vec2 centre = start + (D - col.gap_rel * a) * d;
    p.placements = {{&p.bodies[0], block_off, {0.0, 0.0}}, {&p.bodies[1], centre, col.v0 * d}};
    p.placements[1].breakable = !pr.rigid;
    p.size = extent(cfg).size;
    return p;
  }

  [[nodiscard]] SetupExtent extent(const RunConfig& cfg) const override {
    const double a = cfg.lattice.a, RA = cfg.collision.R_A, RB = cfg.collision.radius_B();
    const double W = cfg.projectile.block_width(RA), H = cfg.projectile.block_height(RA);
    return {W * H + std::numbers::pi * RB * RB,
            (std::ceil(W / a) + 6.0) * (std::ceil(H / a) + 6.0) + disc_lattice_cells(RB, a), std::max({W, H, 2.0 * RB})};
  }

  [[nodiscard]] std::string title(const RunConfig& cfg) const override {
    const CollisionDef& c = cfg.collision;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s projectile R_B = %g cm on a %g x %g cm block: v0 = %g cm/s",
                  cfg.projectile.rigid ? "rigid" : "breakable", c.radius_B(), cfg.projectile.block_width(c.R_A),
                  cfg.projectile.block_height(c.R_A), c.v0);
    return buf;
  }

  void set_speed(World& w, const RunConfig& cfg, double v0) const override {
    const Vec2 d = direction(cfg);
    Polygons& P = w.poly;
    for (std::size_t k = 0; k < P.size(); ++k) {
      const bool moving = P.body[k] == 1;
      P.vx[k] = moving ? v0 * d.x : 0.0;
      P.vy[k] = moving ? v0 * d.y : 0.0;
      P.w[k] = 0.0;
    }
  }

  /// Only the projectile moves: E_0 = M_B v0^2 / 2.
  [[nodiscard]] double effective_mass(const World& w, double /*v0*/) const override { return w.mass_per_body[1]; }
};

}  // namespace

std::unique_ptr<Setup> projectile_setup() { return std::make_unique<ProjectileSetup>(); }

}  // namespace fragsim
