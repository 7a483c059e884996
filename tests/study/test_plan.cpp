// fragsim study --plan N (study/plan.cpp): the cost of what a study has left, before it runs
// and from its store once it has run, without writing anything.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fragsim/config/config.hpp"
#include "fragsim/study/study.hpp"
#include "study/study_fixtures.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* kTiny = testing_study::kTinyStudy;

using Plan = testing_study::StudyFolderTest;

std::size_t tasks_of(const StudyPlan& p, const std::string& stage) {
  for (const auto& s : p.stages)
    if (s.name == stage) return s.tasks;
  return 999;
}

TEST_F(Plan, CostsTheStudyBeforeItRunsAndRefinesFromItsStoreAfter) {
  const fs::path file = dir_ / "tiny.toml";
  std::ofstream(file) << kTiny;
  StudyRequest rq;
  rq.study_file = file;
  rq.out_dir = dir_ / "s";
  rq.report = false;
  rq.jobs = 2;
  const StudyPlan before = plan_study(rq, 3);
  EXPECT_FALSE(fs::exists(rq.out_dir)) << "the plan wrote the study folder";
  EXPECT_EQ(before.workers, 2);
  EXPECT_EQ(before.threads, 1);
  EXPECT_EQ(tasks_of(before, "calibration"), 2u);
  EXPECT_EQ(tasks_of(before, "threshold"), 2u);
  EXPECT_EQ(tasks_of(before, "events"), 12u);
  EXPECT_EQ(before.calibrated_on, 0u);
  EXPECT_GT(before.cpu_seconds, 0.0);
  // Two workers: the wall time is between half the CPU time and all of it.
  EXPECT_GE(before.wall_seconds, 0.5 * before.cpu_seconds);
  EXPECT_LT(before.wall_seconds, before.cpu_seconds);
  EXPECT_GT(before.memory_per_rank, 30e6);
  EXPECT_GT(before.store_bytes, 14 * 700.0);
  const StudyPlan one = plan_study(rq, 1);  // -j 2 on this machine: the same two workers
  EXPECT_EQ(one.workers, 2);
  EXPECT_NEAR(one.wall_seconds, before.wall_seconds, 1e-9 * before.wall_seconds);
  // The allocation: 3 ranks x 1 thread under MPI; the 2 workers on this machine.
  EXPECT_NEAR(before.allocation_core_hours, 3.0 * before.wall_seconds / 3600.0, 1e-12);
  EXPECT_NEAR(one.allocation_core_hours, 2.0 * one.wall_seconds / 3600.0, 1e-12);

  const StudyResult done = run_study_folder(rq);
  ASSERT_EQ(done.events_failed, 0u);
  const StudyPlan after = plan_study(rq, 3);
  EXPECT_EQ(after.events_stored, 14u);
  EXPECT_EQ(after.calibrated_on, 14u);
  EXPECT_EQ(tasks_of(after, "events"), 0u);
  EXPECT_EQ(tasks_of(after, "threshold"), 0u);
  EXPECT_EQ(after.cpu_seconds, 0.0);
  EXPECT_GT(after.cpu_seconds_stored, 0.0);
  EXPECT_THAT(plan_text(after), HasSubstr("refined from the 14 events in the store"));
  EXPECT_THROW(plan_study(rq, 0), ConfigError);
}

TEST_F(Plan, CommandLinePrintsThePlanAndRefusesZeroRanks) {
  const std::string bin = FRAGSIM_BINARY, out = (dir_ / "plan.txt").string(), err = (dir_ / "err.txt").string();
  const std::string cmd = bin + " study --preset sizes --plan 16 --out " + (dir_ / "sizes").string() + " > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("on 16 MPI ranks: 15 compute"));
  EXPECT_THAT(text, HasSubstr("CPU time left"));
  EXPECT_THAT(text, HasSubstr("wall time on 16 ranks"));
  EXPECT_THAT(text, HasSubstr("memory"));
  EXPECT_FALSE(fs::exists(dir_ / "sizes")) << "--plan wrote the study folder";
  const int bad = std::system((bin + " study --preset sizes --plan 0 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(bad), 2);
  std::ifstream e(err);
  const std::string msg((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  EXPECT_THAT(msg, HasSubstr("--plan 0"));
  EXPECT_THAT(msg, HasSubstr("at least 1"));
}

}  // namespace
}  // namespace fragsim
