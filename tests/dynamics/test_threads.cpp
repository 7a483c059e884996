// The thread count of run.threads = 0 (src/dynamics/threads.hpp): OMP_NUM_THREADS or every
// core, never more than one thread per kPolygonsPerThread polygons, never fewer than one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "dynamics/threads.hpp"

namespace fragsim {
namespace {

/// Sets OMP_NUM_THREADS for one scope and puts back what was there.
class OmpEnv {
 public:
  explicit OmpEnv(const char* value) {
    if (const char* old = std::getenv("OMP_NUM_THREADS")) old_ = old;
    if (value) setenv("OMP_NUM_THREADS", value, 1);
    else unsetenv("OMP_NUM_THREADS");
  }
  ~OmpEnv() {
    if (old_) setenv("OMP_NUM_THREADS", old_->c_str(), 1);
    else unsetenv("OMP_NUM_THREADS");
  }
  OmpEnv(const OmpEnv&) = delete;
  OmpEnv& operator=(const OmpEnv&) = delete;

 private:
  std::optional<std::string> old_;
};

TEST(ThreadRule, OmpNumThreadsIsTheCeilingWhenSet) {
  const std::size_t many = 64 * kPolygonsPerThread;
  {
    OmpEnv env("3");
    EXPECT_EQ(automatic_threads(many), 3);
  }
  {
    OmpEnv env("1");
    EXPECT_EQ(automatic_threads(many), 1);
  }
  {
    OmpEnv env("5,2");  // a nested list: the first level is this run's
    EXPECT_EQ(automatic_threads(many), 5);
  }
}

TEST(ThreadRule, WithoutAUsableOmpNumThreadsEveryCore) {
  const std::size_t many = 4096 * kPolygonsPerThread;
  for (const char* v : {static_cast<const char*>(nullptr), "", "0", "-2", "two", "3x"}) {
    OmpEnv env(v);
    EXPECT_EQ(automatic_threads(many), available_cores()) << (v ? v : "(unset)");
  }
  EXPECT_GE(available_cores(), 1);
}

TEST(ThreadRule, NoMoreThreadsThanTheLatticeCanKeepBusy) {
  OmpEnv env("8");
  EXPECT_EQ(automatic_threads(0), 1);
  EXPECT_EQ(automatic_threads(1), 1);
  EXPECT_EQ(automatic_threads(kPolygonsPerThread - 1), 1);
  EXPECT_EQ(automatic_threads(2 * kPolygonsPerThread - 1), 1);
  EXPECT_EQ(automatic_threads(2 * kPolygonsPerThread), 2);
  EXPECT_EQ(automatic_threads(5 * kPolygonsPerThread + 7), 5);
  EXPECT_EQ(automatic_threads(100 * kPolygonsPerThread), 8);
}

TEST(ThreadRule, APositiveRequestIsKeptWhateverTheSize) {
  OmpEnv env("2");
  EXPECT_EQ(resolve_threads(3, 10), 3);
  EXPECT_EQ(resolve_threads(1, 100 * kPolygonsPerThread), 1);
  EXPECT_EQ(resolve_threads(0, 100 * kPolygonsPerThread), 2);
  EXPECT_EQ(resolve_threads(0, 10), 1);
}

}  // namespace
}  // namespace fragsim
