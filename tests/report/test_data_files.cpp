// The report's data files (src/report/data_files.hpp) are a file format: their names and
// header lines are pinned here, spelled out, so that a change of the table shows as a failing
// test, and every figure drawn from a CSV takes its file from the table.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "report/data_files.hpp"
#include "report/figures.hpp"

namespace fragsim {
namespace {

using namespace data_files;

TEST(DataFiles, NamesAndHeadersAreThoseOfEveryStudyFolder) {
  const std::vector<std::pair<std::string, std::string>> got = {
      {kEnergy.file(), kEnergy.header()},
      {kEpsR.file(), kEpsR.header()},
      {kOrder.file(), kOrder.header()},
      {kEpsRByR.file(), kEpsRByR.header()},
      {kFEta.file(), kFEta.header()},
      {kFEtacByR.file(), kFEtacByR.header()},
      {kM2M1ByR.file(), kM2M1ByR.header()},
      {kMoments.file(), kMoments.header()},
      {kBeta.file(), kBeta.header()},
      {kGamma.file(), kGamma.header()},
      {kEsEta.file(), kEsEta.header()},
      {kEnergySplit.file(), kEnergySplit.header()},
      {kJets.file(), kJets.header()},
      {kEnergyStack.file(), kEnergyStack.header()},
      {kCollapse.file(), kCollapse.header()},
      {kTauPooled.file(), kTauPooled.header()},
      {kTwin.file(), kTwin.header()},
      {kVariantsEpsR.file(), kVariantsEpsR.header()},
      {kGridPoints.file(), kGridPoints.header()},
      {kTauWindows.file(), kTauWindows.header()},
      {kScatterThresholds.file(), kScatterThresholds.header()},
      {kLargestFragments.file(), kLargestFragments.header()},
      {kRefinement.file(), kRefinement.header()},
  };
  const std::vector<std::pair<std::string, std::string>> want = {
      {"fig02_energy.csv", "eta,E_R_mean,E_R_se,E0_minus_ER_mean,E0_minus_ER_se,E_0_mean"},
      {"fig03_epsR.csv", "eta,mean,se,one_minus_K_rigid,one_minus_K_rigid_se"},
      {"fig04_order.csv", "eta,mean,se"},
      {"fig05_epsR_by_R.csv", "R,eta,mean,se"},
      {"fig06_F_eta.csv", "eta,m,F,count"},
      {"fig07_F_etac_by_R.csv", "R,m,F,count"},
      {"fig08_M2M1_by_R.csv", "R,eta,mean,se"},
      {"fig09_moments.csv", "k,x,y,used"},
      {"fig10_beta.csv", "d,y,used"},
      {"fig11_gamma.csv", "d,y,used"},
      {"fig14_Es_eta.csv", "R,eta,E_per_break,mean,se,E_s_calibration"},
      {"fig15_energy_split.csv",
       "R,eta,E_R,E_R_se,K_trans,K_trans_se,K_rot,K_rot_se,K_internal,K_internal_se,U_stored,U_stored_se,E_diss,"
       "E_diss_se,ledger_error"},
      {"fig16_jets.csv", "R,eta,mean,se,jet_mass,jet_mass_se,jet_fragments"},
      {"fig18_energy_stack.csv", "R,eta,E_R,K_rigid,E_diss,left,ledger_error"},
      {"fig19_collapse.csv", "R,eta,x_scaled,y_scaled,se_scaled"},
      {"tau_pooled.csv", "R,half_width,points,events,lo_units,hi_cutoff,tau,se,n"},
      {"twin.csv", "L,x,mean_size,se,events"},
      {"variants_epsR.csv", "variant,eta,mean,se"},
      {"grid_points.csv", "R,eta_index,eta,events,capped,max_rel_error"},
      {"tau_windows.csv", "R,lo_polygons,hi_cutoff,m_xi,m_lo,m_hi,tau,se,n"},
      {"scatter_thresholds.csv", "R,fraction,threshold,k,slope,se,n"},
      {"largest_fragments.csv",
       "variant,R,eta_index,eta,rank,events,mass_fraction,mass_fraction_se,speed,speed_se,spin,spin_se,spin_events,"
       "spin_missing,angle_deg,angle_deg_se"},
      {"refinement.csv",
       "variant,R,round,eta_index,eta,n_events,events_stored,eta_c_epsR,eta_c_epsR_error,eta_c_M2M1,"
       "eta_c_M2M1_error,window_lo,window_hi"},
  };
  ASSERT_EQ(got.size(), want.size());
  std::set<std::string> files;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i], want[i]);
    EXPECT_TRUE(files.insert(got[i].first).second) << "two data files named " << got[i].first;
  }
}

TEST(DataFiles, EveryFigureOfACsvReadsADataFileOfTheTable) {
  const std::set<std::string> stems = {kEnergy.stem,      kEpsR.stem,       kOrder.stem,  kEpsRByR.stem,
                                       kFEta.stem,        kFEtacByR.stem,   kM2M1ByR.stem, kMoments.stem,
                                       kBeta.stem,        kGamma.stem,      kEsEta.stem,  kEnergySplit.stem,
                                       kJets.stem,        kVariantsEpsR.stem, kEnergyStack.stem, kCollapse.stem};
  std::size_t drawn_from_csv = 0;
  for (const report_detail::FigureEntry& e : report_detail::figure_table()) {
    if (e.number == 1) continue;  // the final-state pictures: no CSV
    EXPECT_TRUE(stems.count(e.name)) << "figure " << e.number << " reads data/" << e.name << ".csv, not in the table";
    ++drawn_from_csv;
  }
  EXPECT_EQ(drawn_from_csv, stems.size());
  // A column is named through its file; a name the file lacks would not compile.
  static_assert(std::string_view(kEnergy.column("E_R_mean")) == "E_R_mean");
  static_assert(provides(kJets, {"R", "eta", "mean", "se"}) && !provides(kJets, {"E_R"}));
}

}  // namespace
}  // namespace fragsim
