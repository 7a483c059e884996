// setup.kind = "explosion": disc A at rest; the polygons whose centroid lies within
// r_0 = r0_rel R_A of its centre (the charge) start moving outward, polygon k at
// v0 r_k / r_0 along its centroid's radius (a uniform expansion of the charge). The charge's
// mean velocity is then taken out, so the disc's momentum is zero; E_0 is the kinetic
// energy that remains. docs/EXPERIMENTS.md says why this field and not a pressure.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "base/random.hpp"
#include "fragsim/config/config.hpp"
#include "setup/setup.hpp"

namespace fragsim {
namespace {

class ExplosionSetup final : public Setup {
 public:
  [[nodiscard]] SetupPlan plan(const RunConfig& cfg) const override {
    const CollisionDef& col = cfg.collision;
    SetupPlan p;
    p.bodies.push_back(
        make_disc(cfg.lattice, col.R_A, col.seed, static_cast<std::uint64_t>(Stream::lattice_body_A)));
    const double r0 = cfg.explosion.r0_rel * col.R_A;
    std::size_t charged = 0;
    for (const Cell& c : p.bodies[0].cells) charged += norm(c.centroid) <= r0 ? 1 : 0;
    if (charged < 2) {
      std::ostringstream m;
      m << "explosion.r0_rel = " << cfg.explosion.r0_rel << ": the charge of radius r_0 = " << r0
        << " cm holds " << charged << " polygon" << (charged == 1 ? "" : "s")
        << " of the disc, too few to push apart (the lattice constant is a = " << cfg.lattice.a
        << " cm). Make r_0 at least about 2 a: explosion.r0_rel >= " << 2.0 * cfg.lattice.a / col.R_A << ".";
      throw ConfigError(m.str());
    }
    p.placements = {{&p.bodies[0], {0.0, 0.0}, {0.0, 0.0}}};
    p.size = extent(cfg).size;
    p.engaged_at_start = true;
    return p;
  }

  [[nodiscard]] SetupExtent extent(const RunConfig& cfg) const override { return one_disc_extent(cfg); }

  [[nodiscard]] std::string title(const RunConfig& cfg) const override {
    char buf[200];
    std::snprintf(buf, sizeof buf, "explosion, r_0 = %g R: R = %g cm, v0 = %g cm/s", cfg.explosion.r0_rel,
                  cfg.collision.R_A, cfg.collision.v0);
    return buf;
  }

  void set_speed(World& w, const RunConfig& cfg, double v0) const override {
    const double r0 = cfg.explosion.r0_rel * cfg.collision.R_A;
    Polygons& P = w.poly;
    double m_sum = 0.0, px = 0.0, py = 0.0;
    for (std::size_t k = 0; k < P.size(); ++k) {
      const double r = std::hypot(P.x[k], P.y[k]);
      const bool charged = r <= r0;
      P.vx[k] = charged ? v0 * P.x[k] / r0 : 0.0;
      P.vy[k] = charged ? v0 * P.y[k] / r0 : 0.0;
      P.w[k] = 0.0;
      if (!charged) continue;
      m_sum += P.m[k];
      px += P.m[k] * P.vx[k];
      py += P.m[k] * P.vy[k];
    }
    const double ux = px / m_sum, uy = py / m_sum;
    for (std::size_t k = 0; k < P.size(); ++k) {
      if (std::hypot(P.x[k], P.y[k]) > r0) continue;
      P.vx[k] -= ux;
      P.vy[k] -= uy;
    }
  }

  [[nodiscard]] double effective_mass(const World& w, double v0) const override {
    return effective_mass_of_motion(w, v0);
  }
};

}  // namespace

std::unique_ptr<Setup> explosion_setup() { return std::make_unique<ExplosionSetup>(); }

}  // namespace fragsim
