// Pictures of a state with Cairo. World coordinates (cm, y up) are mapped onto the
// page (px, y down) by one uniform scale; the world box is the bounding box of all
// vertices with a 4% margin. Colours (docs/VIEWER.md, "Colours"; the viewer and the movie
// follow the same rule): the colour slot of a polygon's fragment (colour_slots,
// src/io/frames.hpp) picks its colour: slot 0, the largest fragment of disc A, blue; slot 1,
// that of disc B, orange; later slots the other palette colours in turn. The mass rank decides
// only whether a fragment gets a palette colour (the twelve heaviest) or a mid grey;
// one-polygon fragments are light grey. The movie passes the slots of the run's history
// (PictureOptions::color_slot); a single picture (final.png) takes them from its own frame.
// Rigid walls (Snapshot::walls) are a dark slate-grey band with light hatching on their
// side of the line, under the polygons, clipped to the page below the title; the world box
// then holds a little of each wall (view_with_walls, src/io/frames.hpp).
#include "fragsim/io/picture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <cairo-svg.h>
#include <cairo.h>

#include "io/atomic_file.hpp"
#include "io/frames.hpp"

namespace fragsim {
namespace {

struct Rgb {
  double r, g, b;
};

constexpr Rgb hex(unsigned v) {
  return {static_cast<double>((v >> 16) & 0xffu) / 255.0, static_cast<double>((v >> 8) & 0xffu) / 255.0,
          static_cast<double>(v & 0xffu) / 255.0};
}

/// The twelve heaviest fragments: Tableau 10 without its grey, then three more
/// well-separated hues (D3 olive, Kelly violet and reddish brown).
constexpr std::array<Rgb, 12> kPalette{
    hex(0x4E79A7),  // blue
    hex(0xF28E2B),  // orange
    hex(0xE15759),  // red
    hex(0x59A14F),  // green
    hex(0xB07AA1),  // mauve
    hex(0xEDC948),  // yellow
    hex(0x76B7B2),  // teal
    hex(0xFF9DA7),  // pink
    hex(0x9C755F),  // brown
    hex(0xBCBD22),  // olive
    hex(0x604E97),  // violet
    hex(0x882D17),  // reddish brown
};
constexpr Rgb kSingle = hex(0xD9D9D9);   // fragments of one polygon
constexpr Rgb kOutline = hex(0x3C3C3C);  // polygon edges
constexpr Rgb kBeam = hex(0x141414);     // intact beams
constexpr Rgb kText = hex(0x202020);
constexpr Rgb kWall = hex(0x4F555B);       // rigid walls: the band (src/io/viewer/viewer.js: the same)
constexpr Rgb kWallHatch = hex(0x9AA1A8);  // its hatching
constexpr Rgb kWallEdge = hex(0x1E2226);   // the wall's line

/// Viridis at nine stops, for speeds (the viewer, src/io/viewer/viewer.js, uses the same).
constexpr std::array<Rgb, 9> kViridis{hex(0x440154), hex(0x472C7A), hex(0x3B518B), hex(0x2C718E), hex(0x21908D),
                                      hex(0x27AD81), hex(0x5CC863), hex(0xAADC32), hex(0xFDE725)};

/// u in 0 .. 1 (clamped) on the viridis scale.
Rgb viridis(double u) {
  u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0) * static_cast<double>(kViridis.size() - 1);
  const std::size_t i = std::min(kViridis.size() - 2, static_cast<std::size_t>(u));
  const double w = u - static_cast<double>(i);
  const Rgb a = kViridis[i], b = kViridis[i + 1];
  return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)};
}

Rgb speed_colour(const Snapshot& s, std::size_t k, double speed_max) {
  const double ux = k < s.ux.size() ? s.ux[k] : 0.0, uy = k < s.uy.size() ? s.uy[k] : 0.0;
  return viridis(std::hypot(ux, uy) / std::max(speed_max, 1e-300));
}

Rgb fragment_colour(const Snapshot& s, std::size_t k, const std::vector<std::int32_t>& color_slot) {
  if (k >= s.fragment.size()) {  // no fragment data: colour by body
    const std::size_t b = k < s.body.size() ? s.body[k] : 0;
    return kPalette[b % 2];
  }
  const std::int32_t id = s.fragment[k];
  if (id < 0) return kSingle;
  const auto uid = static_cast<std::uint32_t>(id);
  const bool single = uid < s.fragment_size.size() && s.fragment_size[uid] <= 1;
  if (single) return kSingle;
  // With colour slots (a movie): the slot picks the colour, the mass rank only whether it
  // is a palette colour or a grey.
  std::uint32_t key = uid;
  if (k < color_slot.size()) {
    if (color_slot[k] < 0) return kSingle;
    key = static_cast<std::uint32_t>(color_slot[k]);
  }
  // The first two colours are the discs' (slots 0 and 1); a later slot cycles through the
  // others, so that no piece that breaks off takes a disc's colour.
  if (uid < kPalette.size()) return kPalette[key < 2 ? key : 2 + (key - 2) % (kPalette.size() - 2)];
  // Small fragments: greys from 0.48 to 0.74, spread by the golden ratio so that
  // neighbouring ids differ.
  const double f = std::fmod(static_cast<double>(key) * 0.6180339887498949, 1.0);
  const double g = 0.48 + 0.26 * f;
  return {g, g, g};
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* p) const { cairo_surface_destroy(p); }
};
struct ContextDeleter {
  void operator()(cairo_t* p) const { cairo_destroy(p); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

[[noreturn]] void fail(const char* what, const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error(std::string(what) + ": cannot write '" + path.string() + "': " + why);
}

void check(cairo_status_t st, const char* what, const std::filesystem::path& path) {
  if (st == CAIRO_STATUS_WRITE_ERROR) fail(what, path, "writing failed (disk full?)");
  if (st != CAIRO_STATUS_SUCCESS) fail(what, path, cairo_status_to_string(st));
}

/// A clear message before Cairo's generic "error while writing to output stream".
void check_folder(const char* what, const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    fail(what, path, "the folder '" + dir.string() + "' does not exist");
}

/// The mapping from world (cm) to page (px) and the page size.
struct Layout {
  double x0 = 0, y1 = 0;   ///< world left and top edge, margin included
  double scale = 1;        ///< px per cm
  double top = 0;          ///< height of the title band (px)
  double bottom = 0;       ///< height of the band below the world that holds the scale bar (px)
  double margin_px = 0;    ///< the 4% margin (px)
  double width = 0, height = 0;
  double poly_px = 1;      ///< mean polygon size sqrt(mean area) (px)
  double font = 12;        ///< title font size (px)

  [[nodiscard]] double px(double x) const { return (x - x0) * scale; }
  [[nodiscard]] double py(double y) const { return top + (y1 - y) * scale; }
};

double bar_font(const Layout& L) { return std::max(10.0, 0.75 * L.font); }

Layout make_layout(const Snapshot& s, const PictureOptions& opt, const char* what,
                   const std::filesystem::path& path) {
  if (opt.width_px < 16 || opt.width_px > 32767)
    fail(what, path, "the width " + std::to_string(opt.width_px) + " px is not in 16 .. 32767");
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  // Frame the fragments of two or more polygons: single polygons flung far away would
  // otherwise shrink the collision to a speck. Debris near the pieces stays in view
  // through the extra margin below; with no such fragment, frame everything.
  auto in_frame = [&](std::size_t k, bool pieces_only) {
    if (!pieces_only) return true;
    const auto f = s.fragment[k];
    return f >= 0 && static_cast<std::size_t>(f) < s.fragment_size.size() && s.fragment_size[f] >= 2;
  };
  const bool can_frame = opt.frame_pieces && s.fragment.size() + 1 == s.vbeg.size();
  bool pieces_only = false;
  if (can_frame && !opt.fixed_box) {
    for (std::size_t k = 0; k < s.fragment.size() && !pieces_only; ++k) pieces_only = in_frame(k, true);
  }
  if (opt.fixed_box) {
    if (!(opt.box_x0 < opt.box_x1 && opt.box_y0 < opt.box_y1))
      fail(what, path, "the fixed world box is empty");
    xmin = opt.box_x0;
    xmax = opt.box_x1;
    ymin = opt.box_y0;
    ymax = opt.box_y1;
  }
  for (std::size_t k = 0; k + 1 < s.vbeg.size() && !opt.fixed_box; ++k) {
    if (can_frame && !in_frame(k, pieces_only)) continue;
    for (std::size_t v = s.vbeg[k]; v < s.vbeg[k + 1] && v < s.vx.size() && v < s.vy.size(); ++v) {
      if (!std::isfinite(s.vx[v]) || !std::isfinite(s.vy[v])) continue;
      xmin = std::min(xmin, s.vx[v]);
      xmax = std::max(xmax, s.vx[v]);
      ymin = std::min(ymin, s.vy[v]);
      ymax = std::max(ymax, s.vy[v]);
    }
  }
  if (pieces_only && xmin <= xmax) {
    const double grow = 0.08 * std::max(xmax - xmin, ymax - ymin);
    xmin -= grow;
    xmax += grow;
    ymin -= grow;
    ymax += grow;
  }
  if (!(xmin <= xmax)) {  // nothing to draw: a unit box
    xmin = ymin = -1;
    xmax = ymax = 1;
  }
  if (!opt.fixed_box && !s.walls.empty()) {  // the line and a band of each wall in view
    const std::array<double, 4> b = view_with_walls({xmin, ymin, xmax, ymax}, s.walls);
    xmin = b[0];
    ymin = b[1];
    xmax = b[2];
    ymax = b[3];
  }
  double wx = xmax - xmin, wy = ymax - ymin;
  const double extent = std::max({wx, wy, 1e-12});
  if (wx < 1e-3 * extent) {  // degenerate: keep a sensible aspect ratio
    xmin -= 0.5 * extent;
    xmax += 0.5 * extent;
  }
  if (wy < 1e-3 * extent) {
    ymin -= 0.5 * extent;
    ymax += 0.5 * extent;
  }
  wx = xmax - xmin;
  wy = ymax - ymin;
  const double margin = 0.04 * std::max(wx, wy);
  Layout L;
  L.x0 = xmin - margin;
  L.y1 = ymax + margin;
  L.width = opt.width_px;
  L.scale = L.width / (wx + 2 * margin);
  L.font = std::max(11.0, L.width / 55.0);
  L.top = opt.title.empty() ? 0.0 : std::ceil(1.9 * L.font);
  L.margin_px = margin * L.scale;
  L.bottom = std::ceil(std::max(0.0, 2.4 * bar_font(L) - L.margin_px));
  L.height = std::ceil(L.top + (wy + 2 * margin) * L.scale + L.bottom);
  if (opt.even_size && std::fmod(L.height, 2.0) != 0.0) L.height += 1.0;
  if (L.height > 32767) fail(what, path, "the picture would be taller than 32767 px; give a smaller width");

  // Mean polygon size from the shoelace areas.
  double area = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + 1 < s.vbeg.size(); ++k) {
    const std::uint32_t b = s.vbeg[k], e = s.vbeg[k + 1];
    if (e > s.vx.size() || e > s.vy.size() || e < b + 3) continue;
    double a2 = 0;
    for (std::uint32_t v = b; v < e; ++v) {
      const std::uint32_t w = v + 1 < e ? v + 1 : b;
      a2 += s.vx[v] * s.vy[w] - s.vx[w] * s.vy[v];
    }
    area += std::fabs(0.5 * a2);
    ++n;
  }
  L.poly_px = n > 0 ? std::sqrt(area / static_cast<double>(n)) * L.scale : 0.02 * L.width;
  return L;
}

void set(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

/// A round length near a fifth of the world width: 1, 2 or 5 times a power of ten.
double nice_length(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= target) return m * p;
  return p;
}

std::string length_label(double cm) {
  char buf[64];
  if (cm >= 100.0)
    std::snprintf(buf, sizeof buf, "%g m", cm / 100.0);
  else if (cm >= 1.0)
    std::snprintf(buf, sizeof buf, "%g cm", cm);
  else if (cm >= 0.1)
    std::snprintf(buf, sizeof buf, "%g mm", cm * 10.0);
  else
    std::snprintf(buf, sizeof buf, "%g um", cm * 1e4);
  return buf;
}

/// A half-plane on the page: a x + b y + c >= 0.
struct HalfPlane {
  double a, b, c;
};

/// The part s0 .. s1 of the line q + s d inside every half-plane; false when none is.
bool clip_line(const std::array<double, 2>& q, const std::array<double, 2>& d, const std::vector<HalfPlane>& in,
               double& s0, double& s1) {
  for (const HalfPlane& h : in) {
    const double v = h.a * q[0] + h.b * q[1] + h.c, dv = h.a * d[0] + h.b * d[1];  // v + s dv >= 0
    if (dv == 0.0) {
      if (v < 0.0) return false;
    } else if (dv > 0.0) {
      s0 = std::max(s0, -v / dv);
    } else {
      s1 = std::min(s1, -v / dv);
    }
  }
  return s0 < s1;
}

/// The walls: each the part of the page below the title band on the wall's side of its line,
/// filled dark, hatched at 45 degrees to the line, with the line drawn on its edge. Every
/// shape is clipped here, not by a Cairo clip (an SVG viewer may ignore clip paths).
void draw_walls(cairo_t* cr, const Snapshot& s, const Layout& L) {
  using Pt = std::array<double, 2>;
  const std::vector<Pt> page{{0.0, L.top}, {L.width, L.top}, {L.width, L.height}, {0.0, L.height}};
  const std::vector<HalfPlane> page_in{{1, 0, 0}, {-1, 0, L.width}, {0, 1, -L.top}, {0, -1, L.height}};
  const double diag = std::hypot(L.width, L.height - L.top);
  const Pt centre{0.5 * L.width, 0.5 * (L.top + L.height)};
  const double gap = std::max(6.0, L.width / 110.0);  // between hatch lines (px)
  for (const auto& w : s.walls) {
    const double len = std::hypot(w[2], w[3]);
    if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !std::isfinite(len) || !(len > 0.0)) continue;
    // On the page (y down, one scale): the line's point p, its unit normal n into free space
    // and its direction t; inside the wall n . (q - p) < 0.
    const Pt p{L.px(w[0]), L.py(w[1])}, n{w[2] / len, -w[3] / len}, t{-n[1], n[0]};
    const HalfPlane wall_in{-n[0], -n[1], n[0] * p[0] + n[1] * p[1]};
    auto depth = [&](const Pt& q) { return wall_in.a * q[0] + wall_in.b * q[1] + wall_in.c; };  // > 0 inside
    const double dc = depth(centre);
    if (!std::isfinite(dc) || dc < -diag) continue;  // the wall lies wholly off the page
    // The page clipped to the wall's half-plane (Sutherland-Hodgman, one plane).
    std::vector<Pt> band;
    for (std::size_t i = 0; i < page.size(); ++i) {
      const Pt& a = page[i];
      const Pt& b = page[(i + 1) % page.size()];
      const double da = depth(a), db = depth(b);
      if (da >= 0) band.push_back(a);
      if ((da >= 0) != (db >= 0)) {
        const double u = da / (da - db);
        band.push_back({a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])});
      }
    }
    if (band.size() < 3) continue;
    cairo_new_path(cr);
    cairo_move_to(cr, band[0][0], band[0][1]);
    for (std::size_t i = 1; i < band.size(); ++i) cairo_line_to(cr, band[i][0], band[i][1]);
    cairo_close_path(cr);
    set(cr, kWall);
    cairo_fill(cr);
    // Hatching: lines along h = (t - n) / sqrt 2, gap apart across m = (t + n) / sqrt 2,
    // counted from the wall's point, each cut to the band.
    constexpr double r = 0.5 * std::numbers::sqrt2;
    const Pt h{(t[0] - n[0]) * r, (t[1] - n[1]) * r}, m{(t[0] + n[0]) * r, (t[1] + n[1]) * r};
    double m0 = INFINITY, m1 = -INFINITY;
    for (const Pt& q : band) {
      const double qm = m[0] * (q[0] - p[0]) + m[1] * (q[1] - p[1]);
      m0 = std::min(m0, qm);
      m1 = std::max(m1, qm);
    }
    std::vector<HalfPlane> band_in = page_in;
    band_in.push_back(wall_in);
    cairo_new_path(cr);
    for (double k = std::ceil(m0 / gap); k * gap <= m1; k += 1.0) {
      const Pt q{p[0] + k * gap * m[0], p[1] + k * gap * m[1]};
      double s0 = -INFINITY, s1 = INFINITY;
      if (!clip_line(q, h, band_in, s0, s1)) continue;
      cairo_move_to(cr, q[0] + s0 * h[0], q[1] + s0 * h[1]);
      cairo_line_to(cr, q[0] + s1 * h[0], q[1] + s1 * h[1]);
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_width(cr, std::max(1.0, 0.12 * gap));
    set(cr, kWallHatch);
    cairo_stroke(cr);
    // The line, where it crosses the page.
    double s0 = -INFINITY, s1 = INFINITY;
    if (clip_line(p, t, page_in, s0, s1)) {
      cairo_new_path(cr);
      cairo_move_to(cr, p[0] + s0 * t[0], p[1] + s0 * t[1]);
      cairo_line_to(cr, p[0] + s1 * t[0], p[1] + s1 * t[1]);
      cairo_set_line_width(cr, std::clamp(0.0022 * L.width, 1.5, 4.0));
      set(cr, kWallEdge);
      cairo_stroke(cr);
    }
  }
}

/// A white plate behind the scale bar or the colour bar, where a wall may lie under it.
void plate(cairo_t* cr, double x, double y, double w, double h) {
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, w, h);
  set(cr, {1, 1, 1}, 0.88);
  cairo_fill(cr);
}

void draw(cairo_t* cr, const Snapshot& s, const Layout& L, const PictureOptions& opt) {
  set(cr, {1, 1, 1});
  cairo_paint(cr);
  draw_walls(cr, s, L);

  const std::size_t npoly = s.vbeg.empty() ? 0 : s.vbeg.size() - 1;
  auto polygon_path = [&](std::size_t k) -> bool {
    const std::uint32_t b = s.vbeg[k], e = s.vbeg[k + 1];
    if (e > s.vx.size() || e > s.vy.size() || e < b + 3) return false;
    cairo_new_path(cr);
    cairo_move_to(cr, L.px(s.vx[b]), L.py(s.vy[b]));
    for (std::uint32_t v = b + 1; v < e; ++v) cairo_line_to(cr, L.px(s.vx[v]), L.py(s.vy[v]));
    cairo_close_path(cr);
    return true;
  };

  // A single picture takes its colour slots from its own frame: the largest fragment of each
  // disc gets the disc's colour, whichever is the heavier.
  std::vector<std::int32_t> lone_slots;
  if (!opt.color_by_speed && opt.color_slot.empty() && !s.fragment.empty()) {
    Frames one;
    one.body = s.body;
    one.body.resize(s.fragment.size(), 0);
    one.frames.emplace_back().fragment = s.fragment;
    lone_slots = colour_slots(one).front();
  }
  const std::vector<std::int32_t>& slots = opt.color_slot.empty() ? lone_slots : opt.color_slot;
  // Fills first, then all outlines on top, so shared edges look the same everywhere.
  for (std::size_t k = 0; k < npoly; ++k) {
    if (!polygon_path(k)) continue;
    set(cr, opt.color_by_speed ? speed_colour(s, k, opt.speed_max) : fragment_colour(s, k, slots));
    cairo_fill(cr);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_width(cr, std::clamp(0.035 * L.poly_px, 0.25, 2.0));
  set(cr, kOutline);
  for (std::size_t k = 0; k < npoly; ++k)
    if (polygon_path(k)) cairo_stroke(cr);

  if (opt.draw_beams && !s.beams.empty()) {
    cairo_new_path(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, std::max(0.08 * L.poly_px, 0.3));
    set(cr, kBeam, 0.9);
    for (const auto& [i, j] : s.beams) {
      if (i >= s.cx.size() || j >= s.cx.size() || i >= s.cy.size() || j >= s.cy.size()) continue;
      cairo_move_to(cr, L.px(s.cx[i]), L.py(s.cy[i]));
      cairo_line_to(cr, L.px(s.cx[j]), L.py(s.cy[j]));
    }
    cairo_stroke(cr);
  }

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_text_extents_t te;

  if (!opt.title.empty()) {
    cairo_set_font_size(cr, L.font);
    cairo_text_extents(cr, opt.title.c_str(), &te);
    set(cr, kText);
    cairo_move_to(cr, 0.5 * (L.width - te.width) - te.x_bearing, 0.5 * L.top - (te.y_bearing + 0.5 * te.height));
    cairo_show_text(cr, opt.title.c_str());
  }

  // Scale bar in the lower-left corner, below the world box (it never hides a
  // polygon): a bar of a round length with its label to the right.
  const double world_w = L.width / L.scale;
  const double len = nice_length(0.2 * world_w);
  const double bar = len * L.scale;
  const double fs = bar_font(L);
  const std::string label = length_label(len);
  cairo_set_font_size(cr, fs);
  cairo_text_extents(cr, label.c_str(), &te);
  const double thick = std::max(2.0, 0.25 * fs);
  const double x = L.margin_px;
  const double ymid = L.height - 1.2 * fs;
  if (!s.walls.empty()) plate(cr, x - 0.4 * fs, ymid - 0.9 * fs, bar + 1.3 * fs + te.x_advance, 1.8 * fs);
  set(cr, kText);
  cairo_new_path(cr);
  cairo_rectangle(cr, x, ymid - 0.5 * thick, bar, thick);
  cairo_fill(cr);
  cairo_move_to(cr, x + bar + 0.5 * fs - te.x_bearing, ymid - (te.y_bearing + 0.5 * te.height));
  cairo_show_text(cr, label.c_str());

  // By speed: a colour bar in the lower-right corner, 0 on its left, speed_max on its right.
  if (opt.color_by_speed) {
    char top[64];
    std::snprintf(top, sizeof top, "%.3g cm/s", opt.speed_max);
    cairo_text_extents(cr, top, &te);
    const double bw = 0.22 * L.width, bh = std::max(4.0, 0.6 * fs);
    const double bx = L.width - L.margin_px - te.x_advance - 0.5 * fs - bw;
    if (!s.walls.empty()) {
      cairo_text_extents_t zero;
      cairo_text_extents(cr, "0", &zero);
      const double left = bx - 0.4 * fs - zero.x_advance - 0.4 * fs;
      plate(cr, left, ymid - 0.9 * fs, L.width - L.margin_px + 0.4 * fs - left, 1.8 * fs);
    }
    cairo_pattern_t* grad = cairo_pattern_create_linear(bx, 0, bx + bw, 0);
    for (std::size_t i = 0; i < kViridis.size(); ++i)
      cairo_pattern_add_color_stop_rgb(grad, static_cast<double>(i) / static_cast<double>(kViridis.size() - 1),
                                       kViridis[i].r, kViridis[i].g, kViridis[i].b);
    cairo_new_path(cr);
    cairo_rectangle(cr, bx, ymid - 0.5 * bh, bw, bh);
    cairo_set_source(cr, grad);
    cairo_fill(cr);
    cairo_pattern_destroy(grad);
    set(cr, kText);
    cairo_move_to(cr, bx + bw + 0.5 * fs - te.x_bearing, ymid - (te.y_bearing + 0.5 * te.height));
    cairo_show_text(cr, top);
    cairo_text_extents(cr, "0", &te);
    cairo_move_to(cr, bx - 0.4 * fs - te.x_advance, ymid - (te.y_bearing + 0.5 * te.height));
    cairo_show_text(cr, "0");
  }
}

}  // namespace

void write_picture_svg(const Snapshot& s, const std::filesystem::path& path, const PictureOptions& opt) {
  const char* what = "write_picture_svg";
  check_folder(what, path);
  const Layout L = make_layout(s, opt, what, path);
  AtomicFile file(path);  // Cairo writes the temporary; it is renamed once complete
  file.release_stream();
  {
    Surface surf(cairo_svg_surface_create(file.temp_path().c_str(), L.width, L.height));
    check(cairo_surface_status(surf.get()), what, path);
    cairo_svg_surface_set_document_unit(surf.get(), CAIRO_SVG_UNIT_PX);
    {
      Context cr(cairo_create(surf.get()));
      check(cairo_status(cr.get()), what, path);
      draw(cr.get(), s, L, opt);
      check(cairo_status(cr.get()), what, path);
    }
    cairo_surface_finish(surf.get());  // the SVG is written here
    check(cairo_surface_status(surf.get()), what, path);
  }
  file.commit();
}

PictureImage render_picture(const Snapshot& s, const PictureOptions& opt) {
  const char* what = "render_picture";
  const std::filesystem::path none("(memory)");
  const Layout L = make_layout(s, opt, what, none);
  PictureImage img;
  img.width = static_cast<int>(L.width);
  img.height = static_cast<int>(L.height);
  img.stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, img.width);
  img.pixels.assign(static_cast<std::size_t>(img.stride) * static_cast<std::size_t>(img.height), 0);
  Surface surf(cairo_image_surface_create_for_data(img.pixels.data(), CAIRO_FORMAT_RGB24, img.width, img.height,
                                                   img.stride));
  check(cairo_surface_status(surf.get()), what, none);
  {
    Context cr(cairo_create(surf.get()));
    check(cairo_status(cr.get()), what, none);
    draw(cr.get(), s, L, opt);
    check(cairo_status(cr.get()), what, none);
  }
  cairo_surface_flush(surf.get());
  return img;
}

void write_picture_png(const Snapshot& s, const std::filesystem::path& path, const PictureOptions& opt) {
  const char* what = "write_picture_png";
  check_folder(what, path);
  const Layout L = make_layout(s, opt, what, path);
  Surface surf(cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(L.width), static_cast<int>(L.height)));
  check(cairo_surface_status(surf.get()), what, path);
  {
    Context cr(cairo_create(surf.get()));
    check(cairo_status(cr.get()), what, path);
    draw(cr.get(), s, L, opt);
    check(cairo_status(cr.get()), what, path);
  }
  cairo_surface_flush(surf.get());
  AtomicFile file(path);  // Cairo writes the temporary; it is renamed once complete
  file.release_stream();
  check(cairo_surface_write_to_png(surf.get(), file.temp_path().c_str()), what, path);
  file.commit();
}

}  // namespace fragsim
