#include "dynamics/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dynamics/overlap.hpp"

namespace fragsim {

namespace {

using Clock = std::chrono::steady_clock;

/// Largest viscous friction coefficient of one contact, in units of m_eff / dt (unit: -).
constexpr double kFrictionRate = 0.1;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Flags of a near pair's result (PairResults::flags).
constexpr std::uint8_t kPairOverlaps = 1;
constexpr std::uint8_t kPairContained = 2;

/// Incidence lists of m items (i[q], j[q]) over n polygons: beg (size n + 1) and entries
/// (q << 1) | end, end 0 for i and 1 for j, each polygon's entries in ascending q.
template <class IndexOf>
void build_incidence(std::size_t n, std::size_t m, IndexOf&& ends, std::vector<std::uint32_t>& beg,
                     std::vector<std::uint32_t>& inc) {
  beg.assign(n + 1, 0);
  for (std::size_t q = 0; q < m; ++q) {
    const auto [a, b] = ends(q);
    ++beg[a + 1];
    ++beg[b + 1];
  }
  for (std::size_t k = 0; k < n; ++k) beg[k + 1] += beg[k];
  inc.resize(2 * m);
  // Fill with a moving cursor per polygon (the begin of the next polygon, read back below).
  for (std::size_t q = 0; q < m; ++q) {
    const auto [a, b] = ends(q);
    inc[beg[a]++] = static_cast<std::uint32_t>(q << 1);
    inc[beg[b]++] = static_cast<std::uint32_t>((q << 1) | 1u);
  }
  for (std::size_t k = n; k > 0; --k) beg[k] = beg[k - 1];
  beg[0] = 0;
}

/// What the set-up collects while it adds the bodies: per polygon, the stiffness of the
/// time-step estimate; the tessellation neighbours with their shared edge w (for l_ij);
/// and the sum and count of the shared edges (for l_0).
struct SetupScratch {
  std::vector<double> k_lin, k_rot;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> nbrs;
  double w_sum = 0.0;
  std::size_t w_count = 0;
};

/// Appends the polygons of one placed body (index bi) to P; returns the body's mass.
double add_polygons(Polygons& P, const BodyPlacement& body, std::size_t bi, const MaterialDef& mat) {
  const BodyGeometry& g = *body.geometry;
  const Vec2 off = body.offset, vel = body.velocity;
  double body_mass = 0.0;
  for (const Cell& c : g.cells) {
    const double m = mat.rho * mat.h * c.area;
    const double J = mat.rho * mat.h * c.inertia;
    P.x.push_back(c.centroid.x + off.x);
    P.y.push_back(c.centroid.y + off.y);
    P.phi.push_back(0.0);
    P.vx.push_back(vel.x);
    P.vy.push_back(vel.y);
    P.w.push_back(0.0);
    P.fx.push_back(0.0);
    P.fy.push_back(0.0);
    P.tq.push_back(0.0);
    P.m.push_back(m);
    P.J.push_back(J);
    P.inv_m.push_back(1.0 / m);
    P.inv_J.push_back(1.0 / J);
    P.area.push_back(c.area);
    P.inv_r.push_back(1.0 / std::sqrt(c.area / std::numbers::pi));
    P.body.push_back(static_cast<std::uint8_t>(bi));
    double rb = 0.0;
    for (const Vec2& v : c.verts) {
      P.lx.push_back(v.x - c.centroid.x);
      P.ly.push_back(v.y - c.centroid.y);
      rb = std::max(rb, norm(v - c.centroid));
    }
    P.r_bound.push_back(rb);
    P.vbeg.push_back(static_cast<std::uint32_t>(P.lx.size()));
    body_mass += m;
  }
  return body_mass;
}

/// Appends a beam for every shared edge of one body, whose first polygon is `base`, and
/// numbers them from beam_id on.
void add_beams(Beams& beams, const Polygons& P, const BodyGeometry& g, std::uint32_t base, std::uint32_t& beam_id,
               const MaterialDef& mat, SetupScratch& acc) {
  const double G_b = mat.shear_modulus();
  for (const CellEdge& e : g.edges) {
    const std::uint32_t i = base + e.i, j = base + e.j;
    const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
    const double L0 = std::sqrt(dx * dx + dy * dy);
    BeamConst bc = beam_constants(L0, e.w, mat.h, mat.Y_b, G_b, mat.euler_bernoulli);
    beams.id.push_back(beam_id++);
    beams.i.push_back(i);
    beams.j.push_back(j);
    beams.L0.push_back(L0);
    beams.alpha0.push_back(std::atan2(dy, dx));
    beams.phi_i0.push_back(0.0);
    beams.phi_j0.push_back(0.0);
    beams.k_a.push_back(bc.k_a);
    beams.k_s.push_back(bc.k_s);
    beams.k_q.push_back(bc.k_q);
    acc.nbrs[i].emplace_back(j, e.w);
    acc.nbrs[j].emplace_back(i, e.w);
    acc.w_sum += e.w;
    ++acc.w_count;
    const double k_rot_beam = 0.5 * (bc.k_s + bc.k_q);  // dM_i/dtheta_i
    acc.k_lin[i] += bc.k_a;
    acc.k_lin[j] += bc.k_a;
    acc.k_rot[i] += k_rot_beam;
    acc.k_rot[j] += k_rot_beam;
  }
}

}  // namespace

World::World(std::span<const BodyPlacement> bodies, const MaterialDef& mat) {
  contact.yh = mat.polygon_modulus() * mat.h;
  contact.gamma_n = mat.gamma_n;
  contact.mu = mat.mu;
  contact.v_slip = mat.v_slip;
  contact.potential = mat.potential_contact();
  rule = BreakRule::of(mat.t_eps, mat.t_theta_deg, mat.break_in_compression);

  std::size_t n = 0;
  for (const auto& b : bodies) n += b.geometry->cells.size();
  Polygons& P = poly;
  for (auto* v : {&P.x, &P.y, &P.phi, &P.vx, &P.vy, &P.w, &P.fx, &P.fy, &P.tq, &P.m, &P.J, &P.inv_m, &P.inv_J,
                  &P.area, &P.inv_r, &P.r_bound}) {
    v->reserve(n);
  }
  P.vbeg.reserve(n + 1);
  P.vbeg.push_back(0);
  SetupScratch acc;
  acc.k_lin.assign(n, 0.0);
  acc.k_rot.assign(n, 0.0);
  acc.nbrs.resize(n);
  std::uint32_t base = 0, beam_id = 0;
  for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
    const BodyGeometry& g = *bodies[bi].geometry;
    const double body_mass = add_polygons(P, bodies[bi], bi, mat);
    add_beams(beams, P, g, base, beam_id, mat, acc);
    polys_per_body.push_back(static_cast<std::uint32_t>(g.cells.size()));
    beams_per_body.push_back(static_cast<std::uint32_t>(g.edges.size()));
    mass_per_body.push_back(body_mass);
    breakable_per_body.push_back(bodies[bi].breakable ? 1 : 0);
    if (bodies[bi].breakable) n_beams_breakable += static_cast<std::uint32_t>(g.edges.size());
    base += static_cast<std::uint32_t>(g.cells.size());
  }
  n_beams_initial = beam_id;
  // l_0, the mean shared-edge length, is l_ij of every pair that is not a neighbour; a
  // neighbour pair uses its own edge length w, floored at l_0 / 4 (MODEL.md section 4).
  contact.l_0 = acc.w_count > 0 ? acc.w_sum / static_cast<double>(acc.w_count) : 1.0;
  build_neighbour_table(acc.nbrs);
  P.wx.assign(P.lx.size(), 0.0);
  P.wy.assign(P.ly.size(), 0.0);
  const double r_max = estimate_time_step(acc.k_lin, acc.k_rot);
  init_near_list(r_max);
  build_beam_incidence();
  update_vertices();
  build_pair_hints();
}

void World::build_pair_hints() {
  // The world vertices of the set-up (phi = 0) give each neighbour pair's shared edge: the
  // edge of k with the partner's vertices farthest outside it (all of them on or outside
  // it at rest; every other edge of k has a shared vertex strictly inside).
  const Polygons& P = poly;
  const std::size_t n = P.size();
  nb_edge_.assign(nb_j_.size(), -1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t b0 = P.vbeg[k], nk = P.vbeg[k + 1] - b0;
    for (std::uint32_t q = nb_beg_[k]; q < nb_beg_[k + 1]; ++q) {
      const std::uint32_t j = nb_j_[q], c0 = P.vbeg[j], c1 = P.vbeg[j + 1];
      double best = -INFINITY;
      for (std::uint32_t t = 0; t < nk; ++t) {
        const std::uint32_t a = b0 + (t == 0 ? nk : t) - 1, b = b0 + t;
        const double ex = P.wx[b] - P.wx[a], ey = P.wy[b] - P.wy[a];
        const double inv = 1.0 / std::hypot(ex, ey);
        double least = INFINITY;  // least outward distance of j's vertices
        for (std::uint32_t v = c0; v < c1; ++v) {
          least = std::min(least, -(ex * (P.wy[v] - P.wy[a]) - ey * (P.wx[v] - P.wx[a])) * inv);
        }
        if (least > best) {
          best = least;
          nb_edge_[q] = static_cast<std::int8_t>(t);
        }
      }
    }
  }
  shallow_.assign(P.lx.size(), 0.0);
  ri2_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t b0 = P.vbeg[k];
    shallow_table(P.lx.data() + b0, P.ly.data() + b0, static_cast<int>(P.vbeg[k + 1] - b0), shallow_.data() + b0);
    // Enlarged by 1e-12: the world vertices carry round-off that a tangent line must not skip.
    ri2_[k] = P.r_bound[k] * P.r_bound[k] * (1.0 + 1e-12);
  }
}

void World::build_beam_incidence() {
  const std::uint32_t* bi = beams.i.data();
  const std::uint32_t* bj = beams.j.data();
  build_incidence(poly.size(), beams.size(), [&](std::size_t q) { return std::pair{bi[q], bj[q]}; },
                  beam_inc_beg_, beam_inc_);
  const std::size_t nb = beams.size();
  for (auto* v : {&beam_out_.fx_i, &beam_out_.fy_i, &beam_out_.T_i, &beam_out_.T_j, &beam_out_.U}) v->resize(nb);
  beam_out_.breaks.resize(nb);
}

void World::build_pair_incidence() {
  const auto* pr = near_.data();
  build_incidence(poly.size(), near_.size(), [&](std::size_t q) { return pr[q]; }, pair_inc_beg_, pair_inc_);
  const std::size_t np = near_.size();
  for (auto* v : {&pair_out_.fx_i, &pair_out_.fy_i, &pair_out_.T_i, &pair_out_.T_j, &pair_out_.U,
                  &pair_out_.P_diss}) {
    v->resize(np);
  }
  pair_out_.flags.resize(np);
}

void World::build_neighbour_table(std::vector<std::vector<std::pair<std::uint32_t, double>>>& nbrs) {
  nb_beg_.assign(1, 0);
  for (auto& v : nbrs) {
    std::sort(v.begin(), v.end());
    for (const auto& [j, w] : v) {
      nb_j_.push_back(j);
      nb_inv_l_.push_back(1.0 / std::max(w, 0.25 * contact.l_0));
    }
    nb_beg_.push_back(static_cast<std::uint32_t>(nb_j_.size()));
  }
}

double World::estimate_time_step(std::vector<double>& k_lin, std::vector<double>& k_rot) {
  // Contact stiffness of every edge: Y_p h w / L_c, taking the polygon against an equal one
  // (1/L_c = 1/r_i); its rotational part is that of a spring spread along the edge, k w^2 / 12.
  // The walls (wall_pass) need no term of their own: an edge pressed flat on a wall has the
  // law of an edge against an equal polygon that is no neighbour (1/L_c = 1/r_i, l = l_0, the
  // same Y_p h), hence the same stiffness, and sqrt(m_i / k_i) already takes every partner
  // as immovable, which the wall is (a moving equal partner is the harder case).
  // Wall.ViolentImpactsKeepTheLedgerClosed checks it at v0 = 6000 cm/s and c_dt = 0.3.
  const Polygons& P = poly;
  double r_max = 0.0;
  dt_estimate_ = INFINITY;
  for (std::size_t k = 0; k < P.size(); ++k) {
    const std::uint32_t b0 = P.vbeg[k], b1 = P.vbeg[k + 1];
    for (std::uint32_t v = b0; v < b1; ++v) {
      const std::uint32_t u = (v + 1 < b1) ? v + 1 : b0;
      const double w = std::hypot(P.lx[u] - P.lx[v], P.ly[u] - P.ly[v]);
      const double kc = contact.yh * w * P.inv_r[k];
      k_lin[k] += kc;
      k_rot[k] += kc * w * w / 12.0;
    }
    dt_estimate_ = std::min(dt_estimate_, std::sqrt(P.m[k] / k_lin[k]));
    dt_estimate_ = std::min(dt_estimate_, std::sqrt(P.J[k] / k_rot[k]));
    r_max = std::max(r_max, P.r_bound[k]);
  }
  return r_max;
}

void World::init_near_list(double r_max) {
  const Polygons& P = poly;
  const std::size_t n = P.size();
  // Skin of the near-pair list: a tenth of the mean polygon size. Larger means fewer
  // rebuilds but more pairs to scan each step.
  double mean_area = 0.0;
  for (double a : P.area) mean_area += a / static_cast<double>(n);
  skin_ = 0.1 * std::sqrt(mean_area);
  r_skin_.resize(n);
  for (std::size_t k = 0; k < n; ++k) r_skin_[k] = P.r_bound[k] + 0.5 * skin_;
  broad_.init(n, r_max + 0.5 * skin_);
  x_built_.assign(n, INFINITY);
  y_built_.assign(n, INFINITY);
  near_.reserve(8 * n);
  near_inv_l_.reserve(8 * n);
  near_ei_.reserve(8 * n);
  near_ej_.reserve(8 * n);
  breaking_.reserve(beams.size());
  released_.reserve(beams.size());
  contacts.reserve(8 * n);
  breaks.reserve(beams.size());
}

void World::update_vertices() {
  Polygons& P = poly;
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) {
    const double c = std::cos(P.phi[k]), s = std::sin(P.phi[k]);
    const double x = P.x[k], y = P.y[k];
    for (std::uint32_t v = P.vbeg[k]; v < P.vbeg[k + 1]; ++v) {
      P.wx[v] = x + c * P.lx[v] - s * P.ly[v];
      P.wy[v] = y + s * P.lx[v] + c * P.ly[v];
    }
  }
}

void World::beams_and_breaking() {
  // Three passes: every beam's law on the current state (in parallel, each beam on its
  // own); the breaks and the energy in beam order (serial, cheap); each polygon's force as
  // the sum over its beams in beam order (in parallel), the order a serial scatter has.
  Polygons& P = poly;
  Beams& B = beams;
  const std::size_t nb = B.size();
  breaking_.clear();
  released_.clear();
  const std::uint8_t* body = P.body.data();
  const std::uint8_t* breakable = breakable_per_body.data();
  BeamResults& o = beam_out_;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint32_t i = B.i[b], j = B.j[b];
    const BeamConst c = B.constants(b);
    const BeamEval e = eval_beam(P.x[j] - P.x[i], P.y[j] - P.y[i], P.phi[i], P.phi[j], c);
    o.fx_i[b] = e.fx_i;
    o.fy_i[b] = e.fy_i;
    o.T_i[b] = e.T_i;
    o.T_j[b] = e.T_j;
    o.U[b] = e.U;
    // A beam of an unbreakable body (both its polygons are of one body) stays an elastic
    // beam; the flag is read only for a beam over its threshold.
    o.breaks[b] = rule.load(e.eps, e.theta_i, e.theta_j) >= 1.0 && breakable[body[i]] != 0;
  }
  // Every beam is tested against the same state. A breaking beam's force is kept apart
  // (released_): it acts in the closing half-kick only (see World::step).
  double U = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (o.breaks[b] == 0) {
      U += o.U[b];
      continue;
    }
    const std::uint32_t i = B.i[b], j = B.j[b];
    released_.push_back({i, j, o.fx_i[b], o.fy_i[b], o.T_i[b], o.T_j[b]});
    breaking_.push_back(static_cast<std::uint32_t>(b));
    const BeamConst c = B.constants(b);
    const BeamEval e = eval_beam(P.x[j] - P.x[i], P.y[j] - P.y[i], P.phi[i], P.phi[j], c);
    BreakRecord r;
    r.time = time;
    r.step = steps;
    r.beam = B.id[b];
    r.i = i;
    r.j = j;
    r.body = P.body[i];
    r.x = 0.5 * (P.x[i] + P.x[j]);
    r.y = 0.5 * (P.y[i] + P.y[j]);
    r.eps = e.eps;
    r.theta_i = e.theta_i;
    r.theta_j = e.theta_j;
    r.U = e.U;
    breaks.push_back(r);
    E_R += e.U;
  }
  U_beams = U;
  double* fx = P.fx.data();
  double* fy = P.fy.data();
  double* tq = P.tq.data();
  const std::uint32_t* beg = beam_inc_beg_.data();
  const std::uint32_t* inc = beam_inc_.data();
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) {
    double ax = fx[k], ay = fy[k], at = tq[k];
    for (std::uint32_t q = beg[k]; q < beg[k + 1]; ++q) {
      const std::uint32_t b = inc[q] >> 1;
      if ((inc[q] & 1u) == 0) {  // k is the beam's i
        ax += o.fx_i[b];
        ay += o.fy_i[b];
        at += o.T_i[b];
      } else {
        ax -= o.fx_i[b];
        ay -= o.fy_i[b];
        at += o.T_j[b];
      }
    }
    fx[k] = ax;
    fy[k] = ay;
    tq[k] = at;
  }
  if (!breaking_.empty()) apply_breaks();
}

void World::apply_breaks() {
  // Remove the broken beams from every array, keeping the rest in index order.
  std::size_t next = 0;
  compact_beams([&](std::size_t r) {
    if (next < breaking_.size() && breaking_[next] == r) {
      ++next;
      return false;
    }
    return true;
  });
}

template <class Keep>
void World::compact_beams(Keep keep) {
  Beams& B = beams;
  std::size_t w = 0;
  const std::size_t nb = B.size();
  for (std::size_t r = 0; r < nb; ++r) {
    if (!keep(r)) continue;
    if (w != r) {
      B.id[w] = B.id[r];
      B.i[w] = B.i[r];
      B.j[w] = B.j[r];
      B.L0[w] = B.L0[r];
      B.alpha0[w] = B.alpha0[r];
      B.phi_i0[w] = B.phi_i0[r];
      B.phi_j0[w] = B.phi_j0[r];
      B.k_a[w] = B.k_a[r];
      B.k_s[w] = B.k_s[r];
      B.k_q[w] = B.k_q[r];
    }
    ++w;
  }
  for (auto* v : {&B.id, &B.i, &B.j}) v->resize(w);
  for (auto* v : {&B.L0, &B.alpha0, &B.phi_i0, &B.phi_j0, &B.k_a, &B.k_s, &B.k_q}) v->resize(w);
  build_beam_incidence();
}

void World::contact_pass() {
  // As the beams: every near pair on its own (in parallel), the list-order sums (serial),
  // each polygon's force over its pairs in list order (in parallel).
  Polygons& P = poly;
  const double* wx = P.wx.data();
  const double* wy = P.wy.data();
  const double* px = P.x.data();
  const double* py = P.y.data();
  const double* rb = P.r_bound.data();
  const bool dissipative = contact.gamma_n > 0.0 || contact.mu > 0.0;
  PairResults& o = pair_out_;
  const std::size_t np = near_.size();
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads) if (threads > 1)
  for (std::size_t p = 0; p < np; ++p) {
    const auto [i, j] = near_[p];
    o.flags[p] = 0;
    const double ddx = px[j] - px[i], ddy = py[j] - py[i], rr = rb[i] + rb[j];
    if (!(ddx * ddx + ddy * ddy < rr * rr)) continue;
    const std::uint32_t bi = P.vbeg[i], bj = P.vbeg[j];
    Overlap ov;
    const PairHint hint = pair_hints ? PairHint{near_ei_[p], near_ej_[p], shallow_.data() + bj, ri2_[i]} : PairHint{};
    if (!convex_overlap(wx + bi, wy + bi, static_cast<int>(P.vbeg[i + 1] - bi), px[i], py[i], wx + bj, wy + bj,
                        static_cast<int>(P.vbeg[j + 1] - bj), px[j], py[j], ov, hint)) {
      continue;
    }
    std::uint8_t flags = kPairOverlaps;
    const double inv_Lc = 0.5 * (P.inv_r[i] + P.inv_r[j]);
    ContactForce f;
    double P_diss = 0.0;
    if (contact.potential) {
      bool contained = false;
      f = potential_contact(ov, px[i], py[i], px[j], py[j], contact.yh, inv_Lc, near_inv_l_[p], contained);
      if (contained) flags |= kPairContained;
      if (dissipative) {
        // The damping and friction act along the gradient's direction (from i to j).
        const double inv_f = f.fn > 0.0 ? 1.0 / f.fn : 0.0;
        ov.nx = f.fn > 0.0 ? f.fx * inv_f : 1.0;
        ov.ny = f.fn > 0.0 ? f.fy * inv_f : 0.0;
      }
    } else {
      f = elastic_contact(ov, px[i], py[i], px[j], py[j], contact.yh, inv_Lc);
    }
    if (dissipative) {
      // Relative velocity of j with respect to i at the overlap centroid.
      const double rix = ov.cx - px[i], riy = ov.cy - py[i];
      const double rjx = ov.cx - px[j], rjy = ov.cy - py[j];
      const double vrx = (P.vx[j] - P.w[j] * rjy) - (P.vx[i] - P.w[i] * riy);
      const double vry = (P.vy[j] + P.w[j] * rjx) - (P.vy[i] + P.w[i] * rix);
      const double vn = vrx * ov.nx + vry * ov.ny;  // > 0: separating
      const double m_eff = P.m[i] * P.m[j] / (P.m[i] + P.m[j]);
      // Damping never makes the normal force attractive.
      const double fd = std::max(-contact.gamma_n * m_eff * vn, -f.fn);
      const double fn_total = f.fn + fd;
      const double tx = -ov.ny, ty = ov.nx;
      const double vt = vrx * tx + vry * ty;
      // Regularised Coulomb friction: viscous below the slip speed, mu F_n above it. The
      // viscous coefficient mu F_n / v_slip is capped at kFrictionRate m_eff / dt, which
      // keeps the explicit step stable (the slip speed is raised where F_n is large).
      const double c_visc = std::min(contact.mu * fn_total / contact.v_slip, kFrictionRate * m_eff / dt);
      const double ft = std::clamp(-c_visc * vt, -contact.mu * fn_total, contact.mu * fn_total);
      const double ex = fd * ov.nx + ft * tx, ey = fd * ov.ny + ft * ty;  // extra force on j
      f.fx += ex;
      f.fy += ey;
      f.tq_j += rjx * ey - rjy * ex;
      f.tq_i -= rix * ey - riy * ex;
      P_diss = -(fd * vn + ft * vt);
    }
    // f is the force on j; i receives -f.
    o.fx_i[p] = -f.fx;
    o.fy_i[p] = -f.fy;
    o.T_i[p] = f.tq_i;
    o.T_j[p] = f.tq_j;
    o.U[p] = f.energy;
    o.P_diss[p] = P_diss;
    o.flags[p] = flags;
  }
  double U = 0.0, P_diss = 0.0;
  bool touch = false;
  contacts.clear();
  for (std::size_t p = 0; p < np; ++p) {
    const std::uint8_t fl = o.flags[p];
    if (fl == 0) continue;
    const auto [i, j] = near_[p];
    contacts.emplace_back(i, j);
    touch = touch || (P.body[i] != P.body[j]);
    contained_contacts += (fl & kPairContained) != 0;
    U += o.U[p];
    P_diss += o.P_diss[p];
  }
  double* fx = P.fx.data();
  double* fy = P.fy.data();
  double* tq = P.tq.data();
  const std::uint32_t* beg = pair_inc_beg_.data();
  const std::uint32_t* inc = pair_inc_.data();
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) {
    double ax = fx[k], ay = fy[k], at = tq[k];
    for (std::uint32_t q = beg[k]; q < beg[k + 1]; ++q) {
      const std::uint32_t p = inc[q] >> 1;
      if (o.flags[p] == 0) continue;
      if ((inc[q] & 1u) == 0) {  // k is the pair's i
        ax += o.fx_i[p];
        ay += o.fy_i[p];
        at += o.T_i[p];
      } else {
        ax -= o.fx_i[p];
        ay -= o.fy_i[p];
        at += o.T_j[p];
      }
    }
    fx[k] = ax;
    fy[k] = ay;
    tq[k] = at;
  }
  U_contacts = U;
  bodies_touch = touch;
  E_diss_contact += P_diss * dt;
}

void World::add_wall(const HalfPlaneWall& w) {
  const double len = std::hypot(w.normal.x, w.normal.y);
  if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(w.point.x) || !std::isfinite(w.point.y)) {
    throw std::invalid_argument("World::add_wall: the wall needs a finite point and a finite, non-zero normal");
  }
  walls.push_back({w.point, {w.normal.x / len, w.normal.y / len}});
}

void World::wall_pass() {
  // The wall is a rigid half-plane, the potential that of a polygon contact (MODEL.md
  // section 4) with the wall in the role of the partner: U = Y_p h A^2 / (2 L_c l) with A the
  // area of the polygon inside the wall, Y_p h = contact.yh, l = l_0 (the wall is no
  // tessellation neighbour), and 1/L_c = 1/r_k: the pair's (1/r_i + 1/r_j) / 2 taken against
  // an equal polygon, as the time-step estimate does. The force is its exact gradient
  // (wall_contact), so the ledger K + U_beams + U_contacts + E_R + E_diss stays closed: the
  // energy goes into U_contacts. Frictionless and elastic: gamma_n and mu do not act here.
  if (walls.empty()) return;
  Polygons& P = poly;
  double* fx = P.fx.data();
  double* fy = P.fy.data();
  double* tq = P.tq.data();
  const double* wx = P.wx.data();
  const double* wy = P.wy.data();
  const double inv_l = 1.0 / contact.l_0;
  const std::size_t n = P.size();
  double U = 0.0, Fx = 0.0, Fy = 0.0;
  bool touch = false;
  for (const HalfPlaneWall& W : walls) {
    const double qx = W.point.x, qy = W.point.y, nx = W.normal.x, ny = W.normal.y;
    for (std::size_t k = 0; k < n; ++k) {
      // Bounding circle first: most polygons are far from the wall.
      if (!(nx * (P.x[k] - qx) + ny * (P.y[k] - qy) < P.r_bound[k])) continue;
      const std::uint32_t b = P.vbeg[k];
      WallOverlap o;
      if (!wall_overlap(wx + b, wy + b, static_cast<int>(P.vbeg[k + 1] - b), P.x[k], P.y[k], qx, qy, nx, ny, o)) {
        continue;
      }
      touch = true;
      contained_contacts += o.contained;
      const WallForce f = wall_contact(o, P.x[k], P.y[k], nx, ny, contact.yh, P.inv_r[k], inv_l);
      fx[k] += f.fx;
      fy[k] += f.fy;
      tq[k] += f.tq;
      Fx += f.fx;
      Fy += f.fy;
      U += f.energy;
    }
  }
  U_contacts += U;
  wall_touch = touch;
  wall_force_ = {Fx, Fy};
}

void World::broad_phase() {
  const Polygons& P = poly;
  const std::size_t n = P.size();
  // The list holds every pair within r_i + r_j + skin at the build; it stays complete while
  // no polygon has moved more than skin / 2 (two such moves close a gap of at most skin).
  const double limit2 = 0.25 * skin_ * skin_;
  bool stale = false;
#pragma omp parallel for schedule(static) reduction(|| : stale) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = P.x[k] - x_built_[k], dy = P.y[k] - y_built_[k];
    stale = stale || !(dx * dx + dy * dy <= limit2);
  }
  if (!stale) return;
  broad_.build(P.x.data(), P.y.data(), n);
  near_.clear();
  near_inv_l_.clear();
  near_ei_.clear();
  near_ej_.clear();
  broad_.for_each_candidate(P.x.data(), P.y.data(), r_skin_.data(),
                            [&](std::uint32_t i, std::uint32_t j) { near_.emplace_back(i, j); });
  x_built_ = P.x;
  y_built_ = P.y;
  near_pair_attributes();
  ++near_list_builds;
}

void World::near_pair_attributes() {
  near_inv_l_.clear();
  near_ei_.clear();
  near_ej_.clear();
  for (const auto& [i, j] : near_) {
    const std::ptrdiff_t q = nb_index(i, j);
    if (q >= 0) {
      near_inv_l_.push_back(nb_inv_l_[static_cast<std::size_t>(q)]);
      near_ei_.push_back(nb_edge_[static_cast<std::size_t>(q)]);
      near_ej_.push_back(nb_edge_[static_cast<std::size_t>(nb_index(j, i))]);
    } else {
      near_inv_l_.push_back(1.0 / contact.l_0);
      near_ei_.push_back(-1);
      near_ej_.push_back(-1);
    }
  }
  build_pair_incidence();
}

// The checkpoint image of the state (docs/OUTPUTS.md, "A long run that survives"): everything
// a step reads that the constructor does not rebuild from the configuration. Scratch that each
// step overwrites before reading (per-item results, break lists, damping groups) is left out.
/// The fields of the checkpoint image after the polygons' arrays and the intact beams, in
/// one order for writing (Self = const World, B = BlobWriter) and reading (World, BlobReader).
template <class Self, class B>
void World::state_fields(Self& s, B& b) {
  b.pod(s.time);
  b.pod(s.steps);
  b.pod(s.dt);
  b.pod(s.E_R);
  b.pod(s.E_diss_contact);
  b.pod(s.E_diss_relax);
  b.pod(s.contained_contacts);
  b.pod(s.U_beams);
  b.pod(s.U_contacts);
  b.vec(s.breaks);
  b.vec(s.contacts);
  b.pod(s.bodies_touch);
  b.pod(s.wall_impulse);
  b.pod(s.wall_touch);
  b.pod(s.wall_force_);
  b.pod(s.near_list_builds);
  b.pod(s.profile);
  b.vec(s.x_built_);
  b.vec(s.y_built_);
  b.vec(s.near_);
}

void World::save_state(BlobWriter& b) const {
  const Polygons& P = poly;
  for (const auto* v : {&P.x, &P.y, &P.phi, &P.vx, &P.vy, &P.w, &P.fx, &P.fy, &P.tq, &P.wx, &P.wy}) b.vec(*v);
  b.vec(beams.id);
  state_fields(*this, b);
}

void World::load_state(BlobReader& b) {
  Polygons& P = poly;
  const std::size_t n = P.size();
  for (auto* v : {&P.x, &P.y, &P.phi, &P.vx, &P.vy, &P.w, &P.fx, &P.fy, &P.tq}) {
    b.vec(*v);
    if (v->size() != n) throw std::runtime_error("the checkpoint holds another number of polygons");
  }
  for (auto* v : {&P.wx, &P.wy}) {
    b.vec(*v);
    if (v->size() != P.lx.size()) throw std::runtime_error("the checkpoint holds polygons of other shapes");
  }
  std::vector<std::uint32_t> intact;
  b.vec(intact);
  // The intact beams, in the index order the constructor made and apply_breaks keeps.
  std::size_t next = 0;
  compact_beams([&](std::size_t r) {
    if (next < intact.size() && beams.id[r] == intact[next]) {
      ++next;
      return true;
    }
    return false;
  });
  if (next != intact.size()) throw std::runtime_error("the checkpoint names beams this configuration does not have");
  state_fields(*this, b);
  if (x_built_.size() != n || y_built_.size() != n) throw std::runtime_error("the checkpoint's near list is damaged");
  for (const auto& [i, j] : near_)
    if (i >= n || j >= n) throw std::runtime_error("the checkpoint's near list is damaged");
  near_pair_attributes();
}

std::ptrdiff_t World::nb_index(std::uint32_t i, std::uint32_t j) const {
  const auto* b = nb_j_.data() + nb_beg_[i];
  const auto* e = nb_j_.data() + nb_beg_[i + 1];
  const auto* it = std::lower_bound(b, e, j);
  return it != e && *it == j ? it - nb_j_.data() : -1;
}

double World::inv_l_of(std::uint32_t i, std::uint32_t j) const {
  const std::ptrdiff_t q = nb_index(i, j);
  return q >= 0 ? nb_inv_l_[static_cast<std::size_t>(q)] : 1.0 / contact.l_0;
}

void World::damp_internal(std::span<const std::int32_t> label, std::size_t count, double factor) {
  Polygons& P = poly;
  const std::size_t n = P.size();
  for (auto* v : {&g_m_, &g_x_, &g_y_, &g_vx_, &g_vy_, &g_L_, &g_I_}) v->assign(count, 0.0);
  // Centre of mass and momentum of every group.
  for (std::size_t k = 0; k < n; ++k) {
    const auto g = static_cast<std::size_t>(label[k]);
    const double m = P.m[k];
    g_m_[g] += m;
    g_x_[g] += m * P.x[k];
    g_y_[g] += m * P.y[k];
    g_vx_[g] += m * P.vx[k];
    g_vy_[g] += m * P.vy[k];
  }
  for (std::size_t g = 0; g < count; ++g) {
    const double inv = 1.0 / g_m_[g];
    g_x_[g] *= inv;
    g_y_[g] *= inv;
    g_vx_[g] *= inv;
    g_vy_[g] *= inv;
  }
  // Angular momentum and moment of inertia about the centre of mass (J_k included).
  for (std::size_t k = 0; k < n; ++k) {
    const auto g = static_cast<std::size_t>(label[k]);
    const double rx = P.x[k] - g_x_[g], ry = P.y[k] - g_y_[g];
    const double ux = P.vx[k] - g_vx_[g], uy = P.vy[k] - g_vy_[g];
    g_L_[g] += P.m[k] * (rx * uy - ry * ux) + P.J[k] * P.w[k];
    g_I_[g] += P.m[k] * (rx * rx + ry * ry) + P.J[k];
  }
  // Relative motion decays; the energy it carried goes to E_diss_relax. Every group keeps
  // its centre-of-mass velocity and its angular momentum.
  double dK = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto g = static_cast<std::size_t>(label[k]);
    const double Omega = g_L_[g] / g_I_[g];
    const double rx = P.x[k] - g_x_[g], ry = P.y[k] - g_y_[g];
    const double vrx = g_vx_[g] - Omega * ry, vry = g_vy_[g] + Omega * rx;  // rigid velocity at x_k
    const double dvx = P.vx[k] - vrx, dvy = P.vy[k] - vry, dw = P.w[k] - Omega;
    const double K0 = P.m[k] * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k];
    P.vx[k] = vrx + factor * dvx;
    P.vy[k] = vry + factor * dvy;
    P.w[k] = Omega + factor * dw;
    const double K1 = P.m[k] * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k];
    dK += 0.5 * (K0 - K1);
  }
  E_diss_relax += dK;
}

void World::compute_forces() {
  compute_forces_keep_released();
  drop_released_forces();
}

void World::drop_released_forces() {
  for (const Released& r : released_) {
    poly.fx[r.i] -= r.fx_i;
    poly.fy[r.i] -= r.fy_i;
    poly.fx[r.j] += r.fx_i;
    poly.fy[r.j] += r.fy_i;
    poly.tq[r.i] -= r.T_i;
    poly.tq[r.j] -= r.T_j;
  }
  released_.clear();
}

void World::compute_forces_keep_released() {
  Polygons& P = poly;
  std::fill(P.fx.begin(), P.fx.end(), 0.0);
  std::fill(P.fy.begin(), P.fy.end(), 0.0);
  std::fill(P.tq.begin(), P.tq.end(), 0.0);
  update_vertices();
  if (!profiling) {
    beams_and_breaking();
    broad_phase();
    contact_pass();
    wall_pass();
    return;
  }
  auto t0 = Clock::now();
  beams_and_breaking();
  profile.beams += seconds_since(t0);
  t0 = Clock::now();
  broad_phase();
  profile.broad_phase += seconds_since(t0);
  t0 = Clock::now();
  contact_pass();
  wall_pass();  // timed with the contacts
  profile.contacts += seconds_since(t0);
}

void World::step() {
  Polygons& P = poly;
  const std::size_t n = P.size();
  const double h = 0.5 * dt;
  const auto t0 = profiling ? Clock::now() : Clock::time_point{};
  // The walls do not move: what the polygons gain from them in each half-kick, h F_wall of
  // the state it uses, the walls lose, so polygons' momentum + wall_impulse is conserved.
  // (drop_released_forces touches beam forces only: wall_force_ is the walls' alone.)
  if (!walls.empty()) wall_impulse = wall_impulse - h * wall_force_;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) {
    P.vx[k] += h * P.fx[k] * P.inv_m[k];
    P.vy[k] += h * P.fy[k] * P.inv_m[k];
    P.w[k] += h * P.tq[k] * P.inv_J[k];
    P.x[k] += dt * P.vx[k];
    P.y[k] += dt * P.vy[k];
    P.phi[k] += dt * P.w[k];
  }
  time += dt;
  ++steps;
  if (profiling) profile.integrate += seconds_since(t0);
  compute_forces_keep_released();
  const auto t1 = profiling ? Clock::now() : Clock::time_point{};
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < n; ++k) {
    P.vx[k] += h * P.fx[k] * P.inv_m[k];
    P.vy[k] += h * P.fy[k] * P.inv_m[k];
    P.w[k] += h * P.tq[k] * P.inv_J[k];
  }
  if (!walls.empty()) wall_impulse = wall_impulse - h * wall_force_;
  drop_released_forces();
  if (profiling) profile.integrate += seconds_since(t1);
}

double World::kinetic_energy() const {
  const Polygons& P = poly;
  double K = 0.0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    K += 0.5 * (P.m[k] * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k]);
  }
  return K;
}

EnergySample World::ledger(double E_0) const {
  EnergySample l;
  l.time = time;
  l.K = kinetic_energy();
  l.U_beams = U_beams;
  l.U_contacts = U_contacts;
  l.E_R = E_R;
  l.E_diss = E_diss();
  l.E_diss_contact = E_diss_contact;
  l.E_diss_relax = E_diss_relax;
  l.E_0 = E_0;
  l.broken = static_cast<std::uint32_t>(breaks.size());
  return l;
}

}  // namespace fragsim
