// The cost model of a study's tasks (study/cost.hpp): the schedule it simulates, its
// calibration from stored events, the longest-first order.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/output/resources.hpp"
#include "study/cost.hpp"
#include "study/study.hpp"

namespace fragsim {
namespace {

const char* kStudy = R"([study]
name = "cost"
radii = [3.0, 6.0]
eta = [0.2, 0.5, 1.0]
n_events = 2
calibration_events = 1
threshold_events = 1
picture_eta = []
)";

std::string event_task(double R, int eta_index, double eta) {
  return nlohmann::json{{"kind", "event"}, {"hash", "h"}, {"variant", 0}, {"R", R}, {"eta_index", eta_index},
                        {"seed", 1}, {"eta", eta}, {"v0", 0.0}, {"E_s", 1.0}}
      .dump();
}

TEST(CostSchedule, ListSchedulingInTheGivenOrder) {
  const std::vector<double> none(4, 0.0);
  // Longest first on two workers: 4 | 3, then 2 on the second (at 3), 1 on the first (at 4): 5.
  EXPECT_DOUBLE_EQ(simulate_schedule({4, 3, 2, 1}, none, 2), 5.0);
  // Shortest first: 1 | 2, then 3 at 1 (ends 4), 4 at 2 (ends 6): the long task starts last.
  EXPECT_DOUBLE_EQ(simulate_schedule({1, 2, 3, 4}, none, 2), 6.0);
  // One worker: the sum; more workers than tasks: the longest.
  EXPECT_DOUBLE_EQ(simulate_schedule({1, 2, 3, 4}, none, 1), 10.0);
  EXPECT_DOUBLE_EQ(simulate_schedule({1, 2, 3, 4}, none, 16), 4.0);
}

TEST(CostSchedule, RankZeroBoundsTheMakespanWhenItIsTheBottleneck) {
  // 1000 tasks of 1 ms on 100 workers would take 10 ms; rank 0's 1 ms per result makes it 1 s.
  const std::vector<double> d(1000, 1e-3), o(1000, 1e-3);
  double busy = 0.0;
  const double t = simulate_schedule(d, o, 100, &busy);
  EXPECT_NEAR(busy, 1.0, 1e-9);
  EXPECT_GE(t, 1.0);
  EXPECT_LT(t, 1.01);
  // With a free rank 0 the same tasks take their list-scheduling time.
  EXPECT_NEAR(simulate_schedule(d, std::vector<double>(1000, 0.0), 100), 10e-3, 1e-12);
}

TEST(CostModel, CalibrationRecoversTheCoefficientsOfSyntheticEvents) {
  const StudyDef def = parse_study(kStudy, "cost");
  // Events made by a known model: 2e-6 s per polygon-step, crossings = 4 + 6 eta, 1.5 times
  // the estimate's steps per crossing.
  std::vector<StoredTiming> stored;
  std::uint64_t seed = 1;
  for (double R : def.radii) {
    RunConfig c = def.base;
    c.collision.R_A = R;
    c.collision.R_B = 0.0;
    const ResourceEstimate e = estimate_resources(c);
    for (int i = 0; i < 3; ++i) {
      StoredTiming t;
      t.key = {"h", 0, R, i, seed++};
      t.eta_nominal = def.eta[static_cast<std::size_t>(i)];
      const double crossings = 4.0 + 6.0 * t.eta_nominal;
      t.wave_time = e.wave_time;
      t.t_sim = crossings * e.wave_time;
      t.steps = static_cast<std::uint64_t>(std::llround(1.5 * crossings * e.wave_time / e.dt));
      t.wall = 2e-6 * e.polygons * static_cast<double>(t.steps);
      t.n_fragments = 10;
      stored.push_back(t);
    }
  }
  const CostModel m = calibrate_cost_model(def, stored);
  EXPECT_EQ(m.calibrated_on, stored.size());
  EXPECT_NEAR(m.seconds_per_polygon_step, 2e-6, 2e-6 * 1e-3);
  EXPECT_NEAR(m.steps_scale, 1.5, 1e-3);
  EXPECT_NEAR(m.crossings_0, 4.0, 1e-9);
  EXPECT_NEAR(m.crossings_per_eta, 6.0, 1e-9);
  // A stored grid point's cost is its own events' mean; its CPU time comes back.
  const TaskCost c = event_cost(def, m, 0, 6.0, 2, 1.0);
  EXPECT_NEAR(c.cpu_seconds, stored[5].wall, 1e-3 * stored[5].wall);
  // No events: the prior, untouched.
  const CostModel prior = calibrate_cost_model(def, {});
  EXPECT_EQ(prior.calibrated_on, 0u);
  EXPECT_EQ(prior.seconds_per_polygon_step, CostModel{}.seconds_per_polygon_step);
}

TEST(CostModel, LongestFirstPutsTheBigAndTheFastEventsFirst) {
  const StudyDef def = parse_study(kStudy, "cost");
  const CostModel m;
  std::vector<std::string> tasks = {event_task(3.0, 0, 0.2), event_task(3.0, 2, 1.0), event_task(6.0, 0, 0.2),
                                    event_task(6.0, 2, 1.0)};
  order_longest_first(def, m, tasks);
  auto at = [&](std::size_t k) {
    const auto j = nlohmann::json::parse(tasks[k]);
    return std::pair<double, int>(j.at("R"), j.at("eta_index"));
  };
  EXPECT_EQ(at(0), (std::pair<double, int>(6.0, 2)));
  EXPECT_EQ(at(1), (std::pair<double, int>(6.0, 0)));
  EXPECT_EQ(at(2), (std::pair<double, int>(3.0, 2)));
  EXPECT_EQ(at(3), (std::pair<double, int>(3.0, 0)));
  // An event of twice the radius costs about 2^3 as much (polygons R^2, steps R).
  const double ratio = event_cost(def, m, 0, 6.0, 0, 0.5).cpu_seconds / event_cost(def, m, 0, 3.0, 0, 0.5).cpu_seconds;
  EXPECT_GT(ratio, 5.0);
  EXPECT_LT(ratio, 11.0);
  // Threads: Amdahl's law with the measured serial fraction; one thread is no speedup.
  EXPECT_DOUBLE_EQ(thread_speedup(m, 1), 1.0);
  EXPECT_NEAR(thread_speedup(m, 2), 1.61, 0.01);
}

}  // namespace
}  // namespace fragsim
