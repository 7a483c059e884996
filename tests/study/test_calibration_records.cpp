// The calibration of E_s from stored events, and the jets of an event record, each on
// records made by hand so that the expected value is known exactly (STUDY.md section 1).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "event_fixtures.hpp"
#include "study/runner.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fs = std::filesystem;

namespace fragsim {
namespace {

TEST(Calibration, EsIsTheTotalReleasedEnergyOverTheTotalBrokenBeamsOfTheCalibrationEvents) {
  // Two calibration events are already in the store (as after a kill): E_R = 3e6 and 5e6
  // erg, 2 and 3 broken beams, and a phase-1 E_R that differs from E_R (breaks in the
  // relaxation phase). E_s = (3e6 + 5e6) / (2 + 3) = 1.6e6 erg, exactly.
  const StudyDef def = parse_study("[study]\nradii = [3.0]\neta = [0.4]\nn_events = 1\ncalibration_events = 2\n"
                                   "threshold_events = 0\npicture_eta = []\n",
                                   "calibration");
  const fs::path db = fs::temp_directory_path() / ("fragsim_calibration_" + std::to_string(::getpid()) + ".db");
  fs::remove(db);
  {
    ResultsStore st = ResultsStore::open(db, study_hash(def), study_to_toml(def), true);
    const double E_R[2] = {3e6, 5e6};
    const std::uint32_t broken[2] = {2, 3};
    for (int j = 0; j < 2; ++j) {
      EventRecord r = testing_events::make_event(def.seed + j, 2, 3.0, -1, study_hash(def));
      r.E_R = E_R[j];
      r.broken = broken[j];
      r.phase1.E_R = 0.25 * E_R[j];
      r.phase1.broken = 1;
      st.put(r);
    }
    const StudyOutcome out = run_study(def, st, {});
    EXPECT_EQ(out.E_s_calibration, 8e6 / 5.0);
    EXPECT_EQ(std::stod(st.get_meta("E_s_calibration").value()), 8e6 / 5.0);
  }
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(db.string() + ext);
}

TEST(Records, JetsAreFastInTheCentreOfMassFrame) {
  // Three fragments drifting together at 500 cm/s, v0 = 100 cm/s, so a jet is faster than
  // 2 v0 = 200 cm/s relative to the centre of mass. The centre of mass moves at
  // (100 * 500 + 1 * 750 + 1 * 500) / 102 = 502.45 cm/s: only the fragment at 750 cm/s
  // (247.5 cm/s relative) is a jet; the other two move with the centre of mass.
  RunConfig cfg;
  cfg.collision.v0 = 100.0;
  RunResult r;
  r.fragments = {Fragment{}, Fragment{}, Fragment{}};
  const double mass[3] = {100.0, 1.0, 1.0}, vx[3] = {500.0, 750.0, 500.0};
  for (int k = 0; k < 3; ++k) {
    r.fragments[k].mass = mass[k];
    r.fragments[k].vx = vx[k];
    r.fragments[k].polygons = 1;
    r.fragments[k].kinetic = 0.5 * mass[k] * vx[k] * vx[k];
  }
  const EventRecord e = record_of(EventKey{"h", 0, 3.0, 0, 1}, 0.5, r, cfg);
  EXPECT_EQ(e.jet_fragments, 1u);
  EXPECT_DOUBLE_EQ(e.jet_mass, 1.0);
  EXPECT_DOUBLE_EQ(e.jet_K, 0.5 * 750.0 * 750.0);
}

}  // namespace
}  // namespace fragsim
