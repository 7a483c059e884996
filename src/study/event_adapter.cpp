// Adapter from stored event records to the analysis input; see event_adapter.hpp.
#include "study/event_adapter.hpp"

#include "study/runner.hpp"

#include <cmath>

namespace fragsim::analysis {

std::vector<Event> events_from_records(std::span<const EventRecord> records, std::optional<double> E_s) {
  std::vector<Event> out;
  out.reserve(records.size());
  for (const EventRecord& r : records) {
    Event e;
    e.R = r.key.R;
    e.point = r.key.eta_index;
    e.eta = r.eta_nominal;
    const double M = std::isfinite(r.M_eff) ? r.M_eff : r.M_A + r.M_B;
    if (E_s && *E_s > 0.0 && r.v0 > 0.0 && r.N_c_breakable > 0 && M > 0.0) {
      e.eta = eta_for(r.v0, r.N_c_breakable, M, *E_s);
    }
    e.E_0 = r.E_0;
    e.E_R = r.E_R;
    e.M_tot = r.M_tot;
    e.fragments.reserve(r.fragments.size());
    double polygons = 0.0;
    for (const Fragment& f : r.fragments) {
      e.fragments.push_back(Piece{f.body, f.mass});
      polygons += f.polygons;
    }
    if (polygons > 0.0) e.unit_mass = r.M_tot / polygons;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace fragsim::analysis
