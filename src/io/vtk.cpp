// VTK XML PolyData (.vtp, ASCII) and ParaView collections (.pvd). Every polygon
// is one cell with its own points (the polygons are rigid and separate, so no
// points are shared). Floating-point numbers are written as the shortest text
// that reads back to the same double (std::to_chars), i.e. at full precision. Each polygon
// .vtp also holds the rigid walls as the field array "walls" (x, y, nx, ny per wall: a point
// of the line and the unit normal into free space), absent without walls; write_walls_vtp
// draws them as lines, and write_beams_vtp the intact beams.
#include "fragsim/io/vtk.hpp"

#include <array>
#include <charconv>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/number_text.hpp"
#include "io/markup.hpp"

namespace fragsim {
namespace {

[[noreturn]] void fail(const char* what, const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error(std::string(what) + ": cannot write '" + path.string() + "': " + why);
}

void check_folder(const char* what, const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    fail(what, path, "the folder '" + dir.string() + "' does not exist");
}

void put(std::string& out, double v) { put_number(out, v); }

template <class Int>
void put_int(std::string& out, Int v) {
  put_integer(out, v);
}

/// Writes `text` to `path`, checking the open, the write and the close.
void write_file(const char* what, const std::filesystem::path& path, const std::string& text) {
  check_folder(what, path);
  try {
    write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    fail(what, path, e.what());
  }
}

/// Items per line in the ASCII arrays.
constexpr std::size_t kPerLine = 8;

void newline_every(std::string& out, std::size_t k, std::size_t n) {
  if (k + 1 == n)
    out += '\n';
  else
    out += (k + 1) % kPerLine == 0 ? "\n" : " ";
}

/// One DataArray of `count` scalars, kPerLine to a line; put_value(out, k) writes element k.
template <class PutValue>
void scalar_array(std::string& o, const char* type, const char* name, std::size_t count, PutValue put_value) {
  o += "        <DataArray type=\"";
  o += type;
  o += "\" Name=\"";
  o += name;
  o += "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < count; ++k) {
    put_value(o, k);
    newline_every(o, k, count);
  }
  o += "        </DataArray>\n";
}

/// One DataArray of plane vectors (x[k], y[k]) as VTK's 3-component tuples, z = 0, one to a line.
void vector_array(std::string& o, const char* name, const std::vector<double>& x, const std::vector<double>& y) {
  o += "        <DataArray type=\"Float64\" Name=\"";
  o += name;
  o += "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < x.size(); ++k) {
    put(o, x[k]);
    o += ' ';
    put(o, y[k]);
    o += " 0\n";
  }
  o += "        </DataArray>\n";
}

/// Polygons of a snapshot, by its vertex index (vbeg has one entry more).
std::size_t cells(const Snapshot& s) { return s.vbeg.empty() ? 0 : s.vbeg.size() - 1; }

/// Refuses a snapshot whose arrays do not describe n polygons over np vertices.
void check_snapshot(const Snapshot& s, const std::filesystem::path& path) {
  const std::size_t n = cells(s), np = s.vx.size();
  auto require = [&](bool ok, const std::string& why) {
    if (!ok) fail("write_vtp", path, "inconsistent snapshot: " + why);
  };
  require(s.vy.size() == np, "vx and vy differ in size");
  require(n == 0 || (s.vbeg.front() == 0 && s.vbeg.back() == np), "vbeg does not span the vertex arrays");
  for (std::size_t k = 0; k < n; ++k) require(s.vbeg[k] <= s.vbeg[k + 1], "vbeg is not increasing");
  require(s.fragment.size() == n && s.body.size() == n && s.ux.size() == n && s.uy.size() == n &&
              s.omega.size() == n,
          "fragment, body, ux, uy and omega must have one entry per polygon (" + std::to_string(n) + ")");
}

}  // namespace

void write_vtp(const Snapshot& s, const std::filesystem::path& path) {
  check_snapshot(s, path);
  const std::size_t n = cells(s), np = s.vx.size();
  std::string o;
  o.reserve(np * 48 + n * 64 + 1024);
  o += "<?xml version=\"1.0\"?>\n";
  o += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  o += "  <PolyData>\n";
  o += "    <FieldData>\n";
  o += "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">\n";
  put(o, s.time);
  o += "\n      </DataArray>\n";
  if (!s.walls.empty()) {  // the rigid walls, one tuple (x, y, nx, ny) each: a point of the line and the normal
    o += "      <DataArray type=\"Float64\" Name=\"walls\" NumberOfComponents=\"4\" NumberOfTuples=\"" +
         std::to_string(s.walls.size()) + "\" format=\"ascii\">\n";
    for (const auto& w : s.walls) {
      for (std::size_t c = 0; c < w.size(); ++c) {
        if (c > 0) o += ' ';
        put(o, w[c]);
      }
      o += '\n';
    }
    o += "      </DataArray>\n";
  }
  o += "    </FieldData>\n";
  o += "    <Piece NumberOfPoints=\"" + std::to_string(np) +
       "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(n) +
       "\">\n";
  o += "      <Points>\n";
  vector_array(o, "Points", s.vx, s.vy);
  o += "      </Points>\n";
  o += "      <Polys>\n";
  scalar_array(o, "Int64", "connectivity", np, [](std::string& t, std::size_t v) { put_int(t, v); });
  scalar_array(o, "Int64", "offsets", n, [&](std::string& t, std::size_t k) { put_int(t, s.vbeg[k + 1]); });
  o += "      </Polys>\n";
  o += "      <CellData Scalars=\"fragment\" Vectors=\"velocity\">\n";
  scalar_array(o, "Int32", "fragment", n, [&](std::string& t, std::size_t k) { put_int(t, s.fragment[k]); });
  scalar_array(o, "UInt8", "body", n,
               [&](std::string& t, std::size_t k) { put_int(t, static_cast<unsigned>(s.body[k])); });
  vector_array(o, "velocity", s.ux, s.uy);
  scalar_array(o, "Float64", "omega", n, [&](std::string& t, std::size_t k) { put(t, s.omega[k]); });
  o += "      </CellData>\n";
  o += "    </Piece>\n";
  o += "  </PolyData>\n";
  o += "</VTKFile>\n";
  write_file("write_vtp", path, o);
}

namespace {

/// A PolyData file of `np` points and line cells (pairs of point indices), with the arrays
/// that `point_data` and `cell_data` append.
template <class PointData, class CellData>
void write_lines(const char* what, const std::filesystem::path& path, double time, const std::vector<double>& px,
                 const std::vector<double>& py, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& lines,
                 PointData point_data, CellData cell_data) {
  const std::size_t np = px.size(), nl = lines.size();
  std::string o;
  o.reserve(np * 48 + nl * 120 + 1024);
  o += "<?xml version=\"1.0\"?>\n";
  o += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  o += "  <PolyData>\n";
  o += "    <FieldData>\n";
  o += "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">\n";
  put(o, time);
  o += "\n      </DataArray>\n";
  o += "    </FieldData>\n";
  o += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfVerts=\"0\" NumberOfLines=\"" +
       std::to_string(nl) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  o += "      <Points>\n";
  vector_array(o, "Points", px, py);
  o += "      </Points>\n";
  o += "      <Lines>\n";
  scalar_array(o, "Int64", "connectivity", 2 * nl, [&](std::string& t, std::size_t v) {
    put_int(t, v % 2 == 0 ? lines[v / 2].first : lines[v / 2].second);
  });
  scalar_array(o, "Int64", "offsets", nl, [](std::string& t, std::size_t k) { put_int(t, 2 * (k + 1)); });
  o += "      </Lines>\n";
  o += "      <PointData>\n";
  point_data(o);
  o += "      </PointData>\n";
  o += "      <CellData>\n";
  cell_data(o);
  o += "      </CellData>\n";
  o += "    </Piece>\n";
  o += "  </PolyData>\n";
  o += "</VTKFile>\n";
  write_file(what, path, o);
}

}  // namespace

void write_beams_vtp(const Snapshot& s, const std::filesystem::path& path) {
  check_snapshot(s, path);
  const std::size_t n = cells(s), nb = s.beams.size();
  auto require = [&](bool ok, const std::string& why) {
    if (!ok) fail("write_beams_vtp", path, "inconsistent snapshot: " + why);
  };
  require(s.beam_strain.size() == nb && s.beam_rotation.size() == nb && s.beam_stretch_term.size() == nb &&
              s.beam_bend_term.size() == nb && s.beam_load.size() == nb,
          "the beam arrays must have one entry per beam (" + std::to_string(nb) + ")");
  for (const auto& [i, j] : s.beams) require(i < n && j < n, "a beam names a polygon that does not exist");
  write_lines(
      "write_beams_vtp", path, s.time, s.cx, s.cy, s.beams,
      [&](std::string& o) {
        scalar_array(o, "Int32", "fragment", n, [&](std::string& t, std::size_t k) { put_int(t, s.fragment[k]); });
        scalar_array(o, "UInt8", "body", n,
                     [&](std::string& t, std::size_t k) { put_int(t, static_cast<unsigned>(s.body[k])); });
      },
      [&](std::string& o) {
        const std::pair<const char*, const std::vector<double>*> arrays[] = {
            {"strain", &s.beam_strain},
            {"rotation", &s.beam_rotation},
            {"stretch_term", &s.beam_stretch_term},
            {"bend_term", &s.beam_bend_term},
            {"load", &s.beam_load}};
        // A plain variable for the lambda: Clang 14 (the fuzz build's) cannot capture a structured binding.
        for (const auto& array : arrays) {
          const std::vector<double>& v = *array.second;
          scalar_array(o, "Float64", array.first, nb, [&](std::string& t, std::size_t b) { put(t, v[b]); });
        }
      });
}

void write_walls_vtp(const Snapshot& s, double cx, double cy, double extent, const std::filesystem::path& path) {
  // Each wall's line {p : n . (p - q) = 0} through the square of side `extent` about (cx, cy):
  // from the foot of the centre on the line, half the square's diagonal either way.
  std::vector<double> px, py, nx, ny;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> lines;
  const double half = extent * std::numbers::sqrt2 / 2.0;
  for (const auto& w : s.walls) {
    const double qx = w[0], qy = w[1], ux = w[2], uy = w[3];
    const double d = ux * (cx - qx) + uy * (cy - qy);
    const double fx = cx - d * ux, fy = cy - d * uy;  // the foot
    const double tx = -uy, ty = ux;                    // along the line
    const auto k = static_cast<std::uint32_t>(px.size());
    px.push_back(fx - half * tx);
    py.push_back(fy - half * ty);
    px.push_back(fx + half * tx);
    py.push_back(fy + half * ty);
    lines.emplace_back(k, k + 1);
    nx.push_back(ux);
    ny.push_back(uy);
  }
  write_lines(
      "write_walls_vtp", path, s.time, px, py, lines, [](std::string&) {},
      [&](std::string& o) { vector_array(o, "normal", nx, ny); });
}

void write_pvd(const std::vector<std::pair<double, std::string>>& entries, const std::filesystem::path& path) {
  std::vector<PvdEntry> parts;
  parts.reserve(entries.size());
  for (const auto& [t, file] : entries) parts.push_back({t, 0, file});
  write_pvd(parts, path);
}

void write_pvd(const std::vector<PvdEntry>& entries, const std::filesystem::path& path) {
  std::string o;
  o += "<?xml version=\"1.0\"?>\n";
  o += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  o += "  <Collection>\n";
  for (const PvdEntry& e : entries) {
    o += "    <DataSet timestep=\"";
    put(o, e.time);
    o += "\" group=\"\" part=\"" + std::to_string(e.part) + "\" file=\"" + escape_markup(e.file) + "\"/>\n";
  }
  o += "  </Collection>\n";
  o += "</VTKFile>\n";
  write_file("write_pvd", path, o);
}

}  // namespace fragsim
