// The command line's summary of an analysis (analysis_summary, fragsim/report/report.hpp): eta_c
// per R and the collapse when there are several radii, and each exponent at the largest R with the
// bias that the analysis has on its percolation twin; what is not measured says so, with no number.
#include <gtest/gtest.h>

#include <string>

#include "fragsim/report/report.hpp"

namespace fragsim {
namespace {

using json = nlohmann::json;

json m(double v, double e) { return {{"value", v}, {"error", e}}; }
json nm(const char* why) { return {{"value", nullptr}, {"error", nullptr}, {"reason", why}}; }

StudyAnalysis two_radii() {
  StudyAnalysis a;
  a.E_s_calibration = 1.44e6;
  a.calibration_eta = 1.0;
  a.E_s_pooled = 1.49e6;
  a.E_s_pooled_relative_change = 0.034;
  for (double R : {20.0, 40.0}) {
    RadiusRow r;
    r.R = R;
    r.eta_c_epsR = m(R == 20.0 ? 0.61 : 0.52, 0.02);
    r.eta_c_M2M1 = R == 20.0 ? nm("the largest value lies at the edge of the grid") : m(0.55, 0.03);
    a.eta_c_by_R.push_back(r);
  }
  a.eta_c_epsR = m(0.52, 0.02);
  a.eta_c_M2M1 = m(0.55, 0.03);
  a.beta = nm("its fit has 2 points, fewer than the 3 it needs");
  a.gamma = {{"value", 1.31}, {"error", 0.2}, {"n", 5}};
  a.tau = {{"value", 2.02}, {"error", 0.05}, {"n", 7}};
  Critical c;
  c.collapse.gamma_over_nu = m(1.7, 0.1);
  c.collapse.inv_nu = m(0.7, 0.05);
  c.collapse.eta_c = nm("the collapse is not measured: too few points");
  TwinRow none;
  none.R = 20.0;
  none.reason = "no twin: its grid is placed around eta_c, which is not measured";
  TwinRow t;
  t.R = 40.0;
  TwinMeasured& w = t.measured.emplace();
  w.L = 71;
  w.bias.beta = m(0.082, 0.056);
  w.bias.gamma = m(-0.86, 0.1);
  w.bias.tau = {{"value", nullptr}, {"reason", "tau of the twin is not measured"}};
  c.twin = {none, t};
  a.critical = c;
  return a;
}

TEST(Summary, EachExponentComesWithItsTwinsBiasAndEtaCWithItsRadius) {
  const std::string s = analysis_summary(two_radii());
  EXPECT_NE(s.find("R = 20 cm: eta_c = 0.61 +- 0.02 from <eps_R>, not measured (the largest value lies at the edge "
                   "of the grid) from <M2/M1>\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("R = 40 cm: eta_c = 0.52 +- 0.02 from <eps_R>, 0.55 +- 0.03 from <M2/M1>\n"), std::string::npos) << s;
  EXPECT_NE(s.find("collapse of <M2/M1>(eta, R): gamma/nu = 1.7 +- 0.1, 1/nu = 0.7 +- 0.05, eta_c = not measured "
                   "(the collapse is not measured: too few points)\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("at the largest R, 40 cm:\neta_c from <eps_R>: 0.52 +- 0.02\n"), std::string::npos) << s;
  // beta is not measured, yet the twin's bias on beta is: the two are stated each as it is.
  EXPECT_NE(s.find("beta = not measured (its fit has 2 points, fewer than the 3 it needs); the method's bias on its "
                   "percolation twin (71 x 71): +0.082 +- 0.056\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("gamma = 1.31 +- 0.2; the method's bias on its percolation twin (71 x 71): -0.86 +- 0.1\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("tau = 2.02 +- 0.05; the method's bias on its percolation twin (71 x 71): not measured (tau of the "
                   "twin is not measured)\n"),
            std::string::npos)
      << s;
}

TEST(Summary, OneRadiusWithoutATwinPrintsTheExponentsAlone) {
  StudyAnalysis a = two_radii();
  a.eta_c_by_R.erase(a.eta_c_by_R.begin());
  a.critical->twin.pop_back();  // the twin of R = 40 cm: none
  const std::string s = analysis_summary(a);
  EXPECT_EQ(s.find("R = 40 cm: eta_c"), std::string::npos) << "one radius: no line per R\n" << s;
  EXPECT_EQ(s.find("collapse"), std::string::npos) << s;
  EXPECT_EQ(s.find("bias"), std::string::npos) << s;
  EXPECT_NE(s.find("gamma = 1.31 +- 0.2\n"), std::string::npos) << s;
}

}  // namespace
}  // namespace fragsim
