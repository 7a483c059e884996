// Extended XYZ and LAMMPS dump local frames of a snapshot (include/fragsim/io/particles.hpp).
// Numbers are the shortest text that reads back to the same double (std::to_chars); every
// file is written whole or not at all (write_file_atomically).
#include "fragsim/io/particles.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>
#include <stdexcept>
#include <string>

#include "io/atomic_file.hpp"
#include "io/number_text.hpp"

namespace fragsim {
namespace {

void put(std::string& out, double v) { put_number(out, v); }

template <class Int>
void put_int(std::string& out, Int v) {
  put_integer(out, v);
}

[[noreturn]] void fail(const char* what, const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error(std::string(what) + ": cannot write '" + path.string() + "': " + why);
}

/// The box of the vertices, widened by one equivalent radius (never empty).
struct Box {
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
};

Box bounding_box(const Snapshot& s) {
  if (s.vx.empty()) return {};
  Box b{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::size_t v = 0; v < s.vx.size(); ++v) {
    b.x0 = std::min(b.x0, s.vx[v]);
    b.x1 = std::max(b.x1, s.vx[v]);
    b.y0 = std::min(b.y0, s.vy[v]);
    b.y1 = std::max(b.y1, s.vy[v]);
  }
  const double pad = s.radius.empty() ? 1.0 : *std::max_element(s.radius.begin(), s.radius.end());
  return {b.x0 - pad, b.x1 + pad, b.y0 - pad, b.y1 + pad};
}

void check(const char* what, const Snapshot& s, const std::filesystem::path& path) {
  const std::size_t n = s.size();
  if (s.cy.size() != n || s.ux.size() != n || s.uy.size() != n || s.omega.size() != n || s.phi.size() != n ||
      s.mass.size() != n || s.radius.size() != n || s.body.size() != n || s.fragment.size() != n)
    fail(what, path, "inconsistent snapshot: every polygon array must have " + std::to_string(n) + " entries");
  const std::size_t nb = s.beams.size();
  if (s.beam_strain.size() != nb || s.beam_rotation.size() != nb || s.beam_stretch_term.size() != nb ||
      s.beam_bend_term.size() != nb || s.beam_load.size() != nb)
    fail(what, path, "inconsistent snapshot: every beam array must have " + std::to_string(nb) + " entries");
  for (const auto& [i, j] : s.beams)
    if (i >= n || j >= n) fail(what, path, "inconsistent snapshot: a beam names a polygon that does not exist");
}

void write(const char* what, const std::filesystem::path& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    fail(what, path, e.what());
  }
}

}  // namespace

void write_extxyz(const Snapshot& s, std::uint64_t step, const std::filesystem::path& path) {
  check("write_extxyz", s, path);
  const std::size_t n = s.size();
  const Box b = bounding_box(s);
  std::string o;
  o.reserve(n * 200 + 512);
  put_int(o, n);
  o += "\nLattice=\"";
  put(o, b.x1 - b.x0);
  o += " 0 0 0 ";
  put(o, b.y1 - b.y0);
  o += " 0 0 0 1\" Origin=\"";
  put(o, b.x0);
  o += ' ';
  put(o, b.y0);
  o += " -0.5\" pbc=\"F F F\" "
       "Properties=id:I:1:body:I:1:fragment:I:1:pos:R:3:velo:R:3:omega:R:1:phi:R:1:mass:R:1:radius:R:1 Time=";
  put(o, s.time);
  o += " step=";
  put_int(o, step);
  o += " units=\"cm g s\"\n";
  for (std::size_t k = 0; k < n; ++k) {
    put_int(o, k + 1);
    o += ' ';
    put_int(o, static_cast<unsigned>(s.body[k]));
    o += ' ';
    put_int(o, s.fragment[k]);
    for (const double v : {s.cx[k], s.cy[k]}) {
      o += ' ';
      put(o, v);
    }
    o += " 0";
    for (const double v : {s.ux[k], s.uy[k]}) {
      o += ' ';
      put(o, v);
    }
    o += " 0";
    for (const double v : {s.omega[k], s.phi[k], s.mass[k], s.radius[k]}) {
      o += ' ';
      put(o, v);
    }
    o += '\n';
  }
  write("write_extxyz", path, o);
}

void write_bonds_dump(const Snapshot& s, std::uint64_t step, const std::filesystem::path& path) {
  check("write_bonds_dump", s, path);
  const std::size_t nb = s.beams.size();
  const Box b = bounding_box(s);
  std::string o;
  o.reserve(nb * 140 + 512);
  o += "ITEM: TIMESTEP\n";
  put_int(o, step);
  o += "\nITEM: NUMBER OF ENTRIES\n";
  put_int(o, nb);
  o += "\nITEM: BOX BOUNDS ff ff ff\n";
  for (const auto& [lo, hi] : {std::pair{b.x0, b.x1}, std::pair{b.y0, b.y1}, std::pair{-0.5, 0.5}}) {
    put(o, lo);
    o += ' ';
    put(o, hi);
    o += '\n';
  }
  o += "ITEM: ENTRIES index batom1 batom2 strain rotation stretch_term bend_term load\n";
  for (std::size_t q = 0; q < nb; ++q) {
    put_int(o, q + 1);
    o += ' ';
    put_int(o, s.beams[q].first + 1);
    o += ' ';
    put_int(o, s.beams[q].second + 1);
    for (const double v : {s.beam_strain[q], s.beam_rotation[q], s.beam_stretch_term[q], s.beam_bend_term[q],
                           s.beam_load[q]}) {
      o += ' ';
      put(o, v);
    }
    o += '\n';
  }
  write("write_bonds_dump", path, o);
}

}  // namespace fragsim
