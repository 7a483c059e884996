#include "run/snapshot.hpp"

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
  s.beams.reserve(w.beams.size());
  for (std::size_t b = 0; b < w.beams.size(); ++b) s.beams.emplace_back(w.beams.i[b], w.beams.j[b]);
  s.walls.reserve(w.walls.size());
  for (const HalfPlaneWall& h : w.walls) s.walls.push_back({h.point.x, h.point.y, h.normal.x, h.normal.y});
  return s;
}

}  // namespace fragsim
