// The thread pool that runs a study's tasks: every task once, results handed to the
// consumer on the calling thread, and a consumer that fails (the store on a full disk)
// stops the pool instead of leaving it waiting for tasks nobody will start.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "study/parallel.hpp"

namespace fragsim {
namespace {

std::vector<std::string> numbered(int n) {
  std::vector<std::string> tasks;
  for (int i = 0; i < n; ++i) tasks.push_back(std::to_string(i));
  return tasks;
}

TEST(Parallel, EveryTaskRunsOnceAndItsResultReachesTheConsumerOnTheCallingThread) {
  const auto tasks = numbered(40);
  const auto caller = std::this_thread::get_id();
  for (int jobs : {1, 2, 5}) {
    std::multiset<std::size_t> seen;
    run_tasks_here(
        tasks, jobs, [](const std::string& t) { return "r" + t; },
        [&](std::size_t i, const std::string& result, const std::string& error) {
          EXPECT_EQ(std::this_thread::get_id(), caller);
          EXPECT_EQ(result, "r" + tasks[i]);
          EXPECT_TRUE(error.empty());
          seen.insert(i);
        });
    ASSERT_EQ(seen.size(), tasks.size()) << jobs << " jobs";
    for (std::size_t i = 0; i < tasks.size(); ++i) EXPECT_EQ(seen.count(i), 1u) << "task " << i;
  }
}

TEST(Parallel, AnExceptionInATaskBecomesItsErrorText) {
  std::vector<std::string> errors(3);
  run_tasks_here(
      numbered(3), 2,
      [](const std::string& t) -> std::string {
        if (t == "1") throw std::runtime_error("task 1 broke");
        return t;
      },
      [&](std::size_t i, const std::string&, const std::string& error) { errors[i] = error; });
  EXPECT_EQ(errors[0], "");
  EXPECT_EQ(errors[1], "task 1 broke");
  EXPECT_EQ(errors[2], "");
}

TEST(Parallel, AFailingConsumerStopsThePoolAndItsErrorReachesTheCaller) {
  // Found on a full disk: the store threw on the first result, the pool stopped handing out
  // tasks but kept waiting for all of them, and the study hung for ever.
  for (int jobs : {1, 2, 4}) {
    std::atomic<int> started{0};
    int consumed = 0;
    const auto run = [&] {
      run_tasks_here(
          numbered(50), jobs,
          [&](const std::string& t) {
            ++started;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            return t;
          },
          [&](std::size_t, const std::string&, const std::string&) {
            ++consumed;
            throw std::runtime_error("disk full");
          });
    };
    // Without the fix this hangs: give it 60 s, then fail the whole test binary rather
    // than wait for ctest's 15 minute timeout.
    auto done = std::async(std::launch::async, [&]() -> std::string {
      try {
        run();
      } catch (const std::runtime_error& e) {
        return e.what();
      }
      return "no exception";
    });
    if (done.wait_for(std::chrono::seconds(60)) != std::future_status::ready) {
      ADD_FAILURE() << "the pool still waits 60 s after its consumer failed (" << jobs << " jobs)";
      std::fflush(stdout);
      std::_Exit(1);
    }
    EXPECT_EQ(done.get(), "disk full") << jobs << " jobs";
    EXPECT_EQ(consumed, 1) << jobs << " jobs";
    EXPECT_LT(started.load(), 50) << "every task ran although the consumer failed on the first";
  }
}

}  // namespace
}  // namespace fragsim
