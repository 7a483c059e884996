// StudyAnalysis (fragsim/analysis/study_analysis.hpp): analysis.json read into the type and
// written back from it by the same tables. The file of the sizes study checked in under
// docs/results/sizes/ is the real case; the files of fresh analyses (with the critical section
// and the refinement) are read back in tests/study/test_analyze.cpp and test_refine.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fragsim/analysis/study_analysis.hpp"

namespace fragsim {
namespace {

using json = nlohmann::json;

json sizes_analysis() {
  std::ifstream in(std::string(FRAGSIM_SOURCE_DIR) + "/docs/results/sizes/data/analysis.json");
  EXPECT_TRUE(in.good());
  return json::parse(in);
}

TEST(StudyAnalysis, TheSizesStudysFileIsReadIntoItsTypedMembers) {
  const StudyAnalysis a = study_analysis_from_json(sizes_analysis());
  EXPECT_EQ(a.study, "sizes");
  EXPECT_EQ(a.events, 331);
  EXPECT_EQ(a.grid_events, 328);
  EXPECT_EQ(a.capped_events, 14);
  EXPECT_EQ(a.capped_calibration_events, 0);
  EXPECT_EQ(a.calibration_R, 20.0);
  EXPECT_EQ(a.calibration_eta, 1.0);
  EXPECT_NEAR(a.cpu_seconds, 28401.4139, 1e-3);
  EXPECT_NEAR(a.E_s_calibration, 1438384.4414, 1e-3);
  EXPECT_NEAR(a.E_s_pooled_relative_change, -0.0092748, 1e-7);
  ASSERT_EQ(a.radii.size(), 4u);
  EXPECT_EQ(a.radii.front(), 10.0);
  ASSERT_EQ(a.v0_range.size(), 2u);
  EXPECT_NEAR(a.v0_range[0], 282.83336, 1e-4);
  ASSERT_EQ(a.threshold.size(), 4u);
  EXPECT_EQ(a.threshold[0].R, 10.0);
  EXPECT_EQ(a.threshold[0].N_c, 1758.0);
  EXPECT_EQ(a.threshold[0].n, 3);
  EXPECT_NEAR(a.threshold[0].eta_0, 0.157576, 1e-6);
  EXPECT_NEAR(a.threshold[0].eta_0_error, 0.0163142, 1e-7);
  EXPECT_NEAR(a.threshold[0].E_d_error, 13001092.589, 1e-2);
  ASSERT_EQ(a.grid_points.size(), 60u);
  EXPECT_EQ(a.grid_points[0].eta_index, 0);
  EXPECT_EQ(a.grid_points[0].events, 3);
  EXPECT_NEAR(a.grid_points[0].max_rel_error, 3.4947e-7, 1e-10);
  ASSERT_EQ(a.eta_c_by_R.size(), 4u);
  const RadiusRow& r10 = a.eta_c_by_R[0];
  EXPECT_EQ(r10.R, 10.0);
  EXPECT_NEAR(r10.M2M1_peak_height, 56.5797, 1e-4);
  EXPECT_NEAR(r10.M2M1_peak_width, 0.948351, 1e-6);
  EXPECT_NEAR(r10.epsR_max, 0.294380, 1e-6);
  EXPECT_EQ(r10.tau_eta, 0.6);
  EXPECT_NEAR(r10.unit_mass, 0.998449, 1e-6);
  EXPECT_NEAR(r10.tau_cutoff_mass, 91.1121, 1e-4);
  EXPECT_NEAR(r10.scatter_threshold, 10.7572, 1e-4);
  EXPECT_NEAR(r10.eta_c_epsR.at("value").get<double>(), 0.604199, 1e-6);
  EXPECT_NEAR(r10.eta_c_M2M1.at("error").get<double>(), 0.149881, 1e-6);
  EXPECT_NEAR(r10.order_at_eta_c.at("value").get<double>(), 0.755256, 1e-6);
  EXPECT_TRUE(r10.tau.is_null()) << "tau at R = 10 is written as null in this file";
  EXPECT_TRUE(a.eta_c_used.empty()) << "this file is older than eta_c_used";
  EXPECT_NEAR(a.eta_c_epsR.at("value").get<double>(), 0.447436, 1e-6);
  EXPECT_NEAR(a.eta_c_M2M1.at("error").get<double>(), 0.0499713, 1e-7);
  EXPECT_TRUE(a.beta.is_null()) << "beta is written as null in this file";
  EXPECT_NEAR(a.gamma.at("value").get<double>(), 0.0850372, 1e-7);
  EXPECT_EQ(a.tau.at("n").get<int>(), 5);
  EXPECT_EQ(a.tau_eta, 0.4);
  EXPECT_NEAR(a.tau_cutoff_mass, 637.048, 1e-3);
  EXPECT_NEAR(a.unit_mass, 1.000324, 1e-6);
  ASSERT_EQ(a.run_length.size(), 4u);
  EXPECT_EQ(a.run_length[0].capped, 5);
  EXPECT_EQ(a.run_length[0].median_steps, 4609.0);
  EXPECT_NEAR(a.run_length[0].median_wave_crossings, 10.16496, 1e-5);
  // What is typed is no longer in rest, so no consumer can read it by its key; the rest is.
  for (const char* key : {"study", "events", "grid_events", "capped_events", "capped_calibration_events",
                          "calibration_R", "calibration_eta", "cpu_seconds", "E_s_calibration", "E_s_pooled",
                          "E_s_pooled_relative_change", "radii", "v0_range", "threshold", "grid_points",
                          "run_length", "eta_c_by_R", "code_version", "configuration", "eta_c_epsR", "eta_c_M2M1",
                          "eta_c_used", "beta", "gamma", "tau", "tau_eta", "tau_cutoff_mass", "unit_mass"})
    EXPECT_FALSE(a.rest.contains(key)) << key;
  // Every member of this file is typed: nothing is left to read by its key.
  EXPECT_TRUE(a.rest.empty()) << a.rest.dump();
  EXPECT_NEAR(a.E_s, 1438384.44136, 1e-4);
  EXPECT_NEAR(a.E_b, 23820032256.89, 1e-1);
  EXPECT_EQ(a.material.at("t_eps").get<double>(), 0.03);
  EXPECT_EQ(a.lattice.at("xi").get<double>(), 1.0);
  EXPECT_EQ(a.windows.at("bootstrap_replicates").get<int>(), 200);
  ASSERT_TRUE(a.moments.has_value());
  EXPECT_NEAR(a.moments->mu3.at("slope").get<double>(), 1.76539, 1e-5);
  EXPECT_NEAR(a.moments->mu5.at("prediction").get<double>(), 2.58312, 1e-5);
  ASSERT_FALSE(a.moment_thresholds.empty());
  EXPECT_EQ(a.moment_thresholds[0].fraction, 0.02);
  EXPECT_EQ(a.moment_thresholds[0].n, 74);
  EXPECT_NEAR(a.moment_thresholds[0].threshold, 20.7495, 1e-4);
  EXPECT_NEAR(a.moment_thresholds[0].mu5_mu2.at("value").get<double>(), 3.27412, 1e-5);
  ASSERT_EQ(a.scaling.size(), 3u);
  EXPECT_EQ(a.scaling[0].from, "tau, beta");
  EXPECT_EQ(a.scaling[0].derived, "gamma");
  EXPECT_TRUE(std::isnan(a.scaling[0].deviation)) << "written as null in this file";
  EXPECT_NEAR(a.scaling[1].alpha[0].get<double>(), 1.99529, 1e-5);
  ASSERT_TRUE(a.M2M1_peak_scaling.has_value());
  EXPECT_NEAR(a.M2M1_peak_scaling->height.at("slope").get<double>(), 2.26795, 1e-5);
  EXPECT_NEAR(a.M2M1_peak_scaling->width.at("slope").get<double>(), -0.22718, 1e-5);
  ASSERT_TRUE(a.eta_c_extrapolation.M2M1.has_value());
  ASSERT_TRUE(a.eta_c_extrapolation.epsR.has_value());
  EXPECT_NEAR(a.eta_c_extrapolation.M2M1->inv_R.at("intercept").get<double>(), 0.46724, 1e-5);
  EXPECT_NEAR(a.eta_c_extrapolation.epsR->inv_R34.at("intercept").get<double>(), 0.275158, 1e-6);
  ASSERT_FALSE(a.tau_windows.empty());
  EXPECT_EQ(a.tau_windows[0].at("hi_cutoff").get<double>(), 0.05);
  ASSERT_FALSE(a.variants.empty());
  EXPECT_EQ(a.variants[0].name, "base");
  EXPECT_EQ(a.variants[0].index, 0);
  EXPECT_EQ(a.variants[0].events, 328);
  ASSERT_TRUE(a.variants[0].at_largest_R.has_value());
  EXPECT_EQ(a.variants[0].at_largest_R->R, 30.0);
  EXPECT_EQ(a.variants[0].at_largest_R->capped, 2);
  EXPECT_NEAR(a.variants[0].at_largest_R->bending_share, 0.652002, 1e-6);
  EXPECT_EQ(a.variants[0].at_largest_R->order_at_1_5.at("eta").get<double>(), 1.5);
  // Members younger than the file are absent, not empty: written back, they stay out.
  EXPECT_FALSE(a.critical.has_value());
  EXPECT_FALSE(a.largest_fragments.has_value());
  EXPECT_FALSE(a.largest_fragments_events_without_spin.has_value());
  EXPECT_FALSE(a.refinement.has_value());
}

// A variant without events has none of the members measured at its largest R, and its row
// leaves them out; a twin without a measurement has its reason and no measured members.
TEST(StudyAnalysis, RowsWithoutTheirMeasuredMembersLeaveThemOut) {
  const json variants = json::array(
      {{{"index", 0}, {"name", "base"}, {"events", 8}, {"E_s", 2.5}, {"R", 30.0}, {"capped", 1}, {"epsR_max", 0.3}},
       {{"index", 1}, {"name", "material.mu = 0.5"}, {"events", 0}, {"E_s", nullptr}}});
  const json twin = json::array({{{"R", 20.0}, {"reason", "no twin: eta_c is not measured"}},
                                 {{"R", 30.0}, {"L", 40}, {"sites", 1600}, {"tau", {{"value", 2.0}, {"error", 0.1}}}}});
  const json critical = {{"spacing", 0.02}, {"twin", twin}, {"twin_collapse", nullptr}};
  const json in = {{"variants", variants}, {"critical", critical}, {"refinement", nullptr}};
  const StudyAnalysis a = study_analysis_from_json(in);
  ASSERT_EQ(a.variants.size(), 2u);
  ASSERT_TRUE(a.variants[0].at_largest_R.has_value());
  EXPECT_EQ(a.variants[0].at_largest_R->capped, 1);
  EXPECT_FALSE(a.variants[1].at_largest_R.has_value());
  EXPECT_TRUE(std::isnan(a.variants[1].E_s));
  ASSERT_TRUE(a.critical.has_value());
  ASSERT_EQ(a.critical->twin.size(), 2u);
  EXPECT_EQ(a.critical->twin[0].reason, "no twin: eta_c is not measured");
  EXPECT_FALSE(a.critical->twin[0].measured.has_value());
  EXPECT_FALSE(a.critical->twin[1].reason.has_value());
  ASSERT_TRUE(a.critical->twin[1].measured.has_value());
  EXPECT_EQ(a.critical->twin[1].measured->L, 40);
  EXPECT_FALSE(a.critical->twin_collapse.has_value());
  ASSERT_TRUE(a.refinement.has_value()) << "a null refinement is present: the study has no [study.refine]";
  EXPECT_FALSE(a.refinement->has_value());
  const json back = analysis_json(a);
  EXPECT_FALSE(back.at("variants")[1].contains("R"));
  EXPECT_FALSE(back.at("variants")[1].contains("capped"));
  EXPECT_EQ(back.at("variants")[0].at("capped"), 1);
  EXPECT_FALSE(back.at("critical").at("twin")[0].contains("L"));
  EXPECT_FALSE(back.at("critical").at("twin")[1].contains("reason"));
  EXPECT_TRUE(back.at("critical").at("twin_collapse").is_null());
  EXPECT_TRUE(back.at("refinement").is_null());
  EXPECT_FALSE(back.contains("largest_fragments")) << "absent in the file, absent written back";
}

/// The members in which two analysis.json differ.
std::string differing_members(const json& a, const json& b) {
  std::string out;
  for (const auto& [k, v] : a.items())
    if (!b.contains(k) || b.at(k) != v) out += k + " ";
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) out += k + " ";
  return out;
}

TEST(StudyAnalysis, WrittenBackItIsTheFileItWasReadFrom) {
  json j = sizes_analysis();
  const json back = analysis_json(study_analysis_from_json(j));
  // The file is older than the member eta_c_used: written back, it is there and unknown.
  ASSERT_FALSE(j.contains("eta_c_used"));
  j["eta_c_used"] = nullptr;
  EXPECT_EQ(differing_members(back, j), "");
  EXPECT_TRUE(back.dump(2) == j.dump(2));
}

TEST(StudyAnalysis, AnAbsentMemberIsUnknownNotZero) {
  const StudyAnalysis a = study_analysis_from_json(json{{"study", "old"}, {"E_s_pooled", nullptr}});
  EXPECT_FALSE(a.capped_events.has_value());
  EXPECT_FALSE(a.events.has_value());
  EXPECT_TRUE(std::isnan(a.calibration_R));
  EXPECT_TRUE(std::isnan(a.E_s_pooled));
  EXPECT_TRUE(a.threshold.empty());
  // written back, the unknowns are null (not 0), and the absent rows are empty lists
  const json back = analysis_json(a);
  EXPECT_TRUE(back.at("capped_events").is_null());
  EXPECT_TRUE(back.at("calibration_R").is_null());
  EXPECT_EQ(back.at("threshold"), json::array());
}

TEST(StudyAnalysis, AMemberOfTheWrongTypeIsRefusedByItsKey) {
  auto message = [](const json& j) {
    try {
      (void)study_analysis_from_json(j);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"calibration_R", "twenty"}}).find("\"calibration_R\""), std::string::npos);
  EXPECT_NE(message({{"capped_events", 2.5}}).find("\"capped_events\""), std::string::npos);
  EXPECT_NE(message({{"threshold", {{{"n", "three"}}}}}).find("\"n\""), std::string::npos);
  EXPECT_NE(message({{"grid_points", 3}}).find("\"grid_points\""), std::string::npos);
  EXPECT_NE(message({{"eta_c_by_R", {{{"tau", "steep"}}}}}).find("\"tau\""), std::string::npos);
  EXPECT_NE(message({{"variants", {{{"capped", "two"}}}}}).find("\"capped\""), std::string::npos);
  EXPECT_NE(message(json::parse(R"({"critical": {"by_R": [{"tau_pooled": [{"events": "x"}]}]}})")).find("\"events\""),
            std::string::npos);
  EXPECT_NE(message({{"moments", "steep"}}).find("\"moments\""), std::string::npos);
  EXPECT_NE(message(json::array()).find("not a JSON object"), std::string::npos);
  // a count written as a whole float by another writer is that count
  EXPECT_EQ(study_analysis_from_json({{"capped_events", 3.0}}).capped_events, 3);
}

}  // namespace
}  // namespace fragsim
