// Outputs are never half written: each file appears complete under its name or not at
// all, and a full disk is an error that says so (io/atomic_file.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace fragsim {
namespace {

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fragsim_atomic_" + std::to_string(::getpid()) + "_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    if (mounted_) umount(dir_.c_str());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (mounted_) umount(dir_.c_str());
    fs::remove_all(dir_);
  }
  /// A 64 KiB tmpfs on dir_, or false where mounting is not allowed (not root).
  bool mount_small_disk() {
    mounted_ = mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=64k") == 0;
    return mounted_;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
  bool mounted_ = false;
};

TEST_F(AtomicFileTest, CommitPutsTheWholeFileInPlaceAndNoTemporaryRemains) {
  {
    AtomicFile f(dir_ / "a.txt");
    f.stream() << "first line\n";
    EXPECT_FALSE(fs::exists(dir_ / "a.txt")) << "the name must not appear before the file is complete";
    f.stream() << "second line\n";
    f.commit();
  }
  EXPECT_EQ(read(dir_ / "a.txt"), "first line\nsecond line\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, WithoutCommitThePreviousFileIsKept) {
  write_file_atomically(dir_ / "a.txt", "old\n");
  try {
    AtomicFile f(dir_ / "a.txt");
    f.stream() << "new, but the writer fails half way";
    throw std::runtime_error("writer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read(dir_ / "a.txt"), "old\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, MissingFolderNamesThePath) {
  try {
    write_file_atomically(dir_ / "no" / "such" / "a.txt", "x");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr((dir_ / "no" / "such" / "a.txt").string()));
  }
}

TEST_F(AtomicFileTest, FullDiskIsAnErrorAndThePreviousFileIsKept) {
  if (!mount_small_disk()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root)";
  write_file_atomically(dir_ / "a.txt", "old\n");
  try {
    write_file_atomically(dir_ / "a.txt", std::string(1 << 20, 'x'));  // 1 MiB on a 64 KiB disk
    ADD_FAILURE() << "a write to a full disk succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::AnyOf(HasSubstr("the disk is full"), HasSubstr("disk full?")));
  }
  EXPECT_EQ(read(dir_ / "a.txt"), "old\n");
  EXPECT_EQ(entries(), 1u);
}

/// fragsim run of two R = 3 cm discs into dir; its exit status and output.
std::pair<int, std::string> small_run(const fs::path& dir, const std::string& extra) {
  const std::string cmd = std::string(FRAGSIM_BINARY) + " run " + FRAGSIM_SOURCE_DIR +
                          "/examples/reference.toml --set collision.R_A=3 --set collision.v0=2000 " + extra +
                          " -q --out " + dir.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST_F(AtomicFileTest, RunOnAFullDiskExitsNonZeroSayingSo) {
  if (!mount_small_disk()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root)";
  // Few energy samples, so the resource guard lets the run start; the pictures (60 kB of
  // SVG alone) then fill the 64 KiB disk.
  const auto [code, out] = small_run(dir_ / "run", "--set run.sample_every=1000000");
  EXPECT_NE(code, 0) << out;
  EXPECT_THAT(out, ::testing::AnyOf(HasSubstr("the disk is full"), HasSubstr("disk full?")));
  // Whatever was written is whole: no temporary is left, and the summary parses.
  for (const auto& e : fs::directory_iterator(dir_ / "run")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  ASSERT_TRUE(fs::exists(dir_ / "run" / "summary.json")) << "the summary comes before the pictures";
  std::ifstream in(dir_ / "run" / "summary.json");
  EXPECT_FALSE(nlohmann::json::parse(in, nullptr, false).is_discarded());
}

TEST_F(AtomicFileTest, RunWhoseOutputsCannotFitIsRefusedBeforeItStarts) {
  if (!mount_small_disk()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root)";
  // The default sampling to the time cap makes an energy.csv of about 0.4 MB.
  const auto [code, out] = small_run(dir_ / "run", "");
  EXPECT_EQ(code, 2) << out;
  EXPECT_THAT(out, HasSubstr("run.sample_every"));
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(AtomicFileTest, KilledRunLeavesNoSummaryOrACompleteOne) {
  // SIGKILL at 12 moments spread over 1.2 times the length of an uninterrupted run (timed
  // first, so a slow machine or a sanitizer build moves the moments with it): before, during
  // and after the writing of the outputs. Each time, every output under its own name is
  // complete.
  const std::string cfg = std::string(FRAGSIM_SOURCE_DIR) + "/examples/reference.toml";
  const auto start = [&](const fs::path& out) {
    const pid_t child = fork();
    if (child == 0) {
      execl(FRAGSIM_BINARY, FRAGSIM_BINARY, "run", cfg.c_str(), "--set", "collision.R_A=3", "--set",
            "collision.v0=2000", "-q", "--out", out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    return child;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t whole = start(dir_ / "whole");
  ASSERT_GE(whole, 0);
  int status = 0;
  waitpid(whole, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto length = std::chrono::steady_clock::now() - t0;
  int with_summary = 0;
  for (int k = 0; k < 12; ++k) {
    const fs::path out = dir_ / ("run" + std::to_string(k));
    const pid_t child = start(out);
    ASSERT_GE(child, 0);
    const auto when = length * (1.2 * k / 11.0);
    std::this_thread::sleep_for(when);
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    if (!fs::exists(out / "summary.json")) continue;
    ++with_summary;
    std::ifstream in(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(when).count();
    EXPECT_FALSE(j.is_discarded()) << "torn summary after a kill at " << ms << " ms";
    // The summary is written after the data: they are there, whole.
    EXPECT_TRUE(fs::exists(out / "energy.csv"));
    EXPECT_TRUE(fs::exists(out / "breaks.csv"));
  }
  EXPECT_GT(with_summary, 0) << "no run got as far as its summary: the kills were all too early";
}

}  // namespace
}  // namespace fragsim
