// The record of a finished run (fragsim/run/event.hpp).
#include <cmath>
#include <utility>

#include "fracture/breaking.hpp"
#include "fragsim/run/event.hpp"
#include "fragsim/base/version.hpp"

namespace fragsim {

EventRecord event_record(const RunConfig& cfg, RunResult r) {
  EventRecord e;
  static_cast<RunResult&>(e) = std::move(r);  // the run's result is the record's: no copy by field
  e.code_version = std::string(code_version());
  e.v0 = cfg.collision.v0;
  e.M_tot = e.M_A + e.M_B;
  e.broken = e.broken_A + e.broken_B;
  e.ledger_error = e.final_energy.error();
  // The split of K over the fragments, and the jets, in the centre-of-mass frame.
  double P_x = 0.0, P_y = 0.0, M = 0.0;
  for (const Fragment& f : e.fragments) {
    P_x += f.mass * f.vx;
    P_y += f.mass * f.vy;
    M += f.mass;
  }
  const double ux = M > 0.0 ? P_x / M : 0.0, uy = M > 0.0 ? P_y / M : 0.0;
  const double v_jet = EventRecord::kJetSpeed * std::fabs(e.v0);
  double K_frag = 0.0;
  for (const Fragment& f : e.fragments) {
    e.K_trans += 0.5 * f.mass * (f.vx * f.vx + f.vy * f.vy);
    e.K_rot += f.K_rot;
    K_frag += f.kinetic;
    if (std::hypot(f.vx - ux, f.vy - uy) > v_jet) {
      ++e.jet_fragments;
      e.jet_mass += f.mass;
      e.jet_K += f.kinetic;
    }
  }
  e.K_internal = K_frag - e.K_trans - e.K_rot;
  // The breaking modes: the larger of the two terms of the load (MODEL.md section 3).
  const BreakRule rule =
      BreakRule::of(cfg.material.t_eps, cfg.material.t_theta_deg, cfg.material.break_in_compression);
  for (const BreakRecord& b : e.breaks) {
    e.breaks_bending += rule.bend_term(b.theta_i, b.theta_j) > rule.stretch_term(b.eps) ? 1 : 0;
    e.breaks_compression += b.eps < 0.0 ? 1 : 0;
  }
  return e;
}

}  // namespace fragsim
