// Pictures: SVG and PNG of a small hand-made snapshot.
#include <unistd.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

// Through its folder: the test target has no cairo include path of its own (cairo
// reaches it only as a link dependency of fragsim_lib).
#include <cairo/cairo.h>

#include "fragsim/io/picture.hpp"
#include "io/frames.hpp"

namespace fragsim {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test (tests may run in parallel processes).
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("fragsim_picture_") + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// 3 x 3 unit squares, polygon k = 3 j + i covers [i, i+1] x [j, j+1]. Columns 0
/// and 1 are fragment 0 (6 polygons), column 2 fragment 1 (3 polygons); one beam
/// joins polygons 0 and 1 (bottom row).
Snapshot squares() {
  Snapshot s;
  s.time = 1e-3;
  s.vbeg.push_back(0);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const double x = i, y = j;
      const std::array<double, 8> v{x, y, x + 1, y, x + 1, y + 1, x, y + 1};  // counter-clockwise
      for (int c = 0; c < 4; ++c) {
        s.vx.push_back(v[2 * c]);
        s.vy.push_back(v[2 * c + 1]);
      }
      s.vbeg.push_back(static_cast<std::uint32_t>(s.vx.size()));
      s.cx.push_back(x + 0.5);
      s.cy.push_back(y + 0.5);
      s.ux.push_back(0.0);
      s.uy.push_back(0.0);
      s.omega.push_back(0.0);
      s.body.push_back(0);
      s.fragment.push_back(i < 2 ? 0 : 1);
    }
  s.fragment_size = {6, 3};
  s.beams = {{0u, 1u}};
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Png {
  cairo_surface_t* surf = nullptr;
  explicit Png(const fs::path& p) : surf(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(surf); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  [[nodiscard]] bool ok() const { return cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(surf); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(surf); }
  /// (r, g, b) in 0..255 of pixel (x, y), y down.
  [[nodiscard]] std::array<int, 3> rgb(int x, int y) const {
    cairo_surface_flush(surf);
    const unsigned char* data = cairo_image_surface_get_data(surf);
    const int stride = cairo_image_surface_get_stride(surf);
    std::uint32_t px = 0;
    std::memcpy(&px, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
    return {static_cast<int>((px >> 16) & 0xff), static_cast<int>((px >> 8) & 0xff), static_cast<int>(px & 0xff)};
  }
};

/// The pixel of world point (x, y) for the 3 x 3 squares without a title: the
/// world box [0, 3]^2 with a 4% margin (0.12) on each side, y up.
std::array<int, 2> pixel_of(double x, double y, int width) {
  const double scale = width / 3.24;
  return {static_cast<int>(std::floor((x + 0.12) * scale)), static_cast<int>(std::floor((3.12 - y) * scale))};
}

bool is_white(std::array<int, 3> c) { return c[0] > 250 && c[1] > 250 && c[2] > 250; }
bool is_grey(std::array<int, 3> c) { return std::abs(c[0] - c[1]) < 4 && std::abs(c[1] - c[2]) < 4; }

TEST(Picture, SvgIsWritten) {
  const fs::path d = test_dir();
  PictureOptions opt;
  opt.frame_pieces = false;  // pixel_of() maps the box of all vertices
  opt.title = "3 x 3 squares, t = 1 ms";
  write_picture_svg(squares(), d / "p.svg", opt);
  ASSERT_TRUE(fs::exists(d / "p.svg"));
  const std::string svg = slurp(d / "p.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("width=\"1400"), std::string::npos) << svg.substr(0, 400);
  fs::remove_all(d);
}

/// One <path> of an SVG drawn by Cairo: its style, and the points of its path data.
struct SvgPath {
  bool filled = false;               ///< "stroke:none" with a fill colour; otherwise a stroke
  std::array<double, 3> rgb{};       ///< fill or stroke colour, in percent
  std::vector<std::array<double, 2>> points;  ///< M and L points in order, the closing repeat dropped
};

/// The paths drawn on the page (after <g id="surfaceN">, N counting Cairo's surfaces of
/// the process; the glyph definitions before it are not drawings).
std::vector<SvgPath> drawn_paths(const std::string& svg) {
  std::vector<SvgPath> out;
  const std::size_t page = svg.find("<g id=\"surface");
  if (page == std::string::npos) return out;
  const std::string body = svg.substr(page);
  const std::regex path_re(R"re(<path style="([^"]*)" d="([^"]*)"/>)re");
  const std::regex colour_re(R"re((fill|stroke):rgb\(([-0-9.e]+)%,([-0-9.e]+)%,([-0-9.e]+)%\))re");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), path_re); it != std::sregex_iterator(); ++it) {
    const std::string style = (*it)[1], d = (*it)[2];
    SvgPath p;
    p.filled = style.find("stroke:none") != std::string::npos;
    for (auto c = std::sregex_iterator(style.begin(), style.end(), colour_re); c != std::sregex_iterator(); ++c) {
      if (((*c)[1] == "fill") == p.filled) p.rgb = {std::stod((*c)[2]), std::stod((*c)[3]), std::stod((*c)[4])};
    }
    std::istringstream in(d);
    std::string op;
    bool closed = false;
    while (in >> op) {
      if (op == "Z") {
        closed = true;
        continue;
      }
      std::array<double, 2> xy{};
      in >> xy[0] >> xy[1];
      if (!closed) p.points.push_back(xy);  // after Z, Cairo repeats the first point as a move
    }
    out.push_back(std::move(p));
  }
  return out;
}

TEST(Picture, SvgDrawsEveryPolygonFilledByFragmentThenOutlinesAndBeams) {
  // The 3 x 3 squares at 700 px without a title: world [0, 3]^2 with the 4% margin, so
  // x_px = (x + 0.12) 700 / 3.24 and y_px = (3.12 - y) 700 / 3.24 (y down). Each
  // polygon must be one filled path through its four corners in that order, in the
  // colour of its fragment (one colour per fragment, two fragments two colours, neither
  // white nor grey); then one outline per polygon over the same corners; then the one
  // beam from centroid 0 to centroid 1. An empty, mirrored or miscoloured drawing fails.
  const fs::path d = test_dir();
  PictureOptions opt;
  opt.frame_pieces = false;
  opt.width_px = 700;
  const Snapshot s = squares();
  write_picture_svg(s, d / "p.svg", opt);
  const std::vector<SvgPath> paths = drawn_paths(slurp(d / "p.svg"));
  const double scale = 700.0 / 3.24;
  auto page = [&](double x, double y) { return std::array<double, 2>{(x + 0.12) * scale, (3.12 - y) * scale}; };
  auto same_points = [&](const SvgPath& p, std::size_t k) {
    const std::size_t n = s.vbeg[k + 1] - s.vbeg[k];
    if (p.points.size() != n) return false;
    for (std::size_t v = 0; v < n; ++v) {
      const auto want = page(s.vx[s.vbeg[k] + v], s.vy[s.vbeg[k] + v]);
      // Cairo writes coordinates in fixed point with 1/256 px steps.
      if (std::fabs(p.points[v][0] - want[0]) > 0.01 || std::fabs(p.points[v][1] - want[1]) > 0.01) return false;
    }
    return true;
  };
  std::vector<int> fills(s.size(), 0), outlines(s.size(), 0);
  std::vector<std::array<double, 3>> colour(s.size());
  std::size_t last_fill = 0, first_outline = paths.size();
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (!same_points(paths[i], k)) continue;
      if (paths[i].filled) {
        ++fills[k];
        colour[k] = paths[i].rgb;
        last_fill = std::max(last_fill, i);
      } else {
        ++outlines[k];
        first_outline = std::min(first_outline, i);
      }
    }
  }
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(fills[k], 1) << "polygon " << k;
    EXPECT_EQ(outlines[k], 1) << "polygon " << k;
  }
  EXPECT_LT(last_fill, first_outline);  // fills first, outlines on top
  auto grey_or_white = [](const std::array<double, 3>& c) {
    return std::fabs(c[0] - c[1]) < 1.0 && std::fabs(c[1] - c[2]) < 1.0;
  };
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_FALSE(grey_or_white(colour[k])) << "polygon " << k;
    for (std::size_t j = 0; j < k; ++j) {
      EXPECT_EQ(colour[k] == colour[j], s.fragment[k] == s.fragment[j]) << "polygons " << j << " and " << k;
    }
  }
  // The beam: a stroke from the centroid of polygon 0 to that of polygon 1, drawn last.
  int beams = 0;
  const auto a = page(s.cx[0], s.cy[0]), b = page(s.cx[1], s.cy[1]);
  for (const SvgPath& p : paths) {
    if (p.filled || p.points.size() != 2) continue;
    ++beams;
    EXPECT_NEAR(p.points[0][0], a[0], 0.01);
    EXPECT_NEAR(p.points[0][1], a[1], 0.01);
    EXPECT_NEAR(p.points[1][0], b[0], 0.01);
    EXPECT_NEAR(p.points[1][1], b[1], 0.01);
  }
  EXPECT_EQ(beams, 1);
  fs::remove_all(d);
}

TEST(Picture, PngHasSignatureWidthAndAspectRatio) {
  const fs::path d = test_dir();
  PictureOptions opt;
  opt.frame_pieces = false;  // pixel_of() maps the box of all vertices
  opt.width_px = 600;
  write_picture_png(squares(), d / "p.png", opt);
  const std::string bytes = slurp(d / "p.png");
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  Png png(d / "p.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 600);
  // A square world (600 px) plus the band of the scale bar below it.
  EXPECT_GE(png.height(), 600);
  EXPECT_LE(png.height(), 640);

  opt.title = "with a title";
  write_picture_png(squares(), d / "t.png", opt);
  Png t(d / "t.png");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t.width(), 600);
  EXPECT_GT(t.height(), png.height());  // the title band is added on top
  fs::remove_all(d);
}

TEST(Picture, FragmentsAreFilledWithDistinctColours) {
  const fs::path d = test_dir();
  PictureOptions opt;
  opt.frame_pieces = false;  // pixel_of() maps the box of all vertices
  opt.width_px = 500;
  write_picture_png(squares(), d / "p.png", opt);
  Png png(d / "p.png");
  ASSERT_TRUE(png.ok());
  // Inside the middle square (fragment 0, the heaviest), away from edges and beams.
  const auto p0 = pixel_of(1.3, 1.7, opt.width_px);
  const auto c0 = png.rgb(p0[0], p0[1]);
  EXPECT_FALSE(is_white(c0));
  EXPECT_FALSE(is_grey(c0));  // the largest fragments are coloured
  // The right column, fragment 1, has another colour.
  const auto p1 = pixel_of(2.3, 1.7, opt.width_px);
  const auto c1 = png.rgb(p1[0], p1[1]);
  EXPECT_FALSE(is_white(c1));
  EXPECT_FALSE(is_grey(c1));
  EXPECT_GT(std::abs(c0[0] - c1[0]) + std::abs(c0[1] - c1[1]) + std::abs(c0[2] - c1[2]), 60);
  // The margin is white.
  const auto corner = png.rgb(png.width() - 3, 2);
  EXPECT_TRUE(is_white(corner));
  // The beam from (0.5, 0.5) to (1.5, 0.5) is a dark line.
  const auto pb = pixel_of(0.8, 0.5, opt.width_px);
  const auto cb = png.rgb(pb[0], pb[1]);
  EXPECT_LT(cb[0] + cb[1] + cb[2], 3 * 80);
  // Without beams the same pixel has the fill colour of fragment 0.
  opt.draw_beams = false;
  write_picture_png(squares(), d / "nb.png", opt);
  Png nb(d / "nb.png");
  ASSERT_TRUE(nb.ok());
  const auto cnb = nb.rgb(pb[0], pb[1]);
  EXPECT_EQ(cnb, nb.rgb(p0[0], p0[1]));
  fs::remove_all(d);
}

TEST(Picture, SmallFragmentsAreGrey) {
  const fs::path d = test_dir();
  Snapshot s = squares();
  // Right column: polygon 2 alone (fragment 12, one polygon), 5 and 8 together (fragment 13).
  s.fragment[2] = 12;
  s.fragment[5] = 13;
  s.fragment[8] = 13;
  s.fragment_size.resize(14, 1);
  s.fragment_size[1] = 0;
  s.fragment_size[12] = 1;
  s.fragment_size[13] = 2;
  PictureOptions opt;
  opt.frame_pieces = false;  // pixel_of() maps the box of all vertices
  opt.width_px = 500;
  write_picture_png(s, d / "p.png", opt);
  Png png(d / "p.png");
  ASSERT_TRUE(png.ok());
  const auto p_single = pixel_of(2.3, 0.7, opt.width_px);
  const auto c_single = png.rgb(p_single[0], p_single[1]);
  EXPECT_TRUE(is_grey(c_single));
  EXPECT_GT(c_single[0], 200);  // light grey
  EXPECT_FALSE(is_white(c_single));
  const auto p_small = pixel_of(2.3, 1.7, opt.width_px);
  const auto c_small = png.rgb(p_small[0], p_small[1]);
  EXPECT_TRUE(is_grey(c_small));
  EXPECT_GT(c_small[0], 100);  // mid grey
  EXPECT_LT(c_small[0], 200);
  fs::remove_all(d);
}

TEST(Picture, MissingFolderThrowsNamingThePath) {
  const fs::path bad = fs::temp_directory_path() / "fragsim_no_such_folder_xyz" / "sub" / "p.png";
  for (const auto& p : {bad, fs::path(bad).replace_extension(".svg")}) {
    try {
      if (p.extension() == ".png")
        write_picture_png(squares(), p);
      else
        write_picture_svg(squares(), p);
      ADD_FAILURE() << "no exception for " << p;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  }
}

TEST(Picture, EmptySnapshotStillGivesAPicture) {
  const fs::path d = test_dir();
  write_picture_png(Snapshot{}, d / "e.png");
  Png png(d / "e.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 1400);
  fs::remove_all(d);
}

TEST(Picture, FarDebrisDoesNotShrinkThePieces) {
  // The 3 x 3 squares plus one lone polygon 200 cm above them.
  Snapshot s = squares();
  const std::uint32_t b = static_cast<std::uint32_t>(s.vx.size());
  const std::array<double, 8> v{0, 200, 1, 200, 1, 201, 0, 201};
  for (int c = 0; c < 4; ++c) {
    s.vx.push_back(v[2 * c]);
    s.vy.push_back(v[2 * c + 1]);
  }
  s.vbeg.push_back(b + 4);
  s.cx.push_back(0.5);
  s.cy.push_back(200.5);
  s.ux.push_back(0.0);
  s.uy.push_back(0.0);
  s.omega.push_back(0.0);
  s.body.push_back(0);
  s.fragment.push_back(2);
  s.fragment_size.push_back(1);
  const fs::path d = test_dir();
  PictureOptions framed;
  framed.width_px = 300;
  write_picture_png(s, d / "framed.png", framed);
  PictureOptions all = framed;
  all.frame_pieces = false;
  write_picture_png(s, d / "all.png", all);
  Png pf(d / "framed.png"), pa(d / "all.png");
  ASSERT_TRUE(pf.ok());
  ASSERT_TRUE(pa.ok());
  EXPECT_LT(pf.height(), 2 * pf.width());   // the pieces fill the picture
  EXPECT_GT(pa.height(), 8 * pa.width());   // everything framed: a tall thin strip
  // The centre of the picture lies on the heaviest fragment, not on white space.
  EXPECT_FALSE(is_white(pf.rgb(pf.width() / 2 - pf.width() / 8, pf.height() / 2)));
  fs::remove_all(d);
}

/// The band and hatching colours of a rigid wall (kWall, kWallHatch in src/io/picture.cpp).
constexpr std::array<int, 3> kWallRgb{0x4F, 0x55, 0x5B};
constexpr std::array<int, 3> kWallHatchRgb{0x9A, 0xA1, 0xA8};
/// A pixel of the hatching (lines about a pixel wide are blended with the band): lighter
/// than the band, with its cool tint.
bool is_hatch(std::array<int, 3> c) { return c[0] > kWallRgb[0] + 12 && c[0] <= kWallHatchRgb[0] && c[2] > c[0]; }

/// The world point (x, y) of the centre of pixel (i, j) of a picture without a title of the
/// world box `box` (x0, y0, x1, y1) with its 4% margin, `width` px wide.
std::array<double, 2> world_of(int i, int j, const std::array<double, 4>& box, int width) {
  const double margin = 0.04 * std::max(box[2] - box[0], box[3] - box[1]);
  const double scale = width / (box[2] - box[0] + 2 * margin);
  return {box[0] - margin + (i + 0.5) / scale, box[3] + margin - (j + 0.5) / scale};
}

/// Pixels for which is(colour) holds, split by the side of the wall line they lie on (by
/// more than `slack` cm): {inside the wall, in free space}.
template <class Is>
std::array<int, 2> count_by_side(const Png& png, Is is, const std::array<double, 4>& wall,
                                 const std::array<double, 4>& box, double slack) {
  std::array<int, 2> n{0, 0};
  const double len = std::hypot(wall[2], wall[3]);
  for (int j = 0; j < png.height(); ++j)
    for (int i = 0; i < png.width(); ++i) {
      if (!is(png.rgb(i, j))) continue;
      const auto [x, y] = world_of(i, j, box, png.width());
      const double d = (wall[2] * (x - wall[0]) + wall[3] * (y - wall[1])) / len;  // > 0: free space
      if (d < -slack) ++n[0];
      if (d > slack) ++n[1];
    }
  return n;
}

TEST(Picture, AWallIsADarkHatchedBandOnItsSideAndInView) {
  // The 3 x 3 squares and a wall x > 4 (normal -x into free space), 1 cm right of them;
  // then a tilted wall below them. Every pixel of the wall colour must lie on the wall's
  // side of its line, most of the wall's part of the picture must have it, the hatching must
  // be there, the squares must still be drawn, and without the wall no pixel has the colour.
  const fs::path d = test_dir();
  PictureOptions opt;
  opt.frame_pieces = false;
  opt.width_px = 500;
  const Snapshot plain = squares();
  write_picture_png(plain, d / "plain.png", opt);
  Png none(d / "plain.png");
  ASSERT_TRUE(none.ok());
  for (const std::array<double, 4>& wall : {std::array<double, 4>{4.0, 0.0, -1.0, 0.0},
                                           std::array<double, 4>{1.0, -0.5, 0.3, 0.8}}) {  // normal not unit
    Snapshot s = plain;
    s.walls = {wall};
    write_picture_png(s, d / "wall.png", opt);
    Png png(d / "wall.png");
    ASSERT_TRUE(png.ok());
    // The box holds the squares, the wall's line and a band 5% of the view deep.
    const std::array<double, 4> box = view_with_walls({0, 0, 3, 3}, s.walls);
    EXPECT_EQ(png.width(), 500);
    if (wall[2] < 0) {
      EXPECT_DOUBLE_EQ(box[2], 4.0 + 0.05 * 4.0);  // foot (4, 1.5), then 0.2 cm into the wall
      EXPECT_GE(png.height(), static_cast<int>(500 * 3.336 / 4.536));
    } else {
      EXPECT_LT(box[1], -0.5);  // the box reaches below the tilted line
    }
    const double px_cm = 500 / (box[2] - box[0] + 0.08 * std::max(box[2] - box[0], box[3] - box[1]));
    const auto [band_in, band_out] =
        count_by_side(png, [](std::array<int, 3> c) { return c == kWallRgb; }, wall, box, 1.0 / px_cm);
    const auto [hatch_in, hatch_out] = count_by_side(png, is_hatch, wall, box, 1.0 / px_cm);
    EXPECT_EQ(band_out, 0);
    EXPECT_EQ(hatch_out, 0);
    EXPECT_GT(hatch_in, band_in / 10);  // light lines across the band
    // The wall's part of the page: at least the band 5% of the view deep (an under-count:
    // the band runs the page's length), mostly in the wall colour between the hatch lines.
    const double band_px = 0.05 * std::max(box[2] - box[0], box[3] - box[1]) * px_cm;
    EXPECT_GT(band_in, static_cast<int>(0.5 * band_px * std::min(png.width(), png.height())))
        << "wall " << wall[0] << " " << wall[1] << " " << wall[2] << " " << wall[3];
    // The squares are still drawn: the middle square in its fragment colour, as without the wall.
    auto pixel_at = [&](double x, double y) {
      const double margin = 0.04 * std::max(box[2] - box[0], box[3] - box[1]);
      return png.rgb(static_cast<int>((x - box[0] + margin) * px_cm), static_cast<int>((box[3] + margin - y) * px_cm));
    };
    const auto p0 = pixel_of(1.3, 1.7, opt.width_px);
    EXPECT_EQ(pixel_at(1.3, 1.7), none.rgb(p0[0], p0[1]));
    EXPECT_FALSE(is_white(pixel_at(1.3, 1.7)));
  }
  // Without the wall: not one pixel of its colours.
  int wall_px = 0;
  for (int j = 0; j < none.height(); ++j)
    for (int i = 0; i < none.width(); ++i) wall_px += none.rgb(i, j) == kWallRgb || is_hatch(none.rgb(i, j));
  EXPECT_EQ(wall_px, 0);
  fs::remove_all(d);
}

TEST(Picture, AWallUnderTheScaleBarLeavesItReadable) {
  // A floor just below the squares: the scale bar (lower left) lies over the wall, on a
  // white plate.
  const fs::path d = test_dir();
  Snapshot s = squares();
  s.walls = {{0.0, -0.2, 0.0, 1.0}};
  PictureOptions opt;
  opt.frame_pieces = false;
  opt.width_px = 600;
  write_picture_png(s, d / "floor.png", opt);
  Png png(d / "floor.png");
  ASSERT_TRUE(png.ok());
  // The bottom rows are wall, except under the scale bar.
  EXPECT_EQ(png.rgb(png.width() / 2, png.height() - 3), kWallRgb);
  // Along the scale bar's row, left to right: some pixels of the bar itself (#202020).
  int bar = 0, plate = 0;
  for (int j = png.height() - 40; j < png.height(); ++j)
    for (int i = 0; i < png.width() / 4; ++i) {
      const auto c = png.rgb(i, j);
      bar += c == std::array<int, 3>{0x20, 0x20, 0x20};
      plate += c[0] > 230 && c[1] > 230 && c[2] > 230;
    }
  EXPECT_GT(bar, 100);
  EXPECT_GT(plate, 500);
  fs::remove_all(d);
}

TEST(Picture, SvgDrawsTheWallUnderThePolygonsWithoutAClipPath) {
  // In the SVG the wall is a filled path in its colour drawn before the polygons, and its
  // hatching is cut to the band by fragsim (no clip path, which some viewers ignore).
  const fs::path d = test_dir();
  PictureOptions opt;
  opt.frame_pieces = false;
  opt.width_px = 700;
  Snapshot s = squares();
  write_picture_svg(s, d / "plain.svg", opt);
  s.walls = {{4.0, 0.0, -1.0, 0.0}};
  write_picture_svg(s, d / "wall.svg", opt);
  auto is_wall = [](const SvgPath& p) {
    return p.filled && std::fabs(p.rgb[0] - 100.0 * 0x4F / 255) < 0.1 && std::fabs(p.rgb[1] - 100.0 * 0x55 / 255) < 0.1 &&
           std::fabs(p.rgb[2] - 100.0 * 0x5B / 255) < 0.1;
  };
  const std::vector<SvgPath> plain = drawn_paths(slurp(d / "plain.svg")), wall = drawn_paths(slurp(d / "wall.svg"));
  EXPECT_EQ(std::count_if(plain.begin(), plain.end(), is_wall), 0);
  ASSERT_EQ(std::count_if(wall.begin(), wall.end(), is_wall), 1);
  EXPECT_TRUE(is_wall(wall.front()));  // first: under everything
  EXPECT_EQ(wall.size(), plain.size() + 4);  // the band, its hatching, its line, the scale bar's plate
  const std::string svg = slurp(d / "wall.svg");
  EXPECT_EQ(svg.find("clip-path"), std::string::npos);
  fs::remove_all(d);
}

}  // namespace
}  // namespace fragsim
