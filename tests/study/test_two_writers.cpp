// Two `fragsim study` processes on the same folder: the second is refused at once, with a
// message that says why and what to do, and the first completes the store (docs/RELIABILITY.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "run_cli.hpp"
#include "study/store.hpp"
#include "study/study.hpp"

namespace fs = std::filesystem;

namespace fragsim {
namespace {

const char* kStudy = R"([study]
name = "two"
radii = [3.0, 4.0]
eta = [0.3, 0.5, 0.7, 1.0, 1.5]
n_events = 4
calibration_events = 2
threshold_events = 1
picture_eta = []
)";

/// True while another process holds the study folder's lock.
bool locked(const fs::path& lock) {
  const int fd = ::open(lock.c_str(), O_RDWR);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

TEST(TwoWriters, SecondStudyOnTheSameFolderIsRefusedAndTheFirstCompletes) {
  const fs::path dir = fs::temp_directory_path() / ("fragsim_two_writers_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "two.toml";
  std::ofstream(file) << kStudy;
  const fs::path out = dir / "out";
  const pid_t first = fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    execl(FRAGSIM_BINARY, FRAGSIM_BINARY, "study", file.c_str(), "-q", "-j", "1", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  bool running = false;
  for (int k = 0; k < 2000 && !running; ++k) {
    running = locked(out / "results.db.lock");
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(running) << "the first study never took its lock";
  const auto second = testing::run_cli("study " + file.string() + " -q -j 1 --out " + out.string());
  EXPECT_EQ(second.code, 2) << second.output;
  EXPECT_THAT(second.output, ::testing::HasSubstr("another fragsim study is running"));
  EXPECT_THAT(second.output, ::testing::HasSubstr("--out"));
  int status = 0;
  waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // The first study's store is complete: 2 calibration + 2 radii x 5 values x 4 events.
  const StudyDef def = parse_study(kStudy, "two");
  ResultsStore st = ResultsStore::open(out / "results.db", study_hash(def), study_to_toml(def), false);
  EXPECT_EQ(st.size(), 42u);
  EXPECT_FALSE(locked(out / "results.db.lock")) << "the lock ends with its process";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragsim
