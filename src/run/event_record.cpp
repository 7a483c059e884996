// The record of a finished run (fragsim/event.hpp).
#include <cmath>

#include "fracture/breaking.hpp"
#include "fragsim/event.hpp"
#include "fragsim/version.hpp"

namespace fragsim {

EventRecord event_record(const RunConfig& cfg, const RunResult& r) {
  EventRecord e;
  e.code_version = std::string(code_version());
  e.N_c = r.N_c_breakable;
  e.M_A = r.M_A;
  e.M_eff = r.M_eff;
  e.M_B = r.M_B;
  e.M_tot = r.M_A + r.M_B;
  e.E_0 = r.E_0;
  e.E_R = r.E_R;
  e.broken = r.broken_A + r.broken_B;
  e.K = r.final_energy.K;
  e.U_beams = r.final_energy.U_beams;
  e.U_contacts = r.final_energy.U_contacts;
  e.E_diss = r.final_energy.E_diss;
  e.E_diss_relax = r.final_energy.E_diss_relax;
  e.ledger_error = r.final_energy.error();
  e.max_rel_error = r.max_rel_error;
  e.t_sim = r.t_sim;
  e.wave_time = r.wave_time;
  e.steps = r.steps;
  e.wall = r.wall;
  e.relaxed = r.relaxed;
  e.end_rule = r.end.rule;
  e.phase1_time = r.phase1.time;
  e.phase1_rule = r.phase1.rule;
  e.phase1_E_R = r.phase1.E_R;
  e.phase1_broken = r.phase1.broken;
  e.phase1_fragments = r.phase1.fragments;
  e.breaks_phase2 = r.breaks_phase2;
  e.contained_contacts = r.contained_contacts;
  e.v0 = cfg.collision.v0;
  // The split of K over the fragments, and the jets, in the centre-of-mass frame.
  double P_x = 0.0, P_y = 0.0, M = 0.0;
  for (const Fragment& f : r.fragments) {
    P_x += f.mass * f.vx;
    P_y += f.mass * f.vy;
    M += f.mass;
  }
  const double ux = M > 0.0 ? P_x / M : 0.0, uy = M > 0.0 ? P_y / M : 0.0;
  const double v_jet = EventRecord::kJetSpeed * std::fabs(e.v0);
  double K_frag = 0.0;
  e.fragments = r.fragments;
  for (const Fragment& f : r.fragments) {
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
  for (const BreakRecord& b : r.breaks) {
    e.breaks_bending += rule.bend_term(b.theta_i, b.theta_j) > rule.stretch_term(b.eps) ? 1 : 0;
    e.breaks_compression += b.eps < 0.0 ? 1 : 0;
  }
  return e;
}

}  // namespace fragsim
