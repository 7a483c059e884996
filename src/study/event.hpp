#pragma once
// The study's helpers over event records (fragsim/run/event.hpp).
#include <limits>

#include "fragsim/run/event.hpp"

namespace fragsim {

inline const EventRecord& record_ref(const EventRecord& e) { return e; }
inline const EventRecord& record_ref(const EventRecord* e) { return *e; }

/// The energy per broken beam of a set of events, sum E_R / sum N_broken over those that
/// `keep` accepts (STUDY.md section 1: the calibration's E_s, or a diagnostic of the grid)
/// (unit: erg); NaN when none of them broke a beam. `events` holds records or pointers.
template <class Events, class Keep>
double energy_per_break(const Events& events, Keep keep) {
  double ER = 0.0, NB = 0.0;
  for (const auto& x : events) {
    const EventRecord& e = record_ref(x);
    if (!keep(e)) continue;
    ER += e.E_R;
    NB += e.broken;
  }
  return NB > 0.0 ? ER / NB : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace fragsim
