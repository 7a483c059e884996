#include "run/snapshot.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/beam.hpp"
#include "dynamics/world.hpp"

namespace fragsim {

FragmentSet find_fragments(const World& w) {
  const Polygons& P = w.poly;
  return find_fragments(PolygonsView{P.m, P.J, P.x, P.y, P.vx, P.vy, P.w, P.body, w.beams.i, w.beams.j});
}

Snapshot take_snapshot(const World& w) {
  const Polygons& P = w.poly;
  Snapshot s;
  s.time = w.time;
  s.step = w.steps;
  s.vbeg = P.vbeg;
  s.vx = P.wx;
  s.vy = P.wy;
  s.cx = P.x;
  s.cy = P.y;
  s.ux = P.vx;
  s.uy = P.vy;
  s.omega = P.w;
  s.body = P.body;
  const FragmentSet f = find_fragments(w);
  s.fragment = f.of_polygon;
  s.fragment_size.reserve(f.fragments.size());
  for (const Fragment& g : f.fragments) s.fragment_size.push_back(g.polygons);
  s.phi = P.phi;
  s.mass = P.m;
  s.radius.resize(P.size());
  for (std::size_t k = 0; k < P.size(); ++k) s.radius[k] = 1.0 / P.inv_r[k];
  const Beams& B = w.beams;
  const std::size_t nb = B.size();
  s.beams.reserve(nb);
  s.beam_strain.resize(nb);
  s.beam_rotation.resize(nb);
  s.beam_stretch_term.resize(nb);
  s.beam_bend_term.resize(nb);
  s.beam_load.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint32_t i = B.i[b], j = B.j[b];
    s.beams.emplace_back(i, j);
    const BeamEval e = eval_beam(P.x[j] - P.x[i], P.y[j] - P.y[i], P.phi[i], P.phi[j], B.constants(b));
    s.beam_strain[b] = e.eps;
    s.beam_rotation[b] = std::max(std::fabs(e.theta_i), std::fabs(e.theta_j));
    s.beam_stretch_term[b] = w.rule.stretch_term(e.eps);
    s.beam_bend_term[b] = w.rule.bend_term(e.theta_i, e.theta_j);
    s.beam_load[b] = s.beam_stretch_term[b] + s.beam_bend_term[b];
  }
  s.walls.reserve(w.walls.size());
  for (const HalfPlaneWall& h : w.walls) s.walls.push_back({h.point.x, h.point.y, h.normal.x, h.normal.y});
  return s;
}

}  // namespace fragsim
