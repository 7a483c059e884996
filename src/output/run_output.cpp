#include "fragsim/output/outputs.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "fragsim/io/picture.hpp"
#include "fragsim/base/snapshot.hpp"
#include "fragsim/base/version.hpp"
#include "base/member.hpp"
#include "io/atomic_file.hpp"
#include "fragsim/config/config.hpp"
#include "setup/setup.hpp"

namespace fragsim {

namespace {

using nlohmann::json;

/// A member of summary.json of a run: its section, its key (which says its unit) and its
/// value. A row is one member: of<&RunResult::x> for a member of the result, a function for
/// what is derived from it.
struct SummaryField {
  const char* section;
  const char* key;
  json (*value)(const RunResult&);
  bool wall_time = false;  ///< a wall-clock figure: left out when the summary must be deterministic
};

/// The value of the member path Ms... of a record, as JSON.
template <auto... Ms, class Record>
json of(const Record& r) {
  return follow<Ms...>(r);
}

double rel(const RunResult& r, double x) { return r.E_0 > 0 ? x / r.E_0 : 0.0; }
std::uint32_t broken(const RunResult& r) { return r.broken_A + r.broken_B; }

/// The end of a phase, {"time_s", "rule", "E_R_erg", "broken", "fragments"}.
template <PhaseEnd RunResult::*P>
json phase_of(const RunResult& r) {
  const PhaseEnd& p = r.*P;
  return json{{"time_s", p.time}, {"rule", p.rule}, {"E_R_erg", p.E_R}, {"broken", p.broken},
              {"fragments", p.fragments}};
}

using RR = RunResult;
using ES = EnergySample;

const SummaryField kSummaryFields[] = {
    // What the set-up and the time step make of the configuration, known before the run.
    {"derived", "setup", of<&RR::setup>},
    {"derived", "N_c_breakable", of<&RR::N_c_breakable>},
    {"derived", "M_eff_g", of<&RR::M_eff>},
    {"derived", "polygons_A", of<&RR::polygons_A>},
    {"derived", "polygons_B", of<&RR::polygons_B>},
    {"derived", "N_c_A", of<&RR::N_c_A>},
    {"derived", "N_c_B", of<&RR::N_c_B>},
    {"derived", "N_c", [](const RR& r) -> json { return r.N_c_A + r.N_c_B; }},
    {"derived", "M_A_g", of<&RR::M_A>},
    {"derived", "M_B_g", of<&RR::M_B>},
    {"derived", "M_tot_g", [](const RR& r) -> json { return r.M_A + r.M_B; }},
    {"derived", "E_0_erg", of<&RR::E_0>},
    {"derived", "dt_s", of<&RR::dt>},
    {"derived", "dt_estimate_s", of<&RR::dt_estimate>},
    {"derived", "wave_time_s", of<&RR::wave_time>},
    {"derived", "t_quiet_s", of<&RR::t_quiet>},
    {"derived", "t_cap_s", of<&RR::t_cap>},
    {"derived", "t_1_s", of<&RR::t_1>},
    {"derived", "gamma_per_s", of<&RR::gamma>},
    // The run and its end (MODEL.md section 7).
    {"run", "steps", of<&RR::steps>},
    {"run", "t_sim_s", of<&RR::t_sim>},
    {"run", "relax", of<&RR::relax>},
    {"run", "relaxed", of<&RR::relaxed>},
    {"run", "end", of<&RR::end, &PhaseEnd::rule>},
    {"run", "end_s", of<&RR::end, &PhaseEnd::time>},
    {"run", "wave_crossings", [](const RR& r) -> json { return r.wave_time > 0 ? r.t_sim / r.wave_time : 0.0; }},
    {"run", "first_contact_s", of<&RR::first_contact>},
    {"run", "phase1", phase_of<&RR::phase1>},
    {"run", "at_end", phase_of<&RR::end>},
    {"run", "breaks_phase2", of<&RR::breaks_phase2>},
    {"run", "contained_contacts", of<&RR::contained_contacts>},
    {"run", "wall_s", of<&RR::wall>, true},
    {"run", "polygon_steps_per_s",
     [](const RR& r) -> json {
       return r.wall > 0 ? static_cast<double>(r.steps) * (r.polygons_A + r.polygons_B) / r.wall : 0.0;
     },
     true},
    // The final ledger (MODEL.md section 9), absolute and relative to E_0.
    {"ledger", "E_0_erg", of<&RR::E_0>},
    {"ledger", "K_erg", of<&RR::final_energy, &ES::K>},
    {"ledger", "U_beams_erg", of<&RR::final_energy, &ES::U_beams>},
    {"ledger", "U_contacts_erg", of<&RR::final_energy, &ES::U_contacts>},
    {"ledger", "E_R_erg", of<&RR::final_energy, &ES::E_R>},
    {"ledger", "E_diss_erg", of<&RR::final_energy, &ES::E_diss>},
    {"ledger", "E_diss_contact_erg", of<&RR::final_energy, &ES::E_diss_contact>},
    {"ledger", "E_diss_relax_erg", of<&RR::final_energy, &ES::E_diss_relax>},
    {"ledger", "error_erg", [](const RR& r) -> json { return r.final_energy.error(); }},
    {"ledger", "K_rel", [](const RR& r) -> json { return rel(r, r.final_energy.K); }},
    {"ledger", "U_beams_rel", [](const RR& r) -> json { return rel(r, r.final_energy.U_beams); }},
    {"ledger", "U_contacts_rel", [](const RR& r) -> json { return rel(r, r.final_energy.U_contacts); }},
    {"ledger", "E_R_rel", [](const RR& r) -> json { return rel(r, r.final_energy.E_R); }},
    {"ledger", "E_diss_rel", [](const RR& r) -> json { return rel(r, r.final_energy.E_diss); }},
    {"ledger", "rel_error", [](const RR& r) -> json { return std::fabs(rel(r, r.final_energy.error())); }},
    {"ledger", "max_rel_error", of<&RR::max_rel_error>},
    // What broke.
    {"outcome", "E_R_erg", of<&RR::E_R>},
    {"outcome", "eps_R", [](const RR& r) -> json { return r.E_0 > 0 ? r.E_R / r.E_0 : 0.0; }},
    {"outcome", "broken", [](const RR& r) -> json { return broken(r); }},
    {"outcome", "broken_A", of<&RR::broken_A>},
    {"outcome", "broken_B", of<&RR::broken_B>},
    {"outcome", "E_R_per_break_erg", [](const RR& r) -> json { return broken(r) > 0 ? r.E_R / broken(r) : 0.0; }},
    {"outcome", "fragments", [](const RR& r) -> json { return r.fragments.size(); }},
    // The wall is immovable: the bodies' momentum plus this impulse is conserved.
    {"outcome", "wall_impulse_g_cm_s", [](const RR& r) -> json { return {r.wall_impulse_x, r.wall_impulse_y}; }},
    // Where the wall time went.
    {"profile_s", "beams", of<&RR::profile_beams>, true},
    {"profile_s", "contacts", of<&RR::profile_contacts>, true},
    {"profile_s", "broad_phase", of<&RR::profile_broad>, true},
    {"profile_s", "integrate", of<&RR::profile_integrate>, true},
};

/// A member of each fragment of summary.json. body: 0 = disc A (the block, the single disc),
/// 1 = disc B (the projectile), as in the store, the VTK files, frames.bin and Python;
/// summary.json and breaks.csv wrote "A" and "B" before.
struct FragmentJsonField {
  const char* key;
  json (*value)(const Fragment&);
};

const FragmentJsonField kSummaryFragmentFields[] = {
    {"body", of<&Fragment::body>},         {"mass_g", of<&Fragment::mass>},
    {"polygons", of<&Fragment::polygons>}, {"vx_cm_s", of<&Fragment::vx>},
    {"vy_cm_s", of<&Fragment::vy>},        {"cx_cm", of<&Fragment::cx>},
    {"cy_cm", of<&Fragment::cy>},          {"kinetic_erg", of<&Fragment::kinetic>},
    {"spin_rad_s", of<&Fragment::spin>},   {"K_rot_erg", of<&Fragment::K_rot>},
};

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
  for (const SummaryField& f : kSummaryFields) {
    if (include_wall_time || !f.wall_time) s[f.section][f.key] = f.value(r);
  }
  s["eta"] = eta_json(r, study);
  json frags = json::array();
  for (const Fragment& g : r.fragments) {
    json& j = frags.emplace_back(json::object());
    for (const FragmentJsonField& f : kSummaryFragmentFields) j[f.key] = f.value(g);
  }
  s["fragments"] = frags;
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

std::string run_title(const RunConfig& cfg) { return make_setup(cfg.setup.kind)->title(cfg); }

void write_final_pictures(const std::filesystem::path& dir, const RunConfig& cfg, const Snapshot& final_state) {
  PictureOptions opt;
  char t[48];
  std::snprintf(t, sizeof t, ", t = %.3g s", final_state.time);
  opt.title = run_title(cfg) + t;
  write_picture_svg(final_state, dir / "final.svg", opt);
  write_picture_png(final_state, dir / "final.png", opt);
}

}  // namespace fragsim
