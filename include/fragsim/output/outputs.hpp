#pragma once
// The files of one run: summary.json, energy.csv, breaks.csv.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "fragsim/base/params.hpp"
#include "fragsim/run/run.hpp"
#include "fragsim/base/snapshot.hpp"

namespace fragsim {

/// The study a run comes from (a study's final-state pictures): its name and calibrated E_s.
struct StudyOfRun {
  std::string name;
  double E_s = 0.0;  ///< the study's energy per broken beam, which fixes its eta axis (unit: erg)
};

/// The summary of a run: every input, the derived quantities, the ledger, the outcome, the run's eta
/// (its value with the E_s of `study`; without a study, null, the formula and why), the fragments
/// (body 0 = disc A, 1 = disc B). `include_wall_time` false leaves out every wall-clock figure (for
/// determinism checks).
nlohmann::json run_summary(const RunConfig& cfg, const RunResult& r, bool include_wall_time = true,
                           const StudyOfRun* study = nullptr);

void write_summary(const std::filesystem::path& path, const nlohmann::json& summary);
void write_energy_csv(const std::filesystem::path& path, const RunResult& r);
void write_breaks_csv(const std::filesystem::path& path, const RunResult& r);
/// The title of a run's pictures: "R = 20 cm, v0 = 1500 cm/s" for two discs, the set-up and
/// its geometry first for the others ("wall at 30 deg: R = 8 cm, v0 = 3000 cm/s").
std::string run_title(const RunConfig& cfg);
/// final.svg and final.png of the final state in `dir`, titled with run_title and the time.
void write_final_pictures(const std::filesystem::path& dir, const RunConfig& cfg, const Snapshot& final_state);

}  // namespace fragsim
