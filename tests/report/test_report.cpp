// The report: a synthetic data set (CSV files, analysis.json, pictures) made here,
// turned into figures and index.html by write_report, then checked file by file.
#include <unistd.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fragsim/report/report.hpp"
#include "report/gnuplot.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A fresh folder per test (tests may run in parallel processes); kept afterwards
/// so that scripts/check_report.sh can render it.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("fragsim_report_") + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d / "report" / "data");
  fs::create_directories(d / "pictures");
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + 1)) ++n;
  return n;
}

// ---- a minimal PNG encoder (stored deflate blocks), for the pictures of figure 1

std::uint32_t crc32(const std::vector<unsigned char>& d, std::size_t from) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = from; i < d.size(); ++i) c = table[(c ^ d[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put32(std::vector<unsigned char>& d, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) d.push_back(static_cast<unsigned char>((v >> s) & 0xFFu));
}

void chunk(std::vector<unsigned char>& out, const char* type, const std::vector<unsigned char>& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32(out, crc32(out, start));
}

struct Rgb {
  unsigned char r, g, b;
};

std::vector<unsigned char> png(int w, int h, const std::function<Rgb(int, int)>& pixel) {
  std::vector<unsigned char> raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < w; ++x) {
      const Rgb c = pixel(x, y);
      raw.insert(raw.end(), {c.r, c.g, c.b});
    }
  }
  std::vector<unsigned char> z{0x78, 0x01};
  for (std::size_t pos = 0; pos < raw.size();) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    z.push_back(pos + n == raw.size() ? 1 : 0);
    const auto len = static_cast<std::uint16_t>(n);
    const auto nlen = static_cast<std::uint16_t>(~len);
    z.insert(z.end(), {static_cast<unsigned char>(len & 0xFFu), static_cast<unsigned char>(len >> 8),
                       static_cast<unsigned char>(nlen & 0xFFu), static_cast<unsigned char>(nlen >> 8)});
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos), raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  }
  std::uint32_t a = 1, b = 0;
  for (const unsigned char c : raw) a = (a + c) % 65521u, b = (b + a) % 65521u;
  put32(z, (b << 16) | a);
  std::vector<unsigned char> out{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<unsigned char> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(w));
  put32(ihdr, static_cast<std::uint32_t>(h));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

/// Two discs cut into `pieces` coloured sectors each.
void write_picture(const fs::path& dir, const std::string& R, const std::string& eta, int pieces) {
  constexpr double pi = 3.14159265358979323846;
  const auto bytes = png(480, 240, [&](int x, int y) -> Rgb {
    for (int disc = 0; disc < 2; ++disc) {
      const double dx = x - (120.0 + 240.0 * disc), dy = y - 120.0;
      if (dx * dx + dy * dy < 100.0 * 100.0) {
        const double t = (std::atan2(dy, dx) + pi) / (2.0 * pi);
        const int k = static_cast<int>(t * pieces) + disc * 7;
        return {static_cast<unsigned char>(60 + (k * 53) % 180), static_cast<unsigned char>(90 + (k * 97) % 150),
                static_cast<unsigned char>(120 + (k * 31) % 130)};
      }
    }
    return {255, 255, 255};
  });
  std::ofstream out(dir / ("final_R" + R + "_eta" + eta + ".png"), std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  spit(dir / ("final_R" + R + "_eta" + eta + ".svg"),
       "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"480\" height=\"240\">"
       "<circle cx=\"120\" cy=\"120\" r=\"100\" fill=\"#4e79a7\"/><circle cx=\"360\" cy=\"120\" r=\"100\" "
       "fill=\"#f28e2b\"/></svg>\n");
}

// ---- the synthetic study: smooth made-up curves with a transition near eta = 0.35

struct Synthetic {
  bool fig08 = true;        ///< write fig08_M2M1_by_R.csv
  bool gamma_fit = true;    ///< "gamma" a fit, or null
  bool several_R = true;    ///< three radii, or one (then the by-R CSVs have no rows)
  bool pictures = true;
};

constexpr double kEtaC = 0.352;

double eps_R(double eta, double R) {
  const double l = std::log(eta / (kEtaC * (1.0 + 0.01 * (R - 10.0))));
  return 0.05 + (0.30 + 0.004 * R) * std::exp(-l * l / 0.35);
}

double order(double eta) {
  return eta < kEtaC ? 0.92 * std::pow(1.0 - eta / kEtaC + 0.02, 0.14) : 0.05 * kEtaC / eta;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(8);
  s << v;
  return s.str();
}

void write_synthetic(const fs::path& root, const Synthetic& opt) {
  const fs::path data = root / "report" / "data";
  const std::vector<double> radii = opt.several_R ? std::vector<double>{6, 8, 10} : std::vector<double>{10};
  std::vector<double> etas;
  for (int i = 0; i < 20; ++i) etas.push_back(0.05 + 0.06 * i);
  const double Rmax = radii.back();
  const double E_s = 2.1e4, E_b = 5.3e4, Nc = 320.0;

  std::ostringstream f2, f3, f4;
  f2 << "eta,E_R_mean,E_R_se,E0_minus_ER_mean,E0_minus_ER_se,E_0_mean\n";
  f3 << "eta,mean,se,one_minus_K_rigid,one_minus_K_rigid_se\n";
  f4 << "eta,mean,se\n";
  for (const double eta : etas) {
    const double E0 = eta * eta * Nc * E_s * 4.0, ER = eps_R(eta, Rmax) * E0;
    f2 << num(eta) << "," << num(ER) << "," << num(0.05 * ER) << "," << num(E0 - ER) << "," << num(0.03 * (E0 - ER))
       << "," << num(E0) << "\n";
    f3 << num(eta) << "," << num(eps_R(eta, Rmax)) << "," << num(0.012) << "," << num(eps_R(eta, Rmax) + 0.3) << ",0.01\n";
    f4 << num(eta) << "," << num(order(eta)) << "," << num(0.02) << "\n";
  }
  spit(data / "fig02_energy.csv", f2.str());
  spit(data / "fig03_epsR.csv", f3.str());
  spit(data / "fig04_order.csv", f4.str());

  // By R, rows interleaved (eta outer, R inner) on purpose: curves must still be
  // picked by R.
  std::ostringstream f5, f8;
  f5 << "R,eta,mean,se\n";
  f8 << "R,eta,mean,se\n";
  if (radii.size() > 1) {
    for (const double eta : etas) {
      for (const double R : radii) {
        f5 << num(R) << "," << num(eta) << "," << num(eps_R(eta, R)) << ",0.015\n";
        const double l = (eta - kEtaC * (1.0 + 0.01 * (R - 10.0))) / 0.08;
        f8 << num(R) << "," << num(eta) << "," << num(1.0 + 0.8 * R * std::exp(-l * l)) << "," << num(0.1 * R) << "\n";
      }
    }
  }
  spit(data / "fig05_epsR_by_R.csv", f5.str());
  if (opt.fig08) spit(data / "fig08_M2M1_by_R.csv", f8.str());

  std::ostringstream f6, f7;
  f6 << "eta,m,F\n";
  for (const double eta : {0.17, 0.29, 0.35, 0.47, 0.83}) {
    const double mc = 40.0 * std::exp(-std::abs(eta - kEtaC) * 8.0) + 0.5;
    for (int b = 0; b < 24; ++b) {
      const double m = 0.02 * std::pow(10.0, b * 0.15);
      const double F = 0.3 * std::pow(m, -2.05) * std::exp(-m / mc);
      if (F > 1e-9) f6 << num(eta) << "," << num(m) << "," << num(F) << "\n";
    }
  }
  f7 << "R,m,F\n";
  if (radii.size() > 1) {
    for (const double R : radii) {
      for (int b = 0; b < 24; ++b) {
        const double m = 0.02 * std::pow(10.0, b * 0.15);
        const double F = 0.3 * std::pow(m, -2.05) * std::exp(-m / (0.4 * R * R));
        if (F > 1e-9) f7 << num(R) << "," << num(m) << "," << num(F) << "\n";
      }
    }
  }
  spit(data / "fig06_F_eta.csv", f6.str());
  spit(data / "fig07_F_etac_by_R.csv", f7.str());

  std::ostringstream f9;
  f9 << "k,x,y\n";
  std::uint32_t seed = 12345;
  auto uniform = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / 16777216.0;
  };
  for (int e = 0; e < 120; ++e) {
    const double x = std::pow(10.0, 2.2 * uniform());
    f9 << "3," << num(x) << "," << num(0.8 * std::pow(x, 1.9) * (0.8 + 0.4 * uniform())) << "\n";
    f9 << "5," << num(x) << "," << num(0.5 * std::pow(x, 5.6) * (0.6 + 0.8 * uniform())) << "\n";
  }
  spit(data / "fig09_moments.csv", f9.str());

  std::ostringstream f10, f11;
  f10 << "d,y,used\n";
  f11 << "d,y,used\n";
  for (int i = 0; i < 12; ++i) {
    const double d = 0.006 * std::pow(1.45, i);
    const int used = (d >= 0.01 && d <= 0.2) ? 1 : 0;
    f10 << num(d) << "," << num(0.9 * std::pow(d, 0.142) * (1.0 + 0.03 * std::sin(i))) << "," << used << "\n";
    f11 << num(d) << "," << num(0.4 * std::pow(d, -1.8) * (1.0 + 0.05 * std::cos(i))) << "," << used << "\n";
  }
  spit(data / "fig10_beta.csv", f10.str());
  spit(data / "fig11_gamma.csv", f11.str());

  // Figures 14-16 and 18: energy per break, the split of E_0, the jets and the split stacked, against eta.
  std::ostringstream f14, f15, f16, f18;
  f14 << "R,eta,E_per_break,mean,se,E_s_calibration\n";
  f15 << "R,eta,E_R,E_R_se,K_trans,K_trans_se,K_rot,K_rot_se,K_internal,K_internal_se,U_stored,U_stored_se,E_diss,"
         "E_diss_se,ledger_error\n";
  f16 << "R,eta,mean,se,jet_mass,jet_mass_se,jet_fragments\n";
  f18 << "R,eta,E_R,K_rigid,E_diss,left,ledger_error\n";
  for (const double R : radii) {
    for (const double eta : etas) {
      f14 << num(R) << "," << num(eta) << "," << num(2.0e4 * (1 + 0.2 * eta)) << "," << num(2.0e4 * (1 + 0.2 * eta))
          << ",300,2.03e4\n";
      const double er = eps_R(eta, R);
      f15 << num(R) << "," << num(eta) << "," << num(er) << ",0.01," << num(0.9 - er) << ",0.01,0.03,0.002,0.01,0.001,"
          << "0.001,0.0001,0.06,0.004,1e-5\n";
      f16 << num(R) << "," << num(eta) << "," << num(0.1 * eta) << ",0.01,0.02,0.002,3\n";
      f18 << num(R) << "," << num(eta) << "," << num(er) << "," << num(0.66 - er) << ",0.3,0.04,1e-5\n";
    }
  }
  spit(data / "fig14_Es_eta.csv", f14.str());
  spit(data / "fig15_energy_split.csv", f15.str());
  spit(data / "fig16_jets.csv", f16.str());
  spit(data / "fig18_energy_stack.csv", f18.str());

  json a;
  a["study"] = "synthetic & test";
  a["code_version"] = "0.1.0-test-0123456789ab";
  a["configuration"] =
      "# a synthetic study: eta < eta_c is sampled densely\nname = \"synthetic\"\npreset = \"quick\"\n"
      "[grid]\nradii_cm = [6, 8, 10]\neta = [0.05, 0.11, 0.17]\nn_events = 10\n";
  a["events"] = 600;
  a["cpu_seconds"] = 7345.6;
  a["radii"] = radii;
  a["material"] = {{"E (dyn/cm^2)", 1.0e10}, {"rho (g/cm^3)", 2.7}, {"eps_max", 0.003}, {"h (cm)", 1.0}};
  a["lattice"] = {{"a (cm)", 1.0}, {"kind", "random Voronoi"}, {"seed", 7}};
  a["E_s_calibration"] = 2.03e4;
  a["E_s"] = E_s;
  a["E_s_pooled"] = E_s;
  a["E_s_pooled_relative_change"] = (E_s - 2.03e4) / 2.03e4;
  a["calibration_eta"] = 1.0;
  a["E_b"] = E_b;
  a["threshold"] = json::array();
  for (const double R : radii) {
    const double Ed = 1.234e5 * (R / 10.0);
    a["threshold"].push_back({{"R", R}, {"E_d", Ed}, {"E_d_error", 5.6e3}, {"eta_0", std::sqrt(Ed / E_b)}, {"n", 10}});
  }
  a["v0_range"] = {120.5, 2480.0};
  a["eta_c_epsR"] = {{"value", kEtaC}, {"error", 0.0123}};
  a["eta_c_M2M1"] = {{"value", 0.361}, {"error", 0.0151}};
  a["tau"] = {{"value", 2.0512}, {"error", 0.0344}, {"window", {0.1, 20.0}}, {"n", 11}, {"intercept", std::log(0.3)}};
  a["beta"] = {{"value", 0.142}, {"error", 0.021}, {"window", {0.01, 0.2}}, {"n", 8}, {"intercept", std::log(0.9)}};
  if (opt.gamma_fit) {
    a["gamma"] = {{"value", 1.80}, {"error", 0.15}, {"window", {0.01, 0.2}}, {"n", 8}, {"intercept", std::log(0.4)}};
  } else {
    a["gamma"] = nullptr;
  }
  a["moments"] = {{"3", {{"slope", 1.9}, {"error", 0.05}, {"intercept", std::log(0.8)}, {"threshold", 3.0}, {"n", 90}}},
                  {"5", {{"slope", 5.6}, {"error", 0.2}, {"intercept", std::log(0.5)}, {"threshold", 3.0}, {"n", 90}}}};
  a["scaling"] = json::array(
      {{{"from", "tau,beta"}, {"sigma", {0.361, 0.25}}, {"tau", {2.0512, 0.0344}}, {"beta", {0.142, 0.021}},
        {"gamma", {2.63, 1.9}}, {"alpha", {-0.91, 0.8}}},
       {{"from", "tau,gamma"}, {"sigma", {0.527, 0.06}}, {"tau", {2.0512, 0.0344}}, {"beta", {0.097, 0.07}},
        {"gamma", {1.80, 0.15}}, {"alpha", {0.006, 0.2}}},
       {{"from", "beta,gamma"}, {"sigma", {0.515, 0.04}}, {"tau", {2.073, 0.011}}, {"beta", {0.142, 0.021}},
        {"gamma", {1.80, 0.15}}, {"alpha", {-0.084, 0.15}}}});
  a["exact_percolation"] = {{"sigma", 36.0 / 91.0}, {"tau", 187.0 / 91.0}, {"beta", 5.0 / 36.0},
                            {"gamma", 43.0 / 18.0}, {"alpha", -2.0 / 3.0}};
  a["windows"] = {{"tau_m_range", {0.1, 20.0}},
                  {"beta_d_range", {0.01, 0.2}},
                  {"gamma_d_range", {0.01, 0.2}},
                  {"moments_threshold_M2M1", 3.0},
                  {"eta_c_parabola_points", 5},
                  {"bootstrap_resamples", 200}};
  if (!opt.several_R) {
    for (const char* k : {"tau", "beta", "gamma", "moments", "scaling", "eta_c_M2M1"}) a[k] = nullptr;
  }
  // Run checks: 10 events per grid point, none capped.
  a["grid_points"] = json::array();
  a["run_length"] = json::array();
  for (const double R : radii) {
    for (std::size_t i = 0; i < etas.size(); ++i) {
      a["grid_points"].push_back({{"R", R}, {"eta_index", i}, {"eta", etas[i]}, {"events", 10}, {"capped", 0},
                                  {"max_rel_error", 2.5e-7 * R}});
    }
    a["run_length"].push_back(
        {{"R", R}, {"events", 200}, {"capped", 0}, {"median_wave_crossings", 41.3}, {"median_steps", 123456}});
  }
  a["capped_events"] = 0;
  a["capped_calibration_events"] = 0;
  spit(data / "analysis.json", a.dump(2));

  if (opt.pictures) {
    const fs::path pics = root / "pictures";
    // Out of order on purpose (the page sorts by eta), plus one picture of another R.
    write_picture(pics, "10", "0.3", 9);
    write_picture(pics, "10", "0.09", 2);
    write_picture(pics, "10", "0.5", 16);
    write_picture(pics, "10", "0.2", 4);
    write_picture(pics, "6", "0.2", 4);
  }
}

bool is_png(const fs::path& p, std::uint32_t* w = nullptr, std::uint32_t* h = nullptr) {
  const std::string s = slurp(p);
  if (s.size() < 24 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return false;
  auto be32 = [&](std::size_t i) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[i])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + 3]));
  };
  if (w) *w = be32(16);
  if (h) *h = be32(20);
  return true;
}

const std::vector<std::string> kPlotted = {"fig02_energy",      "fig03_epsR",    "fig04_order",
                                           "fig05_epsR_by_R",   "fig06_F_eta",   "fig07_F_etac_by_R",
                                           "fig09_moments",     "fig10_beta",    "fig11_gamma",
                                           "fig14_Es_eta",      "fig15_energy_split", "fig16_jets",
                                           "fig18_energy_stack"};

TEST(Report, SyntheticStudyWithMissingCsvAndNullFit) {
  const fs::path root = test_dir();
  write_synthetic(root, {.fig08 = false, .gamma_fit = false});
  const fs::path rep = root / "report";
  write_report(rep, root / "pictures");

  ASSERT_TRUE(fs::exists(rep / "index.html"));
  const std::string html = slurp(rep / "index.html");
  EXPECT_NE(html.find("<title>fragsim report: synthetic &amp; test</title>"), std::string::npos);

  // Every figure with data: script, SVG, PNG, shown on the page and linked to its CSV.
  for (const auto& name : kPlotted) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(fs::exists(rep / (name + ".gp")));
    std::uint32_t w = 0, h = 0;
    ASSERT_TRUE(is_png(rep / (name + ".png"), &w, &h));
    EXPECT_EQ(w, 900u);
    EXPECT_EQ(h, 600u);
    EXPECT_GT(fs::file_size(rep / (name + ".svg")), 1000u);
    EXPECT_NE(html.find("src=\"" + name + ".png\""), std::string::npos);
    EXPECT_NE(html.find("href=\"" + name + ".svg\""), std::string::npos);
    EXPECT_NE(html.find("href=\"data/" + name + ".csv\""), std::string::npos);
    EXPECT_NE(html.find("id=\"fig" + name.substr(3, 2) + "\" class=\"fig\""), std::string::npos);
    EXPECT_NE(slurp(rep / (name + ".gp")).find("\"data/" + name + ".csv\""), std::string::npos);
    EXPECT_FALSE(fs::exists(rep / (name + ".log"))) << "gnuplot log left behind: " << slurp(rep / (name + ".log"));
  }
  // Figure 3 draws 1 - K_rigid/E_0 beside <eps_R>, each with its own key; figure 18 stacks the four
  // parts in a group of bars per R.
  {
    const std::string gp3 = slurp(rep / "fig03_epsR.gp");
    EXPECT_NE(gp3.find("title \"1 − K_{rigid}/E_0\""), std::string::npos);
    EXPECT_NE(gp3.find("title \"<ε_R> (beam energy at breaking)\""), std::string::npos);
    const std::string gp18 = slurp(rep / "fig18_energy_stack.gp");
    EXPECT_NE(gp18.find("set style histogram rowstacked"), std::string::npos);
    std::size_t groups = 0;
    for (auto p = gp18.find("newhistogram \"η at R = "); p != std::string::npos;
         p = gp18.find("newhistogram \"η at R = ", p + 1))
      ++groups;
    EXPECT_EQ(groups, 3u);  // one per R of the synthetic study
    EXPECT_NE(gp18.find("title \"left in the bodies\""), std::string::npos);
  }
  // Every PNG and SVG in the folder is real.
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(rep)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fig", 0) != 0) continue;
    if (e.path().extension() == ".png") {
      ++pngs;
      EXPECT_GT(fs::file_size(e.path()), 0u) << n;
      EXPECT_TRUE(is_png(e.path())) << n;
    } else if (e.path().extension() == ".svg") {
      const std::string s = slurp(e.path());
      EXPECT_TRUE(s.rfind("<?xml", 0) == 0 || s.find("<svg") != std::string::npos) << n;
    }
  }
  EXPECT_EQ(pngs, kPlotted.size() + 4);

  // Figure 1: the four pictures of R = 10 (the R with most pictures), sorted by eta.
  const std::vector<std::string> etas{"0.09", "0.2", "0.3", "0.5"};
  std::size_t last = 0;
  for (const auto& eta : etas) {
    SCOPED_TRACE(eta);
    EXPECT_TRUE(is_png(rep / ("fig01_final_eta" + eta + ".png")));
    EXPECT_TRUE(fs::exists(rep / ("fig01_final_eta" + eta + ".svg")));
    const auto pos = html.find("src=\"fig01_final_eta" + eta + ".png\"");
    ASSERT_NE(pos, std::string::npos);
    EXPECT_GT(pos, last);
    last = pos;
  }
  EXPECT_NE(html.find("R = 10 cm for η = 0.09, 0.2, 0.3, 0.5"), std::string::npos);

  // The missing CSV: figure 8 skipped with a note, nothing drawn.
  EXPECT_FALSE(fs::exists(rep / "fig08_M2M1_by_R.png"));
  EXPECT_NE(html.find("id=\"fig08\" class=\"fig skipped\""), std::string::npos);
  EXPECT_NE(html.find("<code>data/fig08_M2M1_by_R.csv</code> is missing"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"#fig08\">Figure 8</a> skipped"), std::string::npos);

  // The null fit: figure 11 is drawn without a line and says so; the table too.
  EXPECT_NE(html.find("γ is <span class=\"nm\">not measured</span>: no estimate could be made; so no fit line is drawn"),
            std::string::npos);
  const std::string gp11 = slurp(rep / "fig11_gamma.gp");
  EXPECT_EQ(gp11.find("fexp(x)"), std::string::npos);
  EXPECT_NE(gp11.find("γ not measured: no fit line"), std::string::npos);
  EXPECT_NE(slurp(rep / "fig10_beta.gp").find("fexp(x) with lines"), std::string::npos);

  // Curves picked per R from interleaved rows: one datablock per R.
  const std::string gp5 = slurp(rep / "fig05_epsR_by_R.gp");
  EXPECT_EQ(count(gp5, "set table $d"), 3u);
  EXPECT_NE(gp5.find("title \"R = 8 cm\""), std::string::npos);
  // Figure 6 labels each eta below or above eta_c.
  const std::string gp6 = slurp(rep / "fig06_F_eta.gp");
  EXPECT_NE(gp6.find("η = 0.29 (< η_c)"), std::string::npos);
  EXPECT_NE(gp6.find("η = 0.47 (> η_c)"), std::string::npos);

  // Tables: the numbers given, as value ± error.
  EXPECT_NE(html.find("2.051 ± 0.034"), std::string::npos);                          // tau
  EXPECT_NE(html.find("0.142 ± 0.021"), std::string::npos);                          // beta
  EXPECT_NE(html.find("0.352 ± 0.012"), std::string::npos);                          // eta_c (eps_R)
  EXPECT_NE(html.find("0.361 ± 0.015"), std::string::npos);                          // eta_c (M2/M1)
  EXPECT_NE(html.find("(1.234 ± 0.056) × 10<sup>5</sup>"), std::string::npos);     // E_d at R = 10
  EXPECT_NE(html.find("3.45 %"), std::string::npos);                                 // E_s relative change
  EXPECT_NE(html.find(">20300</td>"), std::string::npos);                             // E_s calibration
  EXPECT_NE(html.find("120.5 … 2480"), std::string::npos);                           // v0 range
  EXPECT_NE(html.find("random Voronoi"), std::string::npos);                         // lattice
  EXPECT_NE(html.find("rho (g/cm^3)"), std::string::npos);                           // material
  EXPECT_NE(html.find("<th>tau,gamma</th>"), std::string::npos);                     // scaling rows
  EXPECT_NE(html.find("2.073 ± 0.011"), std::string::npos);
  EXPECT_NE(html.find("exact, 2D percolation"), std::string::npos);
  EXPECT_NE(html.find("moments_threshold_M2M1"), std::string::npos);                 // windows
  EXPECT_NE(html.find("1.900 ± 0.050"), std::string::npos);                          // mu3/mu2

  // Provenance, and the configuration HTML-escaped.
  EXPECT_NE(html.find("0.1.0-test-0123456789ab"), std::string::npos);
  EXPECT_NE(html.find("<dd>600</dd>"), std::string::npos);
  EXPECT_NE(html.find("7346 s (2.04 h)"), std::string::npos);
  EXPECT_NE(html.find("# a synthetic study: eta &lt; eta_c is sampled densely"), std::string::npos);
  EXPECT_EQ(html.find("eta < eta_c"), std::string::npos);
  EXPECT_NE(html.find("name = &quot;synthetic&quot;"), std::string::npos);

  // Self-contained: no external resources.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_NE(html.find("<style>"), std::string::npos);
}

TEST(Report, CompleteSyntheticStudy) {
  const fs::path root = test_dir();
  write_synthetic(root, {});
  const fs::path rep = root / "report";
  write_report(rep, root / "pictures");
  const std::string html = slurp(rep / "index.html");
  EXPECT_TRUE(is_png(rep / "fig08_M2M1_by_R.png"));
  EXPECT_EQ(html.find(" skipped\">"), std::string::npos);
  EXPECT_EQ(html.find("Not drawn"), std::string::npos);
  EXPECT_EQ(html.find("gnuplot failed"), std::string::npos);
  EXPECT_NE(html.find("1.80 ± 0.15"), std::string::npos);  // gamma
  EXPECT_NE(slurp(rep / "fig11_gamma.gp").find("fexp(x) with lines"), std::string::npos);
  // Run checks: a row per grid point, no capped event, so no warning.
  EXPECT_EQ(html.find("capped-warning"), std::string::npos);
  EXPECT_NE(html.find("<p>No grid event reached the time cap.</p>"), std::string::npos);
  EXPECT_EQ(count(html, "<tr class=\"capped\">"), 0u);
  EXPECT_NE(html.find("<tr><th>10</th><td class=\"num\">0.11</td><td class=\"num\">10</td><td class=\"num\">0</td>"
                      "<td class=\"num\">2.5 × 10<sup>-6</sup></td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">41.3</td><td class=\"num\">123456</td>"), std::string::npos);
}

/// The items of the plot command of a gnuplot script: the lines after "plot \" up to
/// the first that does not end in ", \", each without its indent and ", \".
std::vector<std::string> plot_items(const std::string& gp) {
  std::vector<std::string> items;
  std::istringstream in(gp);
  std::string line;
  bool in_plot = false;
  while (std::getline(in, line)) {
    if (!in_plot) {
      in_plot = line == "plot \\";
      continue;
    }
    const std::size_t start = line.find_first_not_of(' ');
    const bool more = line.size() >= 3 && line.compare(line.size() - 3, 3, ", \\") == 0;
    items.push_back(line.substr(start, line.size() - start - (more ? 3 : 0)));
    if (!more) break;
  }
  return items;
}

/// The number that follows `key` in `text` (after one space), or NaN.
double number_after(const std::string& text, const std::string& key) {
  const std::size_t p = text.find(key);
  if (p == std::string::npos) return std::nan("");
  return std::stod(text.substr(p + key.size()));
}

TEST(Report, EnergyLinesAndEtaCMarksAreDrawnAtTheirValues) {
  // Figure 2 draws E_s and E_b of analysis.json as constant lines and E_0 from the
  // E_0_mean column of its CSV; figures 3 and 4 mark eta_c of the <eps_R> maximum
  // (eta_c_epsR: 0.352 +- 0.0123, not eta_c_M2M1 = 0.361) by a vertical line at the value
  // and a band of +- its error (STUDY.md section 6). The synthetic values are distinct, so
  // a swapped or misplaced line fails.
  const fs::path root = test_dir();
  write_synthetic(root, {});
  const fs::path rep = root / "report";
  write_report(rep, root / "pictures");
  const json a = json::parse(slurp(rep / "data" / "analysis.json"));
  const double E_s = a.at("E_s"), E_b = a.at("E_b");
  const double etac = a.at("eta_c_epsR").at("value"), etac_err = a.at("eta_c_epsR").at("error");
  ASSERT_NE(E_s, E_b);
  ASSERT_NE(etac, a.at("eta_c_M2M1").at("value").get<double>());

  const std::string gp2 = slurp(rep / "fig02_energy.gp");
  int n_Es = 0, n_Eb = 0, n_E0 = 0;
  for (const std::string& item : plot_items(gp2)) {
    if (item.find("title \"E_s = ") != std::string::npos) {
      ++n_Es;
      EXPECT_DOUBLE_EQ(std::stod(item), E_s) << item;  // a constant: the item starts with the value
      EXPECT_NE(item.find("with lines"), std::string::npos) << item;
    } else if (item.find("title \"E_b = ") != std::string::npos) {
      ++n_Eb;
      EXPECT_DOUBLE_EQ(std::stod(item), E_b) << item;
      EXPECT_NE(item.find("with lines"), std::string::npos) << item;
    } else if (item.find("title \"E_0\"") != std::string::npos) {
      ++n_E0;
      // "$dK using 1:2 with lines": datablock K must be the eta and E_0_mean columns of the CSV.
      ASSERT_EQ(item.rfind("$d", 0), 0u) << item;
      const std::string block = item.substr(0, item.find(' '));
      EXPECT_NE(item.find("using 1:2 with lines"), std::string::npos) << item;
      std::string header;
      std::getline(std::istringstream(slurp(rep / "data" / "fig02_energy.csv")) >> std::ws, header);
      std::vector<std::string> cols;
      std::istringstream h(header);
      for (std::string c; std::getline(h, c, ',');) cols.push_back(c);
      const auto col = [&](const std::string& name) {
        return std::to_string(std::find(cols.begin(), cols.end(), name) - cols.begin() + 1);
      };
      EXPECT_NE(gp2.find("set table " + block + "\nplot \"data/fig02_energy.csv\" using " + col("eta") + ":" +
                         col("E_0_mean") + " with table\n"),
                std::string::npos)
          << gp2;
    }
  }
  EXPECT_EQ(n_Es, 1);
  EXPECT_EQ(n_Eb, 1);
  EXPECT_EQ(n_E0, 1);
  // The caption names the E_s drawn: the calibrated one, never re-measured from the grid
  // (STUDY.md section 1).
  const std::string html = slurp(rep / "index.html");
  EXPECT_NE(html.find("E<sub>s</sub> (the calibrated energy per broken beam, dashed)"), std::string::npos);
  // E_b is the binding energy of the pair, N_c E_s, not the energy of one beam: so the caption, the
  // key of the line and Table 12 call it.
  EXPECT_NE(html.find("E<sub>b</sub> = ⟨N<sub>c</sub>⟩ E<sub>s</sub> (the binding energy of the pair"),
            std::string::npos);
  EXPECT_NE(html.find("E<sub>b</sub> = ⟨N<sub>c</sub>⟩ E<sub>s</sub>, the binding energy of the pair"),
            std::string::npos);
  EXPECT_EQ(html.find("breaking energy of one beam"), std::string::npos);
  EXPECT_NE(gp2.find("E_b = N_c E_s = "), std::string::npos);
  EXPECT_EQ(html.find("re-measured"), std::string::npos);

  for (const char* name : {"fig03_epsR", "fig04_order"}) {
    SCOPED_TRACE(name);
    const std::string gp = slurp(rep / (std::string(name) + ".gp"));
    // The line: from (eta_c, bottom) to (eta_c, top) of the graph.
    const std::size_t arrow = gp.find("set arrow ");
    ASSERT_NE(arrow, std::string::npos);
    const std::string line = gp.substr(arrow, gp.find('\n', arrow) - arrow);
    EXPECT_DOUBLE_EQ(number_after(line, " from "), etac) << line;
    EXPECT_DOUBLE_EQ(number_after(line, " to "), etac) << line;
    EXPECT_NE(line.find("nohead"), std::string::npos) << line;
    // The band: eta_c -+ its error across the graph.
    const std::size_t rect = gp.find("set object ");
    ASSERT_NE(rect, std::string::npos);
    const std::string band = gp.substr(rect, gp.find('\n', rect) - rect);
    EXPECT_NEAR(number_after(band, " rect from "), etac - etac_err, 1e-12) << band;
    EXPECT_NEAR(number_after(band, " to "), etac + etac_err, 1e-12) << band;
    // Named in the key with its value.
    bool keyed = false;
    for (const std::string& item : plot_items(gp)) {
      keyed = keyed || item.find("title \"η_c = 0.352 ± 0.012") != std::string::npos;
    }
    EXPECT_TRUE(keyed) << gp;
  }
}

// The critical point across sizes: the collapse figure at its exponents, the tables of the collapse,
// of tau pooled and beta, gamma with eta_c moved, and of the twin with each bias; what is not
// measured says so with its reason and shows no number.
TEST(Report, CriticalSectionShowsTheCollapseAndTheTwinsBias) {
  const fs::path root = test_dir();
  write_synthetic(root, {});
  const fs::path data = root / "report" / "data";
  json a = json::parse(slurp(data / "analysis.json"));
  const json nm = {{"value", nullptr}, {"error", nullptr}, {"reason", "its fit has 2 points, fewer than the 3 it needs"}};
  auto m = [](double v, double e) { return json{{"value", v}, {"error", e}}; };
  a["critical"] = {
      {"spacing", 0.02},
      {"collapse",
       {{"quality_S", 1.37}, {"points", 24}, {"eta_c", m(0.347, 0.004)}, {"gamma_over_nu", m(1.234, 0.05)},
        {"inv_nu", m(0.61, 0.03)}, {"reason", nullptr}}},
      {"eta_c_inf", m(0.331, 0.012)},
      {"by_R",
       {{{"R", 10.0},
         {"eta_c", m(0.352, 0.01)},
         {"eta_c_shift", 0.01},
         {"tau_pooled", {{{"half_width", 0.02}, {"points", 3}, {"events", 30}, {"tau", m(1.876, 0.03)}}}},
         {"beta", {{"eta_c_minus", m(0.21, 0.02)}, {"eta_c", m(0.19, 0.02)}, {"eta_c_plus", nm}}},
         {"gamma", {{"eta_c_minus", nm}, {"eta_c", m(0.98, 0.1)}, {"eta_c_plus", m(1.07, 0.1)}}}}}},
      {"twin",
       {{{"R", 10.0},
         {"L", 18},
         {"x_c", m(0.51, 0.01)},
         {"tau", m(1.9, 0.02)},
         {"beta", nm},
         {"gamma", m(0.94, 0.2)},
         {"mu3_mu2", m(2.1, 0.05)},
         {"mu5_mu2", m(4.4, 0.1)},
         {"exact", {{"x_c", 0.5}, {"tau", 2.0549}, {"beta", 0.1389}, {"gamma", 2.3889}, {"mu3_mu2", 2.058}, {"mu5_mu2", 4.174}}},
         {"bias",
          {{"x_c", m(0.01, 0.01)},
           {"tau", m(-0.1549, 0.02)},
           {"beta", {{"value", nullptr}, {"reason", "beta of the twin is not measured"}}},
           {"gamma", m(-1.4489, 0.2)},
           {"mu3_mu2", m(0.042, 0.05)},
           {"mu5_mu2", m(0.226, 0.1)}}}},
        {{"R", 8.0}, {"reason", "no twin: its grid is placed around eta_c, which is not measured: edge"}}}},
      {"twin_collapse", nullptr}};
  spit(data / "analysis.json", a.dump(2));
  std::ostringstream c;
  c << "R,eta,x_scaled,y_scaled,se_scaled\n";
  for (const double R : {6.0, 8.0, 10.0}) {
    for (int i = -3; i <= 3; ++i) c << R << "," << 0.35 + 0.02 * i << "," << 0.3 * i << "," << 1.0 / (1 + i * i) << ",0.05\n";
  }
  spit(data / "fig19_collapse.csv", c.str());
  const fs::path rep = root / "report";
  write_report(rep, root / "pictures");
  const std::string html = slurp(rep / "index.html");
  EXPECT_TRUE(is_png(rep / "fig19_collapse.png"));
  const std::string gp = slurp(rep / "fig19_collapse.gp");
  for (const char* R : {"R = 6 cm", "R = 8 cm", "R = 10 cm"}) EXPECT_NE(gp.find(R), std::string::npos) << R;
  const auto at = html.find("id=\"critical\"");
  ASSERT_NE(at, std::string::npos);
  const std::string sec = html.substr(at, html.find("</section>", at) - at);
  EXPECT_NE(sec.find("1.234 ± 0.050"), std::string::npos) << "gamma/nu of the collapse";
  EXPECT_NE(sec.find("0.331 ± 0.012"), std::string::npos) << "eta_c(R -> inf)";
  EXPECT_NE(sec.find("1.876 ± 0.030"), std::string::npos) << "tau pooled";
  EXPECT_NE(sec.find("-1.45 ± 0.20"), std::string::npos) << "the twin's gamma bias";
  EXPECT_NE(sec.find("its fit has 2 points, fewer than the 3 it needs"), std::string::npos);
  EXPECT_NE(sec.find("beta of the twin is not measured"), std::string::npos);
  EXPECT_NE(sec.find("no twin: its grid is placed around eta_c"), std::string::npos);
  // A bias consistent with zero is shown as it is, not as "not measured".
  EXPECT_NE(sec.find("0.010 ± 0.010"), std::string::npos) << "the twin's x_c bias";
  // The figure's caption quotes the collapse's parameters.
  EXPECT_NE(html.find("1/ν = 0.610 ± 0.030"), std::string::npos);
}

// A collapse whose gamma/nu is measured but whose 1/nu the data do not bound: no figure 19, and
// its note names 1/nu with the reason (not gamma/nu, which is measured).
TEST(Report, ACollapseWithOneParameterNotMeasuredNamesThatOne) {
  const fs::path root = test_dir();
  write_synthetic(root, {});
  const fs::path data = root / "report" / "data";
  json a = json::parse(slurp(data / "analysis.json"));
  const std::string why = "the collapse does not bound 1/nu: S stays below 0.15 out to the box's edge";
  a["critical"] = {{"spacing", 0.02},
                   {"collapse",
                    {{"quality_S", 0.08},
                     {"points", 13},
                     {"eta_c", {{"value", 0.30}, {"error", 0.01}}},
                     {"gamma_over_nu", {{"value", 1.78}, {"error", 0.2}}},
                     {"inv_nu", {{"value", nullptr}, {"error", nullptr}, {"reason", why}}},
                     {"reason", nullptr}}},
                   {"eta_c_inf", {{"value", nullptr}, {"reason", "1/nu is not measured: " + why}}}};
  spit(data / "analysis.json", a.dump(2));
  const fs::path rep = root / "report";
  write_report(rep, root / "pictures");
  EXPECT_FALSE(fs::exists(rep / "fig19_collapse.png"));
  const std::string html = slurp(rep / "index.html");
  EXPECT_NE(html.find("1/ν is <span class=\"nm\">not measured</span>: the collapse does not bound 1/nu"),
            std::string::npos);
  EXPECT_EQ(html.find("γ/ν is <span class=\"nm\">not measured"), std::string::npos);
}

// Without "critical" (an analysis of an older fragsim): no section, no figure 19.
TEST(Report, NoCriticalMemberNoSectionAndNoFigure19) {
  const fs::path root = test_dir();
  write_synthetic(root, {});
  write_report(root / "report", root / "pictures");
  const std::string html = slurp(root / "report" / "index.html");
  EXPECT_EQ(html.find("id=\"critical\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"fig19\""), std::string::npos);
}

TEST(Report, OneRadiusNoFitsNoPictures) {
  const fs::path root = test_dir();
  write_synthetic(root, {.several_R = false, .pictures = false});
  const fs::path rep = root / "report";
  fs::remove_all(root / "pictures");
  ASSERT_NO_THROW(write_report(rep, root / "pictures"));
  const std::string html = slurp(rep / "index.html");
  for (const char* name : {"fig05_epsR_by_R", "fig07_F_etac_by_R", "fig08_M2M1_by_R"}) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(fs::exists(rep / (std::string(name) + ".png")));
    EXPECT_NE(html.find("<code>data/" + std::string(name) + ".csv</code> has no rows"), std::string::npos);
  }
  EXPECT_NE(html.find("id=\"fig01\" class=\"fig wide skipped\""), std::string::npos);
  EXPECT_NE(html.find("no pictures folder"), std::string::npos);
  // The fits are null: figures still drawn, without lines, and the tables say so.
  EXPECT_TRUE(is_png(rep / "fig10_beta.png"));
  EXPECT_NE(html.find("β is <span class=\"nm\">not measured</span>: no estimate could be made"), std::string::npos);
  EXPECT_NE(html.find("<li>Not measured: no estimate could be made.</li>"), std::string::npos);
  EXPECT_EQ(html.find("<th>tau,beta</th>"), std::string::npos);
  EXPECT_NE(html.find("exact, 2D percolation"), std::string::npos);
  EXPECT_TRUE(is_png(rep / "fig03_epsR.png"));
}

TEST(Report, EmptyDataFolderStillWritesAPage) {
  const fs::path root = test_dir();
  const fs::path rep = root / "report";
  spit(rep / "data" / "analysis.json", R"({"study": "empty", "tau": null, "radii": []})");
  ASSERT_NO_THROW(write_report(rep, root / "pictures"));
  const std::string html = slurp(rep / "index.html");
  for (int n = 1; n <= 11; ++n) {
    char id[32];
    std::snprintf(id, sizeof id, "id=\"fig%02d\"", n);
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  EXPECT_EQ(count(html, " skipped\">"), 15u);  // every figure of the table but 17 (no variants)
  // An analysis.json without run checks (an older fragsim's) says so, and warns of nothing.
  EXPECT_NE(html.find("Not given in analysis.json (an analysis of an older fragsim)"), std::string::npos);
  EXPECT_EQ(html.find("capped-warning"), std::string::npos);
}

TEST(Report, GapsNanAndAwkwardFolderName) {
  const fs::path base = test_dir();
  const fs::path root = base / "a folder's name";
  fs::create_directories(root / "report" / "data");
  fs::create_directories(root / "pictures");
  write_synthetic(root, {});
  const fs::path data = root / "report" / "data";
  // Empty and non-numeric fields; a curve (R = 8) with no finite value at all;
  // columns in another order than the contract's.
  spit(data / "fig03_epsR.csv", "eta,mean,se\n0.1,0.2,0.01\n0.2,,0.01\n0.3,nan,\n0.4,0.35,0.02\n0.5,0.3,0.02\n");
  spit(data / "fig05_epsR_by_R.csv",
       "eta,R,se,mean\n0.1,6,0.01,0.2\n0.1,8,0.01,nan\n0.2,6,0.01,0.3\n0.2,8,0.01,\n0.3,6,0.01,0.25\n");
  // No point in the fit window.
  spit(data / "fig10_beta.csv", "d,y,used\n0.01,0.5,0\n0.02,0.55,0\n0.04,0.6,0\n");
  // Non-positive values on log axes only.
  spit(data / "fig11_gamma.csv", "d,y,used\n0.01,0,1\n0.02,-1,1\n");
  const fs::path rep = root / "report";
  ASSERT_NO_THROW(write_report(rep, root / "pictures"));
  const std::string html = slurp(rep / "index.html");
  EXPECT_EQ(html.find("gnuplot failed"), std::string::npos) << html.substr(html.find("gnuplot failed") == std::string::npos ? 0 : html.find("gnuplot failed"), 800);
  for (const char* name : {"fig03_epsR", "fig05_epsR_by_R", "fig10_beta"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(is_png(rep / (std::string(name) + ".png")));
  }
  const std::string gp5 = slurp(rep / "fig05_epsR_by_R.gp");
  EXPECT_EQ(count(gp5, "set table $d"), 1u);   // only R = 6 has values
  EXPECT_EQ(gp5.find("R = 8 cm"), std::string::npos);
  EXPECT_FALSE(fs::exists(rep / "fig11_gamma.png"));
  EXPECT_NE(html.find("no positive (d, y) pairs"), std::string::npos);
}

TEST(Report, MissingAnalysisJsonThrows) {
  const fs::path root = test_dir();
  try {
    write_report(root / "report", root / "pictures");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.json"), std::string::npos) << e.what();
  }
}

TEST(Report, WithoutGnuplotTellsWhatToInstall) {
  const fs::path root = test_dir();
  write_synthetic(root, {});
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", (root / "nothing-here").c_str(), 1);
  std::string message;
  try {
    write_report(root / "report", root / "pictures");
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_NE(message.find("install gnuplot-nox"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(root / "report" / "index.html"));
}

}  // namespace
}  // namespace fragsim

namespace fragsim::report_detail {
namespace {

/// The values of a gnuplot tics list "set ytics ("a" v, "b" w, ...)".
std::vector<double> tic_values(const std::string& s) {
  std::vector<double> v;
  const std::size_t open = s.find("tics (");
  if (open == std::string::npos) return v;
  std::istringstream in(s.substr(open + 6, s.find(')', open) - open - 6));
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item.substr(item.rfind(' ') + 1)));
  return v;
}

// A log axis over less than a decade of data: its range is the data's widened by the factors,
// and its labels, within that range, are spaced so that they do not crowd (gnuplot's own range
// widens to whole decades, where the labels of 1 ... 9 x 10^k ran into each other).
TEST(ReportAxes, ALogAxisSpansTheDataWidenedAndLabelsItWithoutCrowding) {
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{360.0, 1150.0}, {0.77, 1.0}, {0.02, 0.9}, {3.0, 3.0}}) {
    const std::string s = log_axis("y", lo, hi, 1.8, 1.4);
    ASSERT_EQ(s.rfind("set yrange [", 0), 0u) << s;
    const double a = std::stod(s.substr(12)), b = std::stod(s.substr(s.find(':') + 1));
    EXPECT_DOUBLE_EQ(a, lo / 1.8);
    EXPECT_DOUBLE_EQ(b, hi * 1.4);
    if (std::log10(b / a) >= 2.0) {  // two decades or more: gnuplot's labels at the powers of ten
      EXPECT_EQ(s.find("tics ("), std::string::npos) << s;
      continue;
    }
    std::vector<double> in;
    for (double v : tic_values(s)) {
      if (v >= a && v <= b) in.push_back(v);
    }
    EXPECT_GE(in.size(), 2u) << s;
    for (std::size_t i = 1; i < in.size(); ++i) {
      EXPECT_GE(std::log10(in[i] / in[i - 1]), 0.05 * std::log10(b / a)) << in[i - 1] << " and " << in[i] << ": " << s;
    }
  }
  EXPECT_EQ(log_axis("y", 0.0, 1.0, 1.8, 1.4), "");
  EXPECT_EQ(log_axis("y", 2.0, 1.0, 1.8, 1.4), "");
}

}  // namespace
}  // namespace fragsim::report_detail
