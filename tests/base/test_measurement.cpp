// The rule of what counts as a measurement (include/fragsim/base/measurement.hpp), one clause at a
// time, on the cases that issue 22 found in a quick study's report: eta_c(R -> inf) = -0.09 +- 0.36,
// gamma = -0.10 +- 0.44, sigma = 10 +- 45, inverted tau windows and tau = 3.87. Each clause was
// seen to fail when taken out of not_measured_reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "fragsim/base/measurement.hpp"

namespace fragsim {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Estimate est(double v, double e = kNaN) {
  Estimate x;
  x.value = v;
  x.error = e;
  return x;
}

/// The reason, or "" when the estimate is a measurement.
std::string why(Quantity q, const std::string& name, const Estimate& e) {
  return not_measured_reason(q, name, e).value_or("");
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

TEST(Measurement, AGoodEstimateIsAMeasurement) {
  // tau = 2.05 +- 0.03 from 11 bins of a window 0.1 ... 20 g: every clause holds.
  Estimate tau = est(2.05, 0.03);
  tau.points = 11;
  tau.window = std::pair{0.1, 20.0};
  EXPECT_EQ(why(Quantity::tau, "tau", tau), "");
  EXPECT_EQ(why(Quantity::eta_c, "eta_c", est(0.447, 0.011)), "");
  EXPECT_EQ(why(Quantity::exponent, "beta", est(0.14, 0.02)), "");
  // alpha may be negative (2-d percolation: -2/3).
  EXPECT_EQ(why(Quantity::any_sign, "alpha", est(-0.667, 0.1)), "");
}

TEST(Measurement, WhatItRestsOnComesFirst) {
  Estimate g = est(1.8, 0.1);
  g.upstream = "taken relative to eta_c, which is not measured: x";
  EXPECT_EQ(why(Quantity::exponent, "gamma", g), "taken relative to eta_c, which is not measured: x");
}

TEST(Measurement, AnInvertedOrEmptyWindowIsNotAMeasurement) {
  // The quick study's tau windows: lower edge 8 polygon masses above 0.05 m_xi.
  Estimate t = est(kNaN);
  t.points = 0;
  t.window = std::pair{8.01, 4.0};
  t.window_unit = "g";
  EXPECT_EQ(why(Quantity::tau, "tau", t), "its fit window is inverted: the lower edge 8.01 g lies above the upper edge 4 g");
  // Inverted even where a value came out: the window is what is wrong.
  t.value = 3.87;
  t.points = 5;
  EXPECT_TRUE(has(why(Quantity::tau, "tau", t), "inverted"));
  t.window = std::pair{4.0, 4.0};
  EXPECT_TRUE(has(why(Quantity::tau, "tau", t), "is empty"));
}

TEST(Measurement, AFitWithTooFewPointsIsNotAMeasurement) {
  Estimate f = est(0.3, 0.01);
  f.min_points = 3;
  f.points = 2;
  EXPECT_EQ(why(Quantity::exponent, "beta", f), "its fit has 2 points, fewer than the 3 it needs");
  f.points = 1;
  EXPECT_EQ(why(Quantity::exponent, "beta", f), "its fit has 1 point, fewer than the 3 it needs");
  f.points = 0;
  EXPECT_EQ(why(Quantity::exponent, "beta", f), "no point lies in its fit window; a fit needs 3");
  f.points = 3;
  EXPECT_EQ(why(Quantity::exponent, "beta", f), "");
  // Not a fit (points -1): no count is asked for.
  EXPECT_EQ(why(Quantity::exponent, "beta", est(0.3, 0.01)), "");
}

TEST(Measurement, NoValueIsNotAMeasurement) {
  EXPECT_EQ(why(Quantity::eta_c, "eta_c", est(kNaN)), "no estimate could be made");
  EXPECT_EQ(why(Quantity::eta_c, "eta_c", est(INFINITY)), "no estimate could be made");
}

TEST(Measurement, AMaximumAtTheEdgeOfTheGridIsNotBracketed) {
  Estimate e = est(1.4, 0.02);
  e.at_grid_edge = true;
  EXPECT_TRUE(has(why(Quantity::eta_c, "eta_c", e), "edge of the grid"));
}

TEST(Measurement, AnEstimateOutsideItsPhysicalRangeIsNotAMeasurement) {
  EXPECT_EQ(why(Quantity::eta_c, "eta_c(R -> inf)", est(-0.09, 0.36)), "eta_c(R -> inf) = -0.09 is not positive: eta_c(R -> inf) > 0");
  EXPECT_TRUE(has(why(Quantity::eta_c, "eta_c", est(0.0)), "not positive"));
  EXPECT_TRUE(has(why(Quantity::exponent, "gamma", est(-0.10, 0.44)), "gamma = -0.1 is not positive"));
  EXPECT_TRUE(has(why(Quantity::exponent, "sigma", est(-3.0, 1.0)), "sigma = -3 is not positive"));
  EXPECT_TRUE(has(why(Quantity::moment_ratio, "mu_3/mu_2", est(-0.5, 0.1)), "not positive"));
  // tau: 1 < tau < 3, the bounds included to round-off (bins of one fragment each give 1 + 2e-16).
  EXPECT_TRUE(has(why(Quantity::tau, "tau", est(3.87, 0.2)), "tau = 3.87 is outside 1 < tau < 3"));
  EXPECT_TRUE(has(why(Quantity::tau, "tau", est(0.595, 0.23)), "outside 1 < tau < 3"));
  EXPECT_TRUE(has(why(Quantity::tau, "tau", est(1.0000000000000002, 1e-15)), "outside 1 < tau < 3"));
  EXPECT_TRUE(has(why(Quantity::tau, "tau", est(3.0, 0.1)), "outside"));
  EXPECT_EQ(why(Quantity::tau, "tau", est(1.105, 0.22)), "");
  EXPECT_EQ(why(Quantity::tau, "tau", est(2.99, 0.1)), "");
  EXPECT_EQ(physical_range_text(Quantity::tau, "tau"), "1 < tau < 3");
  EXPECT_EQ(physical_range_text(Quantity::any_sign, "alpha"), "");
}

TEST(Measurement, AnErrorAsLargeAsTheValueIsNotAMeasurement) {
  EXPECT_EQ(why(Quantity::exponent, "sigma", est(10.0, 45.0)),
            "its error 45 is not smaller than the magnitude of its value 10, so it is consistent with zero");
  EXPECT_TRUE(has(why(Quantity::exponent, "gamma", est(0.085, 0.128)), "not smaller"));
  EXPECT_TRUE(has(why(Quantity::any_sign, "alpha", est(-0.5, 0.5)), "not smaller"));  // equal counts
  EXPECT_EQ(why(Quantity::any_sign, "alpha", est(-0.5, 0.49)), "");
}

TEST(Measurement, AnErrorOfRoundOffIsNoError) {
  // A bootstrap over grid points of one event each: 1.1363 +- 2e-16 is 1.1363 without an error.
  const json j = measurement_json(Quantity::eta_c, "eta_c", est(1.136310842763, 2e-16));
  EXPECT_EQ(j.at("value").get<double>(), 1.136310842763);
  EXPECT_TRUE(j.at("error").is_null());
  const Reading r = read_measurement(&j, Quantity::eta_c, "eta_c");
  EXPECT_TRUE(r.measured);
  EXPECT_TRUE(std::isnan(r.error));
  // A real error stays.
  EXPECT_DOUBLE_EQ(measurement_json(Quantity::eta_c, "eta_c", est(1.136, 0.02)).at("error").get<double>(), 0.02);
}

TEST(Measurement, TheJsonOfAnEstimateCarriesTheValueOrTheReason) {
  Estimate gamma = est(-0.10, 0.44);
  gamma.points = 3;
  const json bad = measurement_json(Quantity::exponent, "gamma", gamma, {{"n", 3}, {"window", {0.02, 0.2}}});
  EXPECT_TRUE(bad.at("value").is_null());
  EXPECT_TRUE(bad.at("error").is_null());
  EXPECT_TRUE(has(bad.at("reason").get<std::string>(), "gamma = -0.1 is not positive"));
  EXPECT_EQ(bad.at("n"), 3);  // the members that say why are kept
  const json good = measurement_json(Quantity::exponent, "gamma", est(1.8, 0.15), {{"n", 8}});
  EXPECT_DOUBLE_EQ(good.at("value").get<double>(), 1.8);
  EXPECT_DOUBLE_EQ(good.at("error").get<double>(), 0.15);
  EXPECT_FALSE(good.contains("reason"));
  // What the report and the command line read back.
  const Reading rb = read_measurement(&bad, Quantity::exponent, "gamma");
  EXPECT_FALSE(rb.measured);
  EXPECT_EQ(rb.reason, bad.at("reason").get<std::string>());
  const Reading rg = read_measurement(&good, Quantity::exponent, "gamma");
  EXPECT_TRUE(rg.measured);
  EXPECT_DOUBLE_EQ(rg.value, 1.8);
  EXPECT_DOUBLE_EQ(rg.error, 0.15);
}

TEST(Measurement, FilesWrittenBeforeTheRuleAreReadByTheSameRule) {
  // analysis.json of older versions: the estimates without a reason, as objects, [value, error]
  // pairs and bare numbers; a null or absent member.
  const json old_tau = {{"value", 3.87}, {"error", 0.2}, {"n", 4}, {"window", {2.0, 31.7}}};
  EXPECT_TRUE(has(read_measurement(&old_tau, Quantity::tau, "tau").reason, "outside 1 < tau < 3"));
  const json old_window = {{"tau", nullptr}, {"n", 0}, {"window", {8.0, 4.0}}};
  EXPECT_TRUE(has(read_measurement(&old_window, Quantity::tau, "tau", "x", "tau").reason, "inverted"));
  const json old_sigma = json::array({10.0, 45.0});
  EXPECT_TRUE(has(read_measurement(&old_sigma, Quantity::exponent, "sigma").reason, "not smaller"));
  const json old_pair_null = json::array({nullptr, nullptr});
  EXPECT_EQ(read_measurement(&old_pair_null, Quantity::exponent, "sigma", "not given").reason, "not given");
  const json bare = 0.45;
  EXPECT_TRUE(read_measurement(&bare, Quantity::eta_c, "eta_c").measured);
  const json null;
  EXPECT_EQ(read_measurement(&null, Quantity::eta_c, "eta_c").reason, "no estimate could be made");
  EXPECT_EQ(read_measurement(nullptr, Quantity::eta_c, "eta_c", "not in analysis.json").reason,
            "not in analysis.json");
  const json edge = {{"value", 1.4}, {"error", 0.02}, {"at_grid_edge", true}};
  EXPECT_TRUE(has(read_measurement(&edge, Quantity::eta_c, "eta_c").reason, "edge of the grid"));
  // Other names of the value and the error (an extrapolation's intercept).
  const json line = {{"intercept", -0.09}, {"intercept_error", 0.36}, {"n", 4}};
  EXPECT_TRUE(has(read_measurement(&line, Quantity::eta_c, "eta_c(R -> inf)", "x", "intercept", "intercept_error").reason,
                  "not positive"));
}

}  // namespace
}  // namespace fragsim
