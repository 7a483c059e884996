#pragma once
// Shared by the study tests: the refusal of a study text, a fresh folder per test, and a
// study run by the binary and killed with SIGKILL once its store holds what a test waits for.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "fragsim/analysis/study_analysis.hpp"
#include "fragsim/config/config.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fragsim::testing_study {

/// A study of 14 events (2 calibration, 12 on the grid) and 2 threshold searches, seconds.
inline const char* const kTinyStudy = R"([study]
name = "tiny"
radii = [3.0, 4.0]
eta = [0.2, 0.5, 1.0]
n_events = 2
calibration_events = 2
threshold_events = 1
picture_eta = []
)";

/// An analysis.json that `fragsim analyze` wrote, read into StudyAnalysis and written back: the
/// same file, with nothing left untyped (every member it writes is in a table of fields).
inline void expect_analysis_round_trips(const std::filesystem::path& file) {
  std::ifstream in(file);
  ASSERT_TRUE(in.good()) << file;
  const nlohmann::json j = nlohmann::json::parse(in);
  const StudyAnalysis a = study_analysis_from_json(j);
  EXPECT_TRUE(a.rest.empty()) << "members no table names: " << a.rest.dump();
  EXPECT_TRUE(analysis_json(a).dump(2) == j.dump(2)) << file;
}

/// The message with which parse_study refuses `text`; empty when it accepts it.
inline std::string refusal(const std::string& text) {
  try {
    parse_study(text, "s.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// A test with its own empty folder dir_, removed afterwards.
class StudyFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fragsim_study_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

/// How a study run by kill_study_when ended.
struct KilledStudy {
  bool killed = false;  ///< SIGKILL was sent before the study finished
  int status = 0;       ///< of waitpid
};

/// Runs `FRAGSIM_BINARY study FILE -q -j 1 --out OUT` and sends SIGKILL as soon as `ready`
/// holds for its store (looked at every 5 ms, for at most 20 s).
inline KilledStudy kill_study_when(const std::string& file, const std::filesystem::path& out, const StudyDef& s,
                                   const std::function<bool(ResultsStore&)>& ready) {
  const std::string bin = FRAGSIM_BINARY;
  KilledStudy k;
  const pid_t child = fork();
  if (child < 0) return k;
  if (child == 0) {
    execl(bin.c_str(), bin.c_str(), "study", file.c_str(), "-q", "-j", "1", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::filesystem::path db = out / "results.db";
  for (int n = 0; n < 4000 && !k.killed; ++n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!std::filesystem::exists(db)) continue;
    try {
      ResultsStore peek = ResultsStore::open(db, study_hash(s), study_to_toml(s), false, std::chrono::milliseconds(50));
      if (ready(peek)) {
        kill(child, SIGKILL);
        k.killed = true;
      }
    } catch (const StoreError&) {
      // being created or locked right now: look again
    }
  }
  waitpid(child, &k.status, 0);
  return k;
}

}  // namespace fragsim::testing_study
