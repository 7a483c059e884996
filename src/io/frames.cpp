// The frames file: recorder, codec, reader (layout in src/io/frames.hpp).
#include "io/frames.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "base/blob.hpp"
#include "io/atomic_file.hpp"

namespace fragsim {
namespace {

constexpr std::uint64_t beam_key(std::uint32_t i, std::uint32_t j) {
  if (i > j) std::swap(i, j);
  return (static_cast<std::uint64_t>(i) << 32) | j;
}

// ---- little-endian writing ----
void put_u32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}
void put_f32(std::string& out, float v) { put_u32(out, std::bit_cast<std::uint32_t>(v)); }
void put_f64(std::string& out, double v) { put_u64(out, std::bit_cast<std::uint64_t>(v)); }
void pad8(std::string& out) {
  while (out.size() % 8 != 0) out.push_back('\0');
}

// ---- bounds-checked little-endian reading ----
class Reader {
 public:
  Reader(std::string_view b, const std::string& what) : b_(b), what_(what) {}
  void need(std::size_t n, const char* field) const {
    if (n > b_.size() - pos_) fail(std::string("it ends inside ") + field + " (truncated file?)");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(what_ + ": not a readable frames file: " + why +
                             ". Write it again with `fragsim run ... --set run.snapshots=N`.");
  }
  std::uint32_t u32(const char* field) {
    need(4, field);
    std::uint32_t v = 0;
    for (int b = 0; b < 4; ++b) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(b_[pos_ + b])) << (8 * b);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64(const char* field) {
    need(8, field);
    std::uint64_t v = 0;
    for (int b = 0; b < 8; ++b) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[pos_ + b])) << (8 * b);
    pos_ += 8;
    return v;
  }
  float f32(const char* field) { return std::bit_cast<float>(u32(field)); }
  double f64(const char* field) { return std::bit_cast<double>(u64(field)); }
  std::string_view bytes(std::size_t n, const char* field) {
    need(n, field);
    std::string_view v = b_.substr(pos_, n);
    pos_ += n;
    return v;
  }
  void align8() { pos_ = std::min(b_.size(), (pos_ + 7) / 8 * 8); }
  [[nodiscard]] std::size_t left() const { return b_.size() - pos_; }

 private:
  std::string_view b_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace

void FramesRecorder::add(const Snapshot& s) {
  const std::size_t n = s.size();
  if (s.vbeg.size() != n + 1 || s.cy.size() != n || s.vbeg.back() > s.vx.size() || s.vx.size() != s.vy.size())
    throw std::invalid_argument("FramesRecorder::add: an inconsistent snapshot (vertex offsets do not match the polygons)");
  Frames& F = frames_;
  if (F.frames.empty()) {  // the first snapshot fixes the reference shapes
    F.body.assign(n, 0);
    for (std::size_t k = 0; k < n && k < s.body.size(); ++k) F.body[k] = s.body[k];
    F.vbeg = s.vbeg;
    F.walls = s.walls;  // walls do not move
    ref_x_.resize(s.vbeg.back());
    ref_y_.resize(s.vbeg.back());
    F.ref_x.resize(s.vbeg.back());
    F.ref_y.resize(s.vbeg.back());
    for (std::size_t k = 0; k < n; ++k) {
      for (std::uint32_t v = s.vbeg[k]; v < s.vbeg[k + 1]; ++v) {
        ref_x_[v] = s.vx[v] - s.cx[k];
        ref_y_[v] = s.vy[v] - s.cy[k];
        F.ref_x[v] = static_cast<float>(ref_x_[v]);
        F.ref_y[v] = static_cast<float>(ref_y_[v]);
      }
    }
  } else if (n != F.polygons() || s.vbeg != F.vbeg) {
    throw std::invalid_argument("FramesRecorder::add: the snapshot at t = " + std::to_string(s.time) + " s has " +
                                std::to_string(n) + " polygons, the first had " + std::to_string(F.polygons()));
  }
  Frame fr;
  fr.time = s.time;
  fr.x.resize(n);
  fr.y.resize(n);
  fr.phi.resize(n);
  fr.speed.resize(n);
  fr.fragment.assign(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    fr.x[k] = static_cast<float>(s.cx[k]);
    fr.y[k] = static_cast<float>(s.cy[k]);
    // The rotation that best maps the reference offsets onto the current ones (exact for a
    // rigid polygon up to rounding): phi = atan2(sum r0 x r, sum r0 . r).
    double cross = 0.0, dot = 0.0;
    for (std::uint32_t v = s.vbeg[k]; v < s.vbeg[k + 1]; ++v) {
      const double rx = s.vx[v] - s.cx[k], ry = s.vy[v] - s.cy[k];
      cross += ref_x_[v] * ry - ref_y_[v] * rx;
      dot += ref_x_[v] * rx + ref_y_[v] * ry;
    }
    fr.phi[k] = static_cast<float>(std::atan2(cross, dot));
    const double ux = k < s.ux.size() ? s.ux[k] : 0.0, uy = k < s.uy.size() ? s.uy[k] : 0.0;
    fr.speed[k] = static_cast<float>(std::hypot(ux, uy));
    if (k < s.fragment.size()) fr.fragment[k] = s.fragment[k];
  }
  // Beams: indices into the list of every beam seen (beams never heal, so after the first
  // frame this list does not grow in practice).
  std::vector<std::uint32_t> present;
  present.reserve(s.beams.size());
  for (const auto& [i, j] : s.beams) {
    const std::uint64_t key = beam_key(i, j);
    auto it = std::lower_bound(beam_keys_.begin(), beam_keys_.end(), key);
    if (it != beam_keys_.end() && *it == key) {
      present.push_back(beam_index_[static_cast<std::size_t>(it - beam_keys_.begin())]);
      continue;
    }
    const auto idx = static_cast<std::uint32_t>(F.beam_pairs.size());
    F.beam_pairs.emplace_back(std::min(i, j), std::max(i, j));
    const auto pos = it - beam_keys_.begin();
    beam_keys_.insert(it, key);
    beam_index_.insert(beam_index_.begin() + pos, idx);
    present.push_back(idx);
  }
  fr.beams.assign((F.beam_pairs.size() + 7) / 8, 0);
  for (std::uint32_t b : present) fr.beams[b / 8] = static_cast<std::uint8_t>(fr.beams[b / 8] | (1u << (b % 8)));
  F.frames.push_back(std::move(fr));
}

namespace {

/// The recorder's image, in one order for writing (const, BlobWriter) and reading (BlobReader).
template <class F, class B>
void frames_fields(F& f, B& b) {
  b.vec(f.body);
  b.vec(f.vbeg);
  b.vec(f.ref_x);
  b.vec(f.ref_y);
  b.vec(f.beam_pairs);
  b.vec(f.walls);
}

template <class Fr, class B>
void frame_fields(Fr& fr, B& b) {
  b.pod(fr.time);
  b.vec(fr.x);
  b.vec(fr.y);
  b.vec(fr.phi);
  b.vec(fr.speed);
  b.vec(fr.fragment);
  b.vec(fr.beams);
}

}  // namespace

std::string FramesRecorder::state() const {
  BlobWriter b;
  frames_fields(frames_, b);
  b.pod(static_cast<std::uint64_t>(frames_.frames.size()));
  for (const Frame& fr : frames_.frames) frame_fields(fr, b);
  b.vec(ref_x_);
  b.vec(ref_y_);
  b.vec(beam_keys_);
  b.vec(beam_index_);
  return b.bytes();
}

void FramesRecorder::restore(const std::string& image) {
  BlobReader b(image);
  FramesRecorder r;
  frames_fields(r.frames_, b);
  const auto n = b.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    Frame fr;
    frame_fields(fr, b);
    r.frames_.frames.push_back(std::move(fr));
  }
  b.vec(r.ref_x_);
  b.vec(r.ref_y_);
  b.vec(r.beam_keys_);
  b.vec(r.beam_index_);
  if (!b.done()) throw std::runtime_error("the checkpoint's frames are damaged");
  *this = std::move(r);
}

namespace {

std::string encode(const Frames& f, const std::vector<EnergySample>& energy, const FramesMeta& fmeta) {
  const std::size_t P = f.polygons(), V = f.ref_x.size(), B = f.beam_pairs.size();
  const std::size_t mask_bytes = (B + 7) / 8, W = f.walls.size();
  if (f.vbeg.size() != P + 1 || f.ref_y.size() != V || (P > 0 && f.vbeg.back() != V))
    throw std::invalid_argument("encode_frames: inconsistent reference shapes");
  nlohmann::json m = {{"title", fmeta.title},         {"R_A", fmeta.R_A},
                      {"R_B", fmeta.R_B},             {"v0", fmeta.v0},
                      {"wave_time", fmeta.wave_time}, {"code_version", fmeta.code_version}};
  const std::string meta = m.dump();
  std::string out;
  out.reserve(64 + meta.size() + P * 9 + V * 8 + B * 8 + W * 32 + f.frames.size() * (8 + 20 * P + mask_bytes + 8) +
              energy.size() * 80);
  out.append(kFramesMagic, sizeof kFramesMagic);
  put_u32(out, kFramesVersion);
  put_u32(out, static_cast<std::uint32_t>(P));
  put_u32(out, static_cast<std::uint32_t>(V));
  put_u32(out, static_cast<std::uint32_t>(B));
  put_u32(out, static_cast<std::uint32_t>(f.frames.size()));
  put_u32(out, static_cast<std::uint32_t>(energy.size()));
  put_u32(out, static_cast<std::uint32_t>(meta.size()));
  put_u32(out, static_cast<std::uint32_t>(mask_bytes));
  put_u32(out, static_cast<std::uint32_t>(W));
  put_u32(out, 0);
  out += meta;
  pad8(out);
  for (std::uint8_t b : f.body) out.push_back(static_cast<char>(b));
  pad8(out);
  for (std::uint32_t v : f.vbeg) put_u32(out, v);
  pad8(out);
  for (float v : f.ref_x) put_f32(out, v);
  pad8(out);
  for (float v : f.ref_y) put_f32(out, v);
  pad8(out);
  for (const auto& [i, j] : f.beam_pairs) {
    put_u32(out, i);
    put_u32(out, j);
  }
  pad8(out);
  for (const auto& w : f.walls)
    for (double v : w) put_f64(out, v);
  for (const Frame& fr : f.frames) {
    if (fr.x.size() != P || fr.y.size() != P || fr.phi.size() != P || fr.speed.size() != P || fr.fragment.size() != P ||
        fr.beams.size() > mask_bytes)
      throw std::invalid_argument("encode_frames: the frame at t = " + std::to_string(fr.time) +
                                  " s does not have the polygons of the reference");
    put_f64(out, fr.time);
    for (float v : fr.x) put_f32(out, v);
    for (float v : fr.y) put_f32(out, v);
    for (float v : fr.phi) put_f32(out, v);
    for (float v : fr.speed) put_f32(out, v);
    for (std::int32_t v : fr.fragment) put_u32(out, static_cast<std::uint32_t>(v));
    for (std::size_t b = 0; b < mask_bytes; ++b) out.push_back(static_cast<char>(b < fr.beams.size() ? fr.beams[b] : 0));
    pad8(out);
  }
  for (const EnergySample& e : energy) {
    for (double v : {e.time, e.K, e.U_beams, e.U_contacts, e.E_R, e.E_diss, e.E_diss_contact, e.E_diss_relax, e.E_0})
      put_f64(out, v);
    put_u32(out, e.broken);
    put_u32(out, 0);
  }
  return out;
}

}  // namespace

std::string FramesRecorder::encode(const std::vector<EnergySample>& energy, const FramesMeta& meta) const {
  return fragsim::encode(frames_, energy, meta);
}

std::string encode_frames(const Frames& f) { return encode(f, f.energy, f.meta); }

Frames decode_frames(std::string_view bytes, const std::string& what) {
  Reader r(bytes, what);
  const std::string_view magic = r.bytes(8, "the magic number");
  if (magic != std::string_view(kFramesMagic, sizeof kFramesMagic)) r.fail("it does not start with FSFRAMES");
  const std::uint32_t version = r.u32("the header");
  if (version < 1 || version > kFramesVersion)
    r.fail("version " + std::to_string(version) + " (this fragsim reads versions 1 to " + std::to_string(kFramesVersion) +
           ")");
  const std::size_t P = r.u32("the header"), V = r.u32("the header"), B = r.u32("the header");
  const std::size_t F = r.u32("the header"), E = r.u32("the header"), M = r.u32("the header");
  const std::size_t mask_bytes = r.u32("the header");
  if (mask_bytes != (B + 7) / 8) r.fail("the beam mask size does not match the beam count");
  std::size_t W = 0;  // version 1 has no walls
  if (version >= 2) {
    W = r.u32("the header");
    if (r.u32("the header") != 0) r.fail("the header's word after the wall count is not 0");
  }
  // Sizes against the bytes there, before anything is allocated.
  const std::size_t frame_bytes = (8 + 20 * P + mask_bytes + 7) / 8 * 8;
  if (F > 0 && frame_bytes > 0 && F > bytes.size() / frame_bytes) r.fail("it holds fewer frames than its header says");
  if (V > bytes.size() / 8 || B > bytes.size() / 8 || P > bytes.size() || E > bytes.size() / 80 || W > bytes.size() / 32)
    r.fail("its header counts more data than the file holds");
  Frames f;
  try {
    const nlohmann::json m = nlohmann::json::parse(r.bytes(M, "the metadata"));
    f.meta.title = m.value("title", std::string());
    f.meta.R_A = m.value("R_A", 0.0);
    f.meta.R_B = m.value("R_B", 0.0);
    f.meta.v0 = m.value("v0", 0.0);
    f.meta.wave_time = m.value("wave_time", 0.0);
    f.meta.code_version = m.value("code_version", std::string());
  } catch (const nlohmann::json::exception& e) {
    r.fail(std::string("its metadata is not JSON (") + e.what() + ")");
  }
  r.align8();
  const std::string_view body = r.bytes(P, "the bodies");
  f.body.assign(body.begin(), body.end());
  r.align8();
  f.vbeg.resize(P + 1);
  for (auto& v : f.vbeg) v = r.u32("the vertex offsets");
  for (std::size_t k = 0; k < P; ++k)
    if (f.vbeg[k] > f.vbeg[k + 1]) r.fail("its vertex offsets decrease");
  if (f.vbeg.front() != 0 || f.vbeg.back() != V) r.fail("its vertex offsets do not cover the vertices");
  r.align8();
  f.ref_x.resize(V);
  for (auto& v : f.ref_x) v = r.f32("the reference shapes");
  r.align8();
  f.ref_y.resize(V);
  for (auto& v : f.ref_y) v = r.f32("the reference shapes");
  r.align8();
  f.beam_pairs.resize(B);
  for (auto& [i, j] : f.beam_pairs) {
    i = r.u32("the beams");
    j = r.u32("the beams");
    if (i >= P || j >= P) r.fail("a beam names a polygon that does not exist");
  }
  r.align8();
  f.walls.resize(W);
  for (auto& w : f.walls) {
    for (double& v : w) v = r.f64("the walls");
    const double n = std::hypot(w[2], w[3]);
    if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !std::isfinite(n) || !(n > 0.0))
      r.fail("a wall has no finite point or no finite, non-zero normal");
  }
  f.frames.resize(F);
  for (Frame& fr : f.frames) {
    fr.time = r.f64("a frame");
    for (auto* a : {&fr.x, &fr.y, &fr.phi, &fr.speed}) {
      a->resize(P);
      for (auto& v : *a) v = r.f32("a frame");
    }
    fr.fragment.resize(P);
    for (auto& v : fr.fragment) {
      v = static_cast<std::int32_t>(r.u32("a frame"));
      // Ids rank the fragments of the frame: at most one per polygon. (A larger id would
      // have a reader size its tables by it: found by fuzz/fuzz_frames.cpp.)
      if (v < -1 || v >= static_cast<std::int64_t>(P)) r.fail("a frame gives a polygon the fragment id " + std::to_string(v) + ", outside -1 .. P - 1");
    }
    const std::string_view mask = r.bytes(mask_bytes, "a frame's beams");
    fr.beams.assign(mask.begin(), mask.end());
    r.align8();
  }
  f.energy.resize(E);
  for (EnergySample& e : f.energy) {
    for (double* v : {&e.time, &e.K, &e.U_beams, &e.U_contacts, &e.E_R, &e.E_diss, &e.E_diss_contact,
                      &e.E_diss_relax, &e.E_0})
      *v = r.f64("the energy ledger");
    e.broken = r.u32("the energy ledger");
    (void)r.u32("the energy ledger");
  }
  if (r.left() != 0) r.fail(std::to_string(r.left()) + " bytes follow the energy ledger");
  return f;
}

void write_frames(const std::filesystem::path& path, const std::string& bytes) {
  try {
    write_file_atomically(path, bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("write_frames: cannot write '" + path.string() + "': " + e.what());
  }
}

Frames read_frames(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("read_frames: cannot open '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("read_frames: cannot read '" + path.string() + "'");
  return decode_frames(ss.str(), path.string());
}

Snapshot frame_snapshot(const Frames& f, std::size_t k) {
  if (k >= f.frames.size())
    throw std::out_of_range("frame_snapshot: frame " + std::to_string(k) + " of " + std::to_string(f.frames.size()));
  const Frame& fr = f.frames[k];
  const std::size_t P = f.polygons();
  Snapshot s;
  s.time = fr.time;
  s.vbeg = f.vbeg;
  s.vx.resize(f.ref_x.size());
  s.vy.resize(f.ref_y.size());
  s.cx.assign(fr.x.begin(), fr.x.end());
  s.cy.assign(fr.y.begin(), fr.y.end());
  s.ux.assign(fr.speed.begin(), fr.speed.end());
  s.uy.assign(P, 0.0);
  s.omega.assign(P, 0.0);
  s.body = f.body;
  s.fragment = fr.fragment;
  for (std::size_t p = 0; p < P; ++p) {
    const double c = std::cos(static_cast<double>(fr.phi[p])), sn = std::sin(static_cast<double>(fr.phi[p]));
    for (std::uint32_t v = f.vbeg[p]; v < f.vbeg[p + 1]; ++v) {
      s.vx[v] = s.cx[p] + c * f.ref_x[v] - sn * f.ref_y[v];
      s.vy[v] = s.cy[p] + sn * f.ref_x[v] + c * f.ref_y[v];
    }
    const std::int32_t id = fr.fragment[p];
    if (id >= 0) {
      const auto uid = static_cast<std::size_t>(id);
      if (uid >= s.fragment_size.size()) s.fragment_size.resize(uid + 1, 0);
      ++s.fragment_size[uid];
    }
  }
  for (std::size_t b = 0; b < f.beam_pairs.size(); ++b)
    if (fr.beam_intact(b)) s.beams.push_back(f.beam_pairs[b]);
  s.walls = f.walls;
  return s;
}

std::array<double, 4> view_with_walls(const std::array<double, 4>& box,
                                      const std::vector<std::array<double, 4>>& walls, double band) {
  if (!(box[0] <= box[2] && box[1] <= box[3]) || walls.empty()) return box;
  std::array<double, 4> b = box;  // x0, y0, x1, y1
  const double cx = 0.5 * (box[0] + box[2]), cy = 0.5 * (box[1] + box[3]);
  auto add = [&b](double x, double y) {
    b[0] = std::min(b[0], x);
    b[1] = std::min(b[1], y);
    b[2] = std::max(b[2], x);
    b[3] = std::max(b[3], y);
  };
  // Feet first, then the bands (their depth from the box with every foot).
  std::vector<std::array<double, 4>> feet;  // foot x, y and the unit normal
  for (const auto& w : walls) {
    const double len = std::hypot(w[2], w[3]);
    if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !std::isfinite(len) || !(len > 0.0)) continue;
    const double nx = w[2] / len, ny = w[3] / len;
    const double d = nx * (cx - w[0]) + ny * (cy - w[1]);  // signed distance of the centre from the line
    feet.push_back({cx - d * nx, cy - d * ny, nx, ny});
    add(feet.back()[0], feet.back()[1]);
  }
  const double depth = band * std::max(b[2] - b[0], b[3] - b[1]);
  for (const auto& [qx, qy, nx, ny] : feet) add(qx - depth * nx, qy - depth * ny);
  if (!std::isfinite(b[2] - b[0]) || !std::isfinite(b[3] - b[1])) return box;  // a wall too far to show
  return b;
}

namespace {

struct SlotFrag {
  std::size_t first = 0;       // lowest polygon index
  std::size_t count = 0;       // polygons
  std::uint8_t body = 0;       // lowest body of its polygons
  std::int32_t parent = -1;    // slot of the parent fragment (frame t-1), -1 none
  std::int32_t slot = -1;
};

/// The discs' slots: slot b (0 for disc A, 1 for disc B) goes to the fragment of body b with the
/// most polygons (ties: the one that holds it already, then the lowest polygon index; `frags` is in
/// the order of lowest polygon indices); the fragment that held it takes the other's slot.
void claim_disc_slots(std::vector<SlotFrag>& frags) {
  for (std::uint8_t b = 0; b < 2; ++b) {
    SlotFrag* best = nullptr;
    for (SlotFrag& g : frags) {
      if (g.body != b) continue;
      if (!best || g.count > best->count || (g.count == best->count && g.slot == b && best->slot != b)) best = &g;
    }
    if (best == nullptr || best->slot == b) continue;
    for (SlotFrag& g : frags) {
      if (g.slot == b) {
        g.slot = best->slot;
        break;
      }
    }
    best->slot = b;
  }
}

}  // namespace

std::vector<std::vector<std::int32_t>> colour_slots(const Frames& f) {
  const std::size_t P = f.polygons();
  std::vector<std::vector<std::int32_t>> slots(f.frames.size());
  using Frag = SlotFrag;
  std::int32_t next = 2;  // slots 0 and 1 are the discs
  for (std::size_t t = 0; t < f.frames.size(); ++t) {
    const std::vector<std::int32_t>& id = f.frames[t].fragment;
    // The fragments in the order of their lowest polygon index.
    std::vector<Frag> frags;
    std::unordered_map<std::int32_t, std::size_t> index;
    std::vector<std::size_t> of(P, SIZE_MAX);  // polygon -> its fragment in frags
    for (std::size_t k = 0; k < P && k < id.size(); ++k) {
      if (id[k] < 0) continue;
      const std::uint8_t b = k < f.body.size() ? f.body[k] : 0;
      auto [it, fresh] = index.try_emplace(id[k], frags.size());
      if (fresh) frags.push_back({k, 0, b, -1, -1});
      Frag& g = frags[it->second];
      ++g.count;
      g.body = std::min(g.body, b);
      of[k] = it->second;
    }
    if (t == 0) {
      claim_disc_slots(frags);
      std::vector<std::size_t> order(frags.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return frags[a].body < frags[b].body; });
      for (std::size_t i : order)
        if (frags[i].slot < 0) frags[i].slot = next++;
    } else {
      const std::vector<std::int32_t>& before = slots[t - 1];
      // heir[parent slot] = the child that keeps it: most polygons, ties the lowest index
      // (frags are in that order, so the first of equal counts wins).
      std::unordered_map<std::int32_t, std::size_t> heir;
      for (std::size_t i = 0; i < frags.size(); ++i) {
        Frag& g = frags[i];
        g.parent = before[g.first];
        if (g.parent < 0) continue;
        auto [it, fresh] = heir.try_emplace(g.parent, i);
        if (!fresh && frags[it->second].count < g.count) it->second = i;
      }
      for (std::size_t i = 0; i < frags.size(); ++i) {
        Frag& g = frags[i];
        g.slot = g.parent >= 0 && heir.at(g.parent) == i ? g.parent : next++;
      }
      claim_disc_slots(frags);
    }
    std::vector<std::int32_t>& s = slots[t];
    s.assign(P, -1);
    for (std::size_t k = 0; k < P; ++k)
      if (of[k] != SIZE_MAX) s[k] = frags[of[k]].slot;
  }
  return slots;
}

std::string base64_encode(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16) |
                            (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                            static_cast<unsigned char>(bytes[i + 2]);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

}  // namespace fragsim
