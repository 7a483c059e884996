#pragma once
// A field of a record named once, as a path of member pointers: the tables of fields (the
// event's in src/study/event_fields.hpp, summary.json's in src/output/run_output.cpp) hold one
// Member per row, and every reader and writer of the table goes through it.
#include <type_traits>
#include <utility>

namespace fragsim {

/// Where a field lives in a record: a member, or a member of a member (an EventRecord's
/// final ledger K is r.final_energy.K), reached by following member pointers. m(r) is the
/// field of r, a reference of r's constness.
template <class Record, class T>
struct Member {
  using type = T;
  T& (*ref)(Record&);
  T& operator()(Record& r) const { return ref(r); }
  const T& operator()(const Record& r) const { return ref(const_cast<Record&>(r)); }  // read only
};

/// r.*M0.*M1... (members of a base class of Record included).
template <auto M, auto... Ms, class R>
constexpr auto& follow(R& r) {
  if constexpr (sizeof...(Ms) == 0) {
    return r.*M;
  } else {
    return follow<Ms...>(r.*M);
  }
}

/// The field r.*M0.*M1... of a Record: member<EventRecord, &RunResult::final_energy, &EnergySample::K>.
template <class Record, auto... Ms>
inline constexpr Member<Record, std::remove_reference_t<decltype(follow<Ms...>(std::declval<Record&>()))>>
    member{[](Record& r) -> auto& { return follow<Ms...>(r); }};

}  // namespace fragsim
