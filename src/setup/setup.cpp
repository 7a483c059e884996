// The table of set-ups and the helpers they share (setup/setup.hpp).
#include "setup/setup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fragsim {

std::unique_ptr<Setup> make_setup(const std::string& kind) {
  if (kind == "collision") return collision_setup();
  if (kind == "wall") return wall_setup();
  if (kind == "explosion") return explosion_setup();
  if (kind == "projectile") return projectile_setup();
  // validate() admits only the names above.
  throw std::logic_error("make_setup: unknown set-up " + kind);
}

double disc_lattice_cells(double R, double a) { return std::pow(std::ceil(2.0 * R / a) + 6.0, 2.0); }

SetupExtent one_disc_extent(const RunConfig& cfg) {
  const double R = cfg.collision.R_A;
  return {std::numbers::pi * R * R, disc_lattice_cells(R, cfg.lattice.a), 2.0 * R};
}

namespace {

/// A polygon in the frame (u, w) = (p . dir, p . dir_perp).
struct Rotated {
  std::vector<Vec2> v;
  double w_lo = 0.0, w_hi = 0.0;
};

std::vector<Rotated> rotated(const BodyGeometry& g, Vec2 off, Vec2 dir) {
  const Vec2 perp{-dir.y, dir.x};
  std::vector<Rotated> out;
  out.reserve(g.cells.size());
  for (const Cell& c : g.cells) {
    Rotated r;
    r.w_lo = std::numeric_limits<double>::infinity();
    r.w_hi = -r.w_lo;
    for (const Vec2 p : c.verts) {
      const Vec2 q = p + off;
      const Vec2 uw{dot(q, dir), dot(q, perp)};
      r.v.push_back(uw);
      r.w_lo = std::min(r.w_lo, uw.y);
      r.w_hi = std::max(r.w_hi, uw.y);
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// Distance a point travels along +u (sign = +1) or -u (sign = -1) before it meets an edge of `poly`.
double ray(Vec2 p, double sign, const Rotated& poly) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = poly.v.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = poly.v[k], b = poly.v[(k + 1) % n];
    if (p.y < std::min(a.y, b.y) || p.y > std::max(a.y, b.y) || a.y == b.y) continue;
    const double uq = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
    const double d = (uq - p.x) * sign;
    if (d >= 0.0) best = std::min(best, d);
  }
  return best;
}

}  // namespace

double gap_along(const BodyGeometry& moving, Vec2 moving_offset, const BodyGeometry& target, Vec2 target_offset,
                 Vec2 dir) {
  const std::vector<Rotated> M = rotated(moving, moving_offset, dir);
  const std::vector<Rotated> T = rotated(target, target_offset, dir);
  double best = std::numeric_limits<double>::infinity();
  for (const Rotated& m : M) {
    for (const Rotated& t : T) {
      if (m.w_hi < t.w_lo || t.w_hi < m.w_lo) continue;  // no line along dir meets both
      for (const Vec2 p : m.v) best = std::min(best, ray(p, +1.0, t));
      for (const Vec2 p : t.v) best = std::min(best, ray(p, -1.0, m));
    }
  }
  return best;
}

double effective_mass_of_motion(const World& w, double v0) { return 2.0 * w.kinetic_energy() / (v0 * v0); }

}  // namespace fragsim
