#pragma once
// The frames file (frames.bin) of a run: a compact, little-endian record of every
// snapshot of a run for the viewer and the movie. The public API (FramesRecorder,
// read_frames, frame_snapshot) is in include/fragsim/io/viewer.hpp; this is its codec.
//
// Layout, version 2 (version 1, written before the walls, is read too: it has no walls,
// a 40-byte header and no wall section). Every integer and float is little-endian; every
// section starts at a multiple of 8 bytes (zero padding), so that a reader may view arrays
// in place (JavaScript typed arrays in viewer.html do).
//
//   offset  type        field
//   0       char[8]     magic "FSFRAMES"
//   8       u32         version (2)
//   12      u32         P   polygons
//   16      u32         V   reference vertices (all polygons)
//   20      u32         B   beams (every beam seen in any frame)
//   24      u32         F   frames
//   28      u32         E   energy samples
//   32      u32         M   bytes of the metadata text
//   36      u32         beam mask bytes per frame, ceil(B / 8)
//   40      u32         W   rigid walls (version 2; not in version 1)
//   44      u32         0   (version 2; not in version 1)
//   48      u8[M]       metadata, UTF-8 JSON: title, R_A, R_B (cm), v0 (cm/s), wave_time (s), code_version
//                       (at offset 40 in version 1)
//           u8[P]       body per polygon (0 = A, 1 = B)
//           u32[P + 1]  vbeg: polygon k owns reference vertices vbeg[k] .. vbeg[k+1]-1
//           f32[V]      reference vertex x relative to the centroid, at phi = 0 (cm)
//           f32[V]      reference vertex y (cm)
//           u32[2 B]    beams: polygon pairs i0 j0 i1 j1 ...
//           f64[4 W]    walls (version 2): per wall x, y of a point on its line (cm) and its
//                       unit normal nx, ny into the free space; the wall is the half-plane
//                       {p : n . (p - point) < 0}. Walls do not move: one list for every frame.
//           F frames, each:
//             f64         time (s)
//             f32[P]      centroid x (cm)
//             f32[P]      centroid y (cm)
//             f32[P]      phi, rotation from the reference shape (rad)
//             f32[P]      speed |v| of the centroid (cm/s)
//             i32[P]      fragment id (0 = heaviest; -1 none)
//             u8[ceil(B/8)] intact beams: bit b%8 of byte b/8 (LSB first) for beam b
//           E samples, each 80 bytes:
//             f64 time (s), K, U_beams, U_contacts, E_R, E_diss, E_diss_contact, E_diss_relax,
//             E_0 (erg); u32 broken; u32 0
//   (each "u8[...]" section is followed by zero padding to the next multiple of 8)
//
// The world vertex v of polygon k in a frame is (x_k, y_k) + R(phi_k) (ref_x_v, ref_y_v).
// The ledger error is E_0 minus the sum of K, U_beams, U_contacts, E_R and E_diss.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fragsim/io/viewer.hpp"

namespace fragsim {

inline constexpr char kFramesMagic[8] = {'F', 'S', 'F', 'R', 'A', 'M', 'E', 'S'};
inline constexpr std::uint32_t kFramesVersion = 2;  ///< written; versions 1 .. kFramesVersion are read

/// The frames file's bytes.
std::string encode_frames(const Frames& f);
/// Parses a frames file's bytes (any version from 1 to kFramesVersion; a version 1 file has no walls); throws std::runtime_error saying what is wrong, with `what`
/// (e.g. the path) in front.
Frames decode_frames(std::string_view bytes, const std::string& what);

/// Colour slots (docs/VIEWER.md, "Colours"), by which every picture is coloured: the movie and
/// the viewer (src/io/viewer/viewer.js computes the same) over a run's frames, final.png and the
/// study's pictures as a history of one frame. Per frame and polygon: the slot of the polygon's
/// fragment, -1 for a polygon without one. Slots 0 and 1 are the discs': in every frame, slot 0
/// is the fragment of disc A (body 0) with the most polygons, slot 1 that of disc B (ties: the
/// fragment that holds the slot already, then the lowest polygon index). Fragments only split, so:
///  - frame 0: after the discs', the fragments, ordered by the lowest body of their polygons,
///    then by their lowest polygon index, get slots 2, 3, ...;
///  - frame t > 0: a fragment's parent is the fragment of frame t-1 that held its lowest
///    polygon. Of the children of one parent, the one with the most polygons (ties: the
///    lowest polygon index) keeps the parent's slot; every other child, and a fragment whose
///    lowest polygon had no fragment, gets the next unused slot, in the order of the
///    fragments' lowest polygon indices. Then each disc's slot goes to its largest fragment,
///    which gives the fragment that held it its own slot in exchange.
/// A piece that breaks off gets a new slot and keeps it (unless it becomes its disc's largest).
std::vector<std::vector<std::int32_t>> colour_slots(const Frames& f);

/// A view box (x0, y0, x1, y1; unit: cm) grown to show the walls (Snapshot::walls), for the
/// pictures of a run and the movie (src/io/viewer/viewer.js has a copy, withWalls): first
/// each wall's foot, the point of its line nearest the centre of `box`; then, with E the
/// larger side of the box so grown, each foot moved `band` E into its wall. So the line and a
/// band of the wall `band` E deep are inside. A wall without a finite point and a finite,
/// non-zero normal is left out; an empty box (x0 > x1 or y0 > y1) is returned as it is, and
/// so is `box` when the grown box would not be finite.
std::array<double, 4> view_with_walls(const std::array<double, 4>& box,
                                      const std::vector<std::array<double, 4>>& walls, double band = 0.05);

/// RFC 4648 base64, no line breaks.
std::string base64_encode(std::string_view bytes);

}  // namespace fragsim
