#pragma once
// Test events for the study pipeline: a deterministic EventRecord with a distinctive
// value in every field, and a field-by-field comparison (bit for bit for doubles).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "study/event.hpp"

namespace fragsim::testing_events {

inline const std::string kFixtureHash = "hash-a";

/// A deterministic event, its fields of distinct values (so that a field stored under
/// another's name shows), most depending on `i`, with `n_frag` fragments.
inline EventRecord make_event(std::uint64_t i, std::size_t n_frag, double R = 10.0, int eta_index = 0,
                              const std::string& hash = kFixtureHash, int variant = 0) {
  EventRecord r;
  r.key = {hash, variant, R, eta_index, i};
  const double x = static_cast<double>(i);
  r.eta_nominal = 0.1 + x / 7.0;
  r.v0 = 1234.5 + x / 3.0;
  r.code_version = "0.1.0+test" + std::to_string(i);
  r.N_c_breakable = static_cast<std::uint32_t>(1000 + i);
  r.M_A = 1.0 / 3.0 + x;
  r.M_B = 2.0 / 3.0 + x;
  r.M_tot = r.M_A + r.M_B;
  r.M_eff = r.M_tot * (1.0 + 1e-3 / (x + 1.0));
  r.E_0 = 1e7 * (x + 1.0) / 9.0;
  r.E_R = r.E_0 * 0.123456789;
  r.broken = static_cast<std::uint32_t>(7 * i);
  r.final_energy.K = std::sqrt(x + 2.0);
  r.final_energy.U_beams = 1e-300 * (x + 1.0);
  r.final_energy.U_contacts = -0.0;
  r.final_energy.E_diss = std::exp(x / 10.0);
  r.ledger_error = -1e-12 / (x + 1.0);
  r.max_rel_error = 3e-9;
  r.t_sim = 1e-3 * (x + 0.5);
  r.steps = 100000 + i;
  r.wall = 0.25 * x;
  r.final_energy.E_diss_relax = r.final_energy.E_diss / 4.0 + x;
  r.wave_time = 2e-5 * (x + 1.0) / 3.0;
  r.relaxed = i % 2 == 0;
  r.end.rule = r.relaxed ? "relaxed" : EventRecord::kTimeCapRule;
  r.phase1.time = r.t_sim * 0.4;
  r.phase1.rule = i % 3 == 0 ? "quiet" : "t_1";
  r.phase1.E_R = r.E_R * 0.9;
  r.phase1.broken = static_cast<std::uint32_t>(100 + 5 * i);
  r.phase1.fragments = static_cast<std::uint32_t>(200 + 3 * i);
  r.breaks_phase2 = static_cast<std::uint32_t>(300 + 2 * i);
  r.contained_contacts = 1'000'000'000'000 + 13 * i;
  r.K_trans = r.final_energy.K / 3.0;
  r.K_rot = r.final_energy.K / 5.0 + 1e-7 * x;
  r.K_internal = r.final_energy.K / 11.0 - 2e-9;
  r.jet_fragments = static_cast<std::uint32_t>(400 + 7 * i);
  r.jet_mass = 0.75 + x / 13.0;
  r.jet_K = r.E_0 / 17.0;
  r.breaks_bending = static_cast<std::uint32_t>(500 + 11 * i);
  r.breaks_compression = static_cast<std::uint32_t>(600 + 17 * i);
  for (std::size_t k = 0; k < n_frag; ++k) {
    const double y = static_cast<double>(k);
    Fragment& f = r.fragments.emplace_back();
    f.body = static_cast<int>(k % 2);
    f.mass = 10.0 / (y + 1.0) + x;
    f.polygons = static_cast<std::uint32_t>(k + 1);
    f.vx = std::sin(y + x) * 100.0;
    f.vy = -std::cos(y * x) / 7.0;
    f.cx = 3.0 + y / 11.0 - x;
    f.cy = -2.0 - y / 13.0;
    f.kinetic = 1e5 / (y + 3.0) + x;
    f.spin = (k % 3 == 0 ? -1.0 : 1.0) * (0.5 + y / 17.0);
    f.K_rot = 1e3 / (y + 7.0) + x / 19.0;
  }
  return r;
}

inline std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// Equality that tells -0.0 from 0.0 and compares NaN by NaN-ness (SQLite keeps no payload).
inline void expect_same_double(double a, double b, const char* what) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b)) << what;
  } else {
    EXPECT_EQ(bits(a), bits(b)) << what << ": " << a << " vs " << b;
  }
}

/// Every field of a fragment by name, on purpose not through kStoredFragmentFields: a field
/// missing from that table must make a round trip through the store or the JSON fail here.
inline void expect_same_fragment(const Fragment& fa, const Fragment& fb, std::size_t k) {
  SCOPED_TRACE("fragment " + std::to_string(k));
  EXPECT_EQ(fa.body, fb.body);
  expect_same_double(fa.mass, fb.mass, "mass");
  EXPECT_EQ(fa.polygons, fb.polygons);
  expect_same_double(fa.vx, fb.vx, "vx");
  expect_same_double(fa.vy, fb.vy, "vy");
  expect_same_double(fa.cx, fb.cx, "cx");
  expect_same_double(fa.cy, fb.cy, "cy");
  expect_same_double(fa.kinetic, fb.kinetic, "kinetic");
  expect_same_double(fa.spin, fb.spin, "spin");
  expect_same_double(fa.K_rot, fb.K_rot, "K_rot");
}

/// Every field by name, on purpose not through kEventFields: a field missing from that
/// table must make a round trip through the store or the JSON fail here.
inline void expect_same(const EventRecord& a, const EventRecord& b) {
  EXPECT_EQ(a.key.config_hash, b.key.config_hash);
  EXPECT_EQ(a.key.variant, b.key.variant);
  expect_same_double(a.key.R, b.key.R, "R");
  EXPECT_EQ(a.key.eta_index, b.key.eta_index);
  EXPECT_EQ(a.key.seed, b.key.seed);
  expect_same_double(a.eta_nominal, b.eta_nominal, "eta_nominal");
  expect_same_double(a.v0, b.v0, "v0");
  EXPECT_EQ(a.code_version, b.code_version);
  EXPECT_EQ(a.N_c_breakable, b.N_c_breakable);
  expect_same_double(a.M_A, b.M_A, "M_A");
  expect_same_double(a.M_B, b.M_B, "M_B");
  expect_same_double(a.M_tot, b.M_tot, "M_tot");
  expect_same_double(a.M_eff, b.M_eff, "M_eff");
  expect_same_double(a.E_0, b.E_0, "E_0");
  expect_same_double(a.E_R, b.E_R, "E_R");
  EXPECT_EQ(a.broken, b.broken);
  expect_same_double(a.final_energy.K, b.final_energy.K, "K");
  expect_same_double(a.final_energy.U_beams, b.final_energy.U_beams, "U_beams");
  expect_same_double(a.final_energy.U_contacts, b.final_energy.U_contacts, "U_contacts");
  expect_same_double(a.final_energy.E_diss, b.final_energy.E_diss, "E_diss");
  expect_same_double(a.final_energy.E_diss_relax, b.final_energy.E_diss_relax, "E_diss_relax");
  expect_same_double(a.ledger_error, b.ledger_error, "ledger_error");
  expect_same_double(a.max_rel_error, b.max_rel_error, "max_rel_error");
  expect_same_double(a.t_sim, b.t_sim, "t_sim");
  expect_same_double(a.wave_time, b.wave_time, "wave_time");
  EXPECT_EQ(a.steps, b.steps);
  expect_same_double(a.wall, b.wall, "wall");
  EXPECT_EQ(a.relaxed, b.relaxed);
  EXPECT_EQ(a.end.rule, b.end.rule);
  EXPECT_EQ(a.capped(), b.capped());
  expect_same_double(a.phase1.time, b.phase1.time, "phase1_time");
  EXPECT_EQ(a.phase1.rule, b.phase1.rule);
  expect_same_double(a.phase1.E_R, b.phase1.E_R, "phase1_E_R");
  EXPECT_EQ(a.phase1.broken, b.phase1.broken);
  EXPECT_EQ(a.phase1.fragments, b.phase1.fragments);
  EXPECT_EQ(a.breaks_phase2, b.breaks_phase2);
  EXPECT_EQ(a.contained_contacts, b.contained_contacts);
  expect_same_double(a.K_trans, b.K_trans, "K_trans");
  expect_same_double(a.K_rot, b.K_rot, "K_rot");
  expect_same_double(a.K_internal, b.K_internal, "K_internal");
  EXPECT_EQ(a.jet_fragments, b.jet_fragments);
  expect_same_double(a.jet_mass, b.jet_mass, "jet_mass");
  expect_same_double(a.jet_K, b.jet_K, "jet_K");
  EXPECT_EQ(a.breaks_bending, b.breaks_bending);
  EXPECT_EQ(a.breaks_compression, b.breaks_compression);
  ASSERT_EQ(a.fragments.size(), b.fragments.size());
  for (std::size_t k = 0; k < a.fragments.size(); ++k) expect_same_fragment(a.fragments[k], b.fragments[k], k);
}

}  // namespace fragsim::testing_events
