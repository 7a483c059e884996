// An event travels between threads and MPI ranks as JSON text: every field arrives
// as it left, bit for bit, non-finite doubles included.
#include <gtest/gtest.h>

#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "study/event_fields.hpp"
#include "study/event_fixtures.hpp"
#include "study/runner.hpp"

namespace fragsim {
namespace {

using namespace testing_events;

TEST(StudyEventJson, EveryFieldRoundTrips) {
  for (const std::uint64_t i : {0u, 1u, 6u, 7u}) {
    SCOPED_TRACE("event " + std::to_string(i));
    const EventRecord e = make_event(i, i % 4, 10.0 + static_cast<double>(i), static_cast<int>(i) - 1);
    const EventRecord back = event_from_json(event_to_json(e));
    expect_same(back, e);
  }
}

TEST(StudyEventJson, NonFiniteAndExtremeValuesRoundTrip) {
  EventRecord e = make_event(3, 2, 1.0 / 3.0, 2);
  e.key.seed = std::numeric_limits<std::uint64_t>::max();
  e.ledger_error = std::numeric_limits<double>::quiet_NaN();
  e.max_rel_error = std::numeric_limits<double>::infinity();
  e.phase1.E_R = -std::numeric_limits<double>::infinity();
  e.final_energy.E_diss_relax = -0.0;
  e.wave_time = std::numeric_limits<double>::denorm_min();
  e.phase1.time = -1.0;  // the phase did not end
  e.fragments[1].vx = std::numeric_limits<double>::quiet_NaN();
  e.fragments[1].spin = std::numeric_limits<double>::quiet_NaN();  // a fragment read from a schema-3 store
  e.fragments[0].K_rot = -0.0;
  e.fragments[0].cx = std::numeric_limits<double>::infinity();
  e.fragments[0].kinetic = std::numeric_limits<double>::denorm_min();
  e.fragments[1].cy = -std::numeric_limits<double>::max();
  e.contained_contacts = std::numeric_limits<std::uint64_t>::max();
  e.breaks_phase2 = std::numeric_limits<std::uint32_t>::max();
  e.end.rule = EventRecord::kTimeCapRule;
  e.relaxed = false;
  const EventRecord back = event_from_json(event_to_json(e));
  expect_same(back, e);
  EXPECT_TRUE(back.capped());
}

TEST(StudyEventJson, CarriesEveryStoredColumnByItsName) {
  const nlohmann::json j = nlohmann::json::parse(event_to_json(make_event(5, 1)));
  for (const EventField& f : kEventFields) EXPECT_TRUE(j.contains(f.column)) << f.column;
  EXPECT_EQ(j.at("end_rule"), "time cap");
  EXPECT_EQ(j.at("phase1_broken"), 125);
  EXPECT_EQ(j.at("contained_contacts"), 1'000'000'000'065u);
  // Each fragment: one value per field of kStoredFragmentFields, every field of a Fragment.
  ASSERT_EQ(j.at("fragments").size(), 1u);
  EXPECT_EQ(j.at("fragments")[0].size(), std::size(kStoredFragmentFields));
  EXPECT_EQ(std::size(kStoredFragmentFields), 10u);
}

TEST(StudyEventJson, AMissingFieldIsAnError) {
  nlohmann::json j = nlohmann::json::parse(event_to_json(make_event(5, 1)));
  j.erase("phase1_rule");
  EXPECT_THROW(event_from_json(j.dump()), nlohmann::json::exception);
  // A fragment of five fields (a rank of a fragsim before schema 4) is refused, not half read.
  nlohmann::json k = nlohmann::json::parse(event_to_json(make_event(5, 2)));
  for (auto& f : k.at("fragments")) f.erase(f.begin() + 5, f.end());
  try {
    event_from_json(k.dump());
    ADD_FAILURE() << "a fragment of five fields was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a fragment has 5 fields, not 10"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fragsim
