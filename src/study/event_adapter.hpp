#pragma once
// Thin adapter from the study's stored event records (study/event.hpp) to the plain
// analysis input of stats.hpp, so that the analysis core depends on nothing else.
#include <optional>
#include <span>
#include <vector>

#include "analysis/stats.hpp"
#include "study/event.hpp"

namespace fragsim::analysis {

/// One analysis event per record: R = key.R, point = key.eta_index, E_0, E_R, M_tot,
/// fragments (body, mass).
/// eta: with E_s (the calibrated energy per broken beam, STUDY.md section 1) every event's eta
/// is recomputed from its own v0, N_c and masses, inverting
/// v0 = eta sqrt(2 N_c E_s / (M_A + M_B)); without it (or when the record lacks v0,
/// N_c or masses) the record's eta_nominal is used.
std::vector<Event> events_from_records(std::span<const EventRecord> records, std::optional<double> E_s = std::nullopt);

}  // namespace fragsim::analysis
