// VTK output: a .vtp of a two-polygon snapshot, its beams and walls, and a .pvd collection;
// the particle files (extended XYZ, LAMMPS dump local) of the same snapshot.
#include <unistd.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fragsim/io/particles.hpp"
#include "fragsim/io/vtk.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;

fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("fragsim_vtk_") + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

/// The text between the opening tag of the DataArray named `name` and its end.
std::string array_text(const std::string& xml, const std::string& name) {
  const std::size_t a = xml.find("Name=\"" + name + "\"");
  if (a == std::string::npos) return {};
  const std::size_t b = xml.find('>', a) + 1;
  const std::size_t e = xml.find("</DataArray>", b);
  return xml.substr(b, e - b);
}

template <class T>
std::vector<T> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<T> v;
  T x{};
  while (in >> x) v.push_back(x);
  return v;
}

/// A triangle (fragment 0, body A) and a square (fragment 1, body B), with
/// coordinates that need all 17 digits.
Snapshot two_polygons() {
  Snapshot s;
  s.time = 1.0 / 3.0 * 1e-3;
  s.vbeg = {0, 3, 7};
  s.vx = {0.1, 1.0 / 3.0, 0.0, 2.0, 3.0, 3.0, 2.0};
  s.vy = {0.0, 0.0, 2.0 / 3.0, 0.0, 0.0, 1.0, 1.0 + 1e-16 * 3};
  s.cx = {0.144, 2.5};
  s.cy = {0.222, 0.5};
  s.ux = {-1234.5678901234567, 250.0};
  s.uy = {0.1 + 0.2, -7.0};
  s.omega = {3.0, -0.001};
  s.body = {0, 1};
  s.fragment = {0, 1};
  s.fragment_size = {1, 1};
  return s;
}

TEST(Vtk, VtpHasPolysPointsAndCellData) {
  const fs::path d = test_dir();
  const Snapshot s = two_polygons();
  write_vtp(s, d / "s.vtp");
  const std::string x = slurp(d / "s.vtp");
  EXPECT_EQ(x.rfind("<?xml", 0), 0u);
  EXPECT_NE(x.find("<VTKFile type=\"PolyData\""), std::string::npos);
  EXPECT_NE(x.find("NumberOfPolys=\"2\""), std::string::npos);
  EXPECT_NE(x.find("NumberOfPoints=\"7\""), std::string::npos);
  EXPECT_NE(x.find("type=\"Int32\" Name=\"fragment\""), std::string::npos);
  EXPECT_NE(x.find("type=\"UInt8\" Name=\"body\""), std::string::npos);
  EXPECT_NE(x.find("type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(x.find("type=\"Float64\" Name=\"omega\""), std::string::npos);
  EXPECT_EQ(count(x, "<DataArray"), count(x, "</DataArray>"));
  EXPECT_EQ(count(x, "<DataArray"), 8u);  // TimeValue, Points, connectivity, offsets and 4 cell arrays

  // Points: 3-d, z = 0, exact.
  const auto pts = numbers<double>(array_text(x, "Points"));
  ASSERT_EQ(pts.size(), 21u);
  for (std::size_t v = 0; v < 7; ++v) {
    EXPECT_EQ(pts[3 * v], s.vx[v]) << v;
    EXPECT_EQ(pts[3 * v + 1], s.vy[v]) << v;
    EXPECT_EQ(pts[3 * v + 2], 0.0) << v;
  }
  EXPECT_EQ(numbers<long>(array_text(x, "connectivity")), (std::vector<long>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(numbers<long>(array_text(x, "offsets")), (std::vector<long>{3, 7}));
  EXPECT_EQ(numbers<int>(array_text(x, "fragment")), (std::vector<int>{0, 1}));
  EXPECT_EQ(numbers<int>(array_text(x, "body")), (std::vector<int>{0, 1}));  // numbers, not characters
  const auto vel = numbers<double>(array_text(x, "velocity"));
  EXPECT_EQ(vel, (std::vector<double>{-1234.5678901234567, 0.1 + 0.2, 0.0, 250.0, -7.0, 0.0}));
  EXPECT_EQ(numbers<double>(array_text(x, "omega")), (std::vector<double>{3.0, -0.001}));
  EXPECT_EQ(numbers<double>(array_text(x, "TimeValue")), (std::vector<double>{s.time}));
  fs::remove_all(d);
}

TEST(Vtk, WallsAreAFieldArrayOfPointAndNormal) {
  const fs::path d = test_dir();
  Snapshot s = two_polygons();
  write_vtp(s, d / "plain.vtp");
  const std::string plain = slurp(d / "plain.vtp");
  EXPECT_EQ(plain.find("Name=\"walls\""), std::string::npos);  // without walls the file is as before
  s.walls = {{4.0 + 1.0 / 3.0, 0.0, -1.0, 0.0}, {0.0, -2.0, 0.6, 0.8}};
  write_vtp(s, d / "walls.vtp");
  const std::string x = slurp(d / "walls.vtp");
  EXPECT_NE(x.find("<DataArray type=\"Float64\" Name=\"walls\" NumberOfComponents=\"4\" NumberOfTuples=\"2\""),
            std::string::npos);
  EXPECT_LT(x.find("Name=\"walls\""), x.find("</FieldData>"));  // field data, not a cell or point array
  EXPECT_EQ(numbers<double>(array_text(x, "walls")), (std::vector<double>{4.0 + 1.0 / 3.0, 0.0, -1.0, 0.0, 0.0, -2.0, 0.6, 0.8}));
  EXPECT_EQ(count(x, "<DataArray"), count(plain, "<DataArray") + 1);
  fs::remove_all(d);
}

TEST(Vtk, EmptySnapshotIsAValidFile) {
  const fs::path d = test_dir();
  write_vtp(Snapshot{}, d / "e.vtp");
  const std::string x = slurp(d / "e.vtp");
  EXPECT_NE(x.find("NumberOfPolys=\"0\""), std::string::npos);
  EXPECT_NE(x.find("NumberOfPoints=\"0\""), std::string::npos);
  fs::remove_all(d);
}

TEST(Vtk, InconsistentSnapshotThrows) {
  const fs::path d = test_dir();
  Snapshot s = two_polygons();
  s.fragment.pop_back();
  EXPECT_THROW(write_vtp(s, d / "bad.vtp"), std::runtime_error);
  fs::remove_all(d);
}

TEST(Vtk, PvdListsTheEntries) {
  const fs::path d = test_dir();
  const std::vector<std::pair<double, std::string>> e{
      {0.0, "vtk/state_00000.vtp"}, {1.0 / 3.0, "vtk/state_00001.vtp"}, {2.5e-3, "vtk/final & last.vtp"}};
  write_pvd(e, d / "states.pvd");
  const std::string x = slurp(d / "states.pvd");
  EXPECT_NE(x.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_EQ(count(x, "<DataSet "), 3u);
  EXPECT_NE(x.find("timestep=\"0\" group=\"\" part=\"0\" file=\"vtk/state_00000.vtp\""), std::string::npos) << x;
  EXPECT_NE(x.find("timestep=\"0.3333333333333333\""), std::string::npos) << x;
  EXPECT_NE(x.find("file=\"vtk/state_00001.vtp\""), std::string::npos);
  EXPECT_NE(x.find("file=\"vtk/final &amp; last.vtp\""), std::string::npos);
  EXPECT_LT(x.find("state_00000"), x.find("state_00001"));  // in the given order
  fs::remove_all(d);
}

/// two_polygons() with one beam between them and the arrays the particle files need.
Snapshot two_polygons_with_a_beam() {
  Snapshot s = two_polygons();
  s.step = 42;
  s.phi = {0.5, -0.25};
  s.mass = {1.5, 2.0};
  s.radius = {0.3, 0.6};
  s.beams = {{0, 1}};
  s.beam_strain = {0.01};
  s.beam_rotation = {0.02};
  s.beam_stretch_term = {0.25};
  s.beam_bend_term = {0.125};
  s.beam_load = {0.375};
  return s;
}

TEST(Vtk, BeamsAreLinesBetweenCentroidsWithTheBreakingTerms) {
  const fs::path d = test_dir();
  const Snapshot s = two_polygons_with_a_beam();
  write_beams_vtp(s, d / "b.vtp");
  const std::string x = slurp(d / "b.vtp");
  EXPECT_NE(x.find("NumberOfPoints=\"2\""), std::string::npos);
  EXPECT_NE(x.find("NumberOfLines=\"1\""), std::string::npos);
  EXPECT_EQ(numbers<double>(array_text(x, "Points")), (std::vector<double>{0.144, 0.222, 0.0, 2.5, 0.5, 0.0}));
  EXPECT_EQ(numbers<int>(array_text(x, "connectivity")), (std::vector<int>{0, 1}));
  EXPECT_EQ(numbers<double>(array_text(x, "load")), std::vector<double>{0.375});
  EXPECT_EQ(numbers<double>(array_text(x, "strain")), std::vector<double>{0.01});
  EXPECT_EQ(count(x, "<DataArray"), count(x, "</DataArray>"));
  // A beam that names a polygon the snapshot does not have is refused, not written.
  Snapshot bad = s;
  bad.beams = {{0, 2}};
  EXPECT_THROW(write_beams_vtp(bad, d / "bad.vtp"), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "bad.vtp"));
}

TEST(Vtk, WallLinesPassThroughTheWallWithItsNormal) {
  const fs::path d = test_dir();
  Snapshot s = two_polygons();
  s.walls = {{{3.0, 0.0, -1.0, 0.0}}};  // the line x = 3, free space towards -x
  write_walls_vtp(s, 0.0, 0.0, 10.0, d / "w.vtp");
  const std::string x = slurp(d / "w.vtp");
  const auto pts = numbers<double>(array_text(x, "Points"));
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_EQ(pts[0], 3.0);
  EXPECT_EQ(pts[3], 3.0);
  EXPECT_NEAR(std::fabs(pts[1] - pts[4]), 10.0 * std::sqrt(2.0), 1e-12);  // the square's diagonal
  EXPECT_EQ(numbers<double>(array_text(x, "normal")), (std::vector<double>{-1.0, 0.0, 0.0}));
}

TEST(Vtk, PvdPartsAreWritten) {
  const fs::path d = test_dir();
  write_pvd(std::vector<PvdEntry>{{0.5, 0, "a.vtp"}, {0.5, 1, "b.vtp"}}, d / "c.pvd");
  const std::string x = slurp(d / "c.pvd");
  EXPECT_NE(x.find("part=\"0\" file=\"a.vtp\""), std::string::npos);
  EXPECT_NE(x.find("part=\"1\" file=\"b.vtp\""), std::string::npos);
}

TEST(Particles, XyzAndDumpHoldEveryColumn) {
  const fs::path d = test_dir();
  const Snapshot s = two_polygons_with_a_beam();
  write_extxyz(s, s.step, d / "p.xyz");
  write_bonds_dump(s, s.step, d / "b.dump");
  std::istringstream xyz(slurp(d / "p.xyz"));
  std::string line;
  std::getline(xyz, line);
  EXPECT_EQ(line, "2");
  std::getline(xyz, line);
  EXPECT_NE(line.find("Properties=id:I:1:body:I:1:fragment:I:1:pos:R:3:velo:R:3:omega:R:1:phi:R:1:mass:R:1:radius:R:1"),
            std::string::npos);
  EXPECT_NE(line.find("step=42"), std::string::npos);
  std::getline(xyz, line);
  EXPECT_EQ(numbers<double>(line), (std::vector<double>{1, 0, 0, 0.144, 0.222, 0, -1234.5678901234567, 0.1 + 0.2, 0,
                                                        3.0, 0.5, 1.5, 0.3}));
  const std::string dump = slurp(d / "b.dump");
  EXPECT_EQ(dump.rfind("ITEM: TIMESTEP\n42\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS ff ff ff\n", 0), 0u);
  EXPECT_NE(dump.find("ITEM: ENTRIES index batom1 batom2 strain rotation stretch_term bend_term load\n"
                      "1 1 2 0.01 0.02 0.25 0.125 0.375\n"),
            std::string::npos);
  Snapshot bad = s;
  bad.mass.pop_back();
  EXPECT_THROW(write_extxyz(bad, 0, d / "bad.xyz"), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "bad.xyz"));
}

TEST(Vtk, MissingFolderThrowsNamingThePath) {
  const fs::path dir = fs::temp_directory_path() / "fragsim_no_such_folder_vtk";
  fs::remove_all(dir);
  const fs::path vtp = dir / "s.vtp", pvd = dir / "s.pvd";
  try {
    write_vtp(two_polygons(), vtp);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(vtp.string()), std::string::npos) << e.what();
  }
  try {
    write_pvd({{0.0, "a.vtp"}}, pvd);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(pvd.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fragsim
