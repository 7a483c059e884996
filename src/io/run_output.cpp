#include "fragsim/outputs.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "fragsim/picture.hpp"
#include "fragsim/snapshot.hpp"
#include "fragsim/version.hpp"
#include "io/atomic_file.hpp"
#include "fragsim/config.hpp"

namespace fragsim {

namespace {

using nlohmann::json;

json derived_json(const RunResult& r) {
  return {
      {"setup", r.setup},             {"N_c_breakable", r.N_c_breakable},
      {"M_eff_g", r.M_eff},
      {"polygons_A", r.polygons_A},   {"polygons_B", r.polygons_B},
      {"N_c_A", r.N_c_A},             {"N_c_B", r.N_c_B},
      {"N_c", r.N_c_A + r.N_c_B},     {"M_A_g", r.M_A},
      {"M_B_g", r.M_B},               {"M_tot_g", r.M_A + r.M_B},
      {"E_0_erg", r.E_0},             {"dt_s", r.dt},
      {"dt_estimate_s", r.dt_estimate}, {"wave_time_s", r.wave_time},
      {"t_quiet_s", r.t_quiet},       {"t_cap_s", r.t_cap},
      {"t_1_s", r.t_1},               {"gamma_per_s", r.gamma},
  };
}

json phase_json(const PhaseEnd& p) {
  return json{{"time_s", p.time}, {"rule", p.rule}, {"E_R_erg", p.E_R}, {"broken", p.broken},
              {"fragments", p.fragments}};
}

json run_json(const RunResult& r, bool include_wall_time) {
  json run = {{"steps", r.steps},
              {"t_sim_s", r.t_sim},
              {"relax", r.relax},
              {"relaxed", r.relaxed},
              {"end", r.end.rule},
              {"end_s", r.end.time},
              {"wave_crossings", r.wave_time > 0 ? r.t_sim / r.wave_time : 0.0},
              {"first_contact_s", r.first_contact},
              {"phase1", phase_json(r.phase1)},
              {"at_end", phase_json(r.end)},
              {"breaks_phase2", r.breaks_phase2},
              {"contained_contacts", r.contained_contacts}};
  if (include_wall_time) {
    run["wall_s"] = r.wall;
    run["polygon_steps_per_s"] = r.wall > 0 ? static_cast<double>(r.steps) * (r.polygons_A + r.polygons_B) / r.wall : 0.0;
  }
  return run;
}

json ledger_json(const RunResult& r) {
  const EnergySample& e = r.final_energy;
  const auto rel = [&](double x) { return r.E_0 > 0 ? x / r.E_0 : 0.0; };
  return {{"E_0_erg", r.E_0},
          {"K_erg", e.K},
          {"U_beams_erg", e.U_beams},
          {"U_contacts_erg", e.U_contacts},
          {"E_R_erg", e.E_R},
          {"E_diss_erg", e.E_diss},
          {"E_diss_contact_erg", e.E_diss_contact},
          {"E_diss_relax_erg", e.E_diss_relax},
          {"error_erg", e.error()},
          {"K_rel", rel(e.K)},
          {"U_beams_rel", rel(e.U_beams)},
          {"U_contacts_rel", rel(e.U_contacts)},
          {"E_R_rel", rel(e.E_R)},
          {"E_diss_rel", rel(e.E_diss)},
          {"rel_error", std::fabs(rel(e.error()))},
          {"max_rel_error", r.max_rel_error}};
}

json outcome_json(const RunResult& r) {
  const std::uint32_t broken = r.broken_A + r.broken_B;
  return {{"E_R_erg", r.E_R},
          {"eps_R", r.E_0 > 0 ? r.E_R / r.E_0 : 0.0},
          {"broken", broken},
          {"broken_A", r.broken_A},
          {"broken_B", r.broken_B},
          {"E_R_per_break_erg", broken > 0 ? r.E_R / broken : 0.0},
          {"fragments", r.fragments.size()},
          // The wall is immovable: the bodies' momentum plus this impulse is conserved.
          {"wall_impulse_g_cm_s", {r.wall_impulse_x, r.wall_impulse_y}}};
}

// body: 0 = disc A (the block, the single disc), 1 = disc B (the projectile), as in the store, the
// VTK files, frames.bin and Python; summary.json and breaks.csv wrote "A" and "B" before.
json fragment_json(const Fragment& f) {
  return {{"body", static_cast<int>(f.body)},
          {"mass_g", f.mass},
          {"polygons", f.polygons},
          {"vx_cm_s", f.vx},
          {"vy_cm_s", f.vy},
          {"cx_cm", f.cx},
          {"cy_cm", f.cy},
          {"kinetic_erg", f.kinetic},
          {"spin_rad_s", f.spin},
          {"K_rot_erg", f.K_rot}};
}

/// The run's eta, the study's control variable (docs/STUDY.md section 1): eta = sqrt(E_0 / E_b),
/// E_b = N_c_breakable E_s, with the E_s of the study the run comes from; without one, the formula
/// and why there is no value.
json eta_json(const RunResult& r, const StudyOfRun* study) {
  constexpr char kFormula[] =
      "eta = sqrt(E_0_erg / (N_c_breakable E_s)) = v0 / sqrt(2 N_c_breakable E_s / M_eff_g), E_s the energy per "
      "broken beam of a study's calibration (docs/STUDY.md section 1)";
  json j = {{"formula", kFormula}, {"E_0_erg", r.E_0}, {"N_c_breakable", r.N_c_breakable}};
  if (study != nullptr && study->E_s > 0.0 && r.N_c_breakable > 0) {
    j["value"] = std::sqrt(r.E_0 / (static_cast<double>(r.N_c_breakable) * study->E_s));
    j["E_s_erg"] = study->E_s;
    j["study"] = study->name;
  } else {
    j["value"] = nullptr;
    j["E_s_erg"] = nullptr;
    j["reason"] =
        "not a run of a study, so no E_s is calibrated for it: with a study's E_s (its analysis.json \"E_s\"), "
        "eta = sqrt(E_0_erg / (N_c_breakable E_s))";
  }
  return j;
}

}  // namespace

nlohmann::json run_summary(const RunConfig& cfg, const RunResult& r, bool include_wall_time, const StudyOfRun* study) {
  json s;
  s["code_version"] = std::string(code_version());
  s["inputs"] = config_to_json(cfg);
  s["derived"] = derived_json(r);
  s["run"] = run_json(r, include_wall_time);
  s["ledger"] = ledger_json(r);
  s["outcome"] = outcome_json(r);
  s["eta"] = eta_json(r, study);
  json frags = json::array();
  for (const Fragment& f : r.fragments) frags.push_back(fragment_json(f));
  s["fragments"] = frags;
  if (include_wall_time) {
    s["profile_s"] = {{"beams", r.profile_beams},
                      {"contacts", r.profile_contacts},
                      {"broad_phase", r.profile_broad},
                      {"integrate", r.profile_integrate}};
  }
  return s;
}

void write_summary(const std::filesystem::path& path, const nlohmann::json& summary) {
  write_file_atomically(path, summary.dump(2) + '\n');
}

void write_energy_csv(const std::filesystem::path& path, const RunResult& r) {
  AtomicFile file(path);
  std::ofstream& out = file.stream();
  out.precision(17);
  out << "time_s,K_erg,U_beams_erg,U_contacts_erg,E_R_erg,E_diss_erg,E_diss_relax_erg,total_erg,error_erg,rel_error,"
         "broken\n";
  for (const EnergySample& e : r.energy) {
    const double total = e.K + e.U_beams + e.U_contacts + e.E_R + e.E_diss;
    out << e.time << ',' << e.K << ',' << e.U_beams << ',' << e.U_contacts << ',' << e.E_R << ',' << e.E_diss << ','
        << e.E_diss_relax << ',' << total << ',' << e.error() << ',' << (r.E_0 > 0 ? std::fabs(e.error()) / r.E_0 : 0.0) << ',' << e.broken
        << '\n';
  }
  file.commit();
}

void write_breaks_csv(const std::filesystem::path& path, const RunResult& r) {
  AtomicFile file(path);
  std::ofstream& out = file.stream();
  out.precision(17);
  out << "time_s,step,beam,i,j,body,eps,theta_i_rad,theta_j_rad,U_erg,x_cm,y_cm\n";
  for (const BreakRecord& b : r.breaks) {
    out << b.time << ',' << b.step << ',' << b.beam << ',' << b.i << ',' << b.j << ',' << static_cast<int>(b.body)
        << ',' << b.eps << ',' << b.theta_i << ',' << b.theta_j << ',' << b.U << ',' << b.x << ',' << b.y << '\n';
  }
  file.commit();
}

std::string run_title(const RunConfig& cfg) {
  const CollisionDef& c = cfg.collision;
  const std::string& kind = cfg.setup.kind;
  char buf[200];
  if (kind == "wall") {
    std::snprintf(buf, sizeof buf, "wall at %g deg: R = %g cm, v0 = %g cm/s", cfg.wall.alpha_deg, c.R_A, c.v0);
  } else if (kind == "explosion") {
    std::snprintf(buf, sizeof buf, "explosion, r_0 = %g R: R = %g cm, v0 = %g cm/s", cfg.explosion.r0_rel, c.R_A, c.v0);
  } else if (kind == "projectile") {
    std::snprintf(buf, sizeof buf, "%s projectile R_B = %g cm on a %g x %g cm block: v0 = %g cm/s",
                  cfg.projectile.rigid ? "rigid" : "breakable", c.radius_B(), cfg.projectile.block_width(c.R_A),
                  cfg.projectile.block_height(c.R_A), c.v0);
  } else {
    std::snprintf(buf, sizeof buf, "R = %g cm, v0 = %g cm/s", c.R_A, c.v0);
  }
  return buf;
}

void write_final_pictures(const std::filesystem::path& dir, const RunConfig& cfg, const Snapshot& final_state) {
  PictureOptions opt;
  char t[48];
  std::snprintf(t, sizeof t, ", t = %.3g s", final_state.time);
  opt.title = run_title(cfg) + t;
  write_picture_svg(final_state, dir / "final.svg", opt);
  write_picture_png(final_state, dir / "final.png", opt);
}

}  // namespace fragsim
