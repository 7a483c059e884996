#pragma once
// Pictures of a state, drawn with Cairo: polygons filled by fragment (large
// fragments in distinct colours, small ones in greys), intact beams as thin lines
// between centroids, broken beams absent.
#include <filesystem>
#include <string>
#include <vector>

#include "fragsim/base/snapshot.hpp"

namespace fragsim {

struct PictureOptions {
  int width_px = 1400;          ///< PNG width (unit: px); height follows the aspect ratio
  bool draw_beams = true;       ///< intact beams as lines between centroids
  std::string title;            ///< drawn at the top when not empty
  bool frame_pieces = true;     ///< frame the fragments of >= 2 polygons (lone far debris may fall outside)
  // For the frames of a movie (the defaults above draw the pictures of a run):
  bool fixed_box = false;       ///< show the world box below (plus the 4% margin) instead of fitting the state
  double box_x0 = 0, box_y0 = 0, box_x1 = 0, box_y1 = 0;  ///< that box, lower left and upper right (unit: cm)
  bool color_by_speed = false;  ///< fill by centroid speed |(ux, uy)| on a colour scale, with a colour bar
  double speed_max = 1;         ///< speed at the top of that scale (unit: cm/s)
  bool even_size = false;       ///< round the height up to an even number of pixels (video encoders need it)
  /// Colour slot per polygon (the movie's colour_slots over a run's frames, src/io/frames.hpp),
  /// for colours that stay with a fragment through time: slots 0 and 1 are the discs' colours,
  /// later slots the other palette colours in turn, for a fragment among the twelve heaviest; a
  /// smaller one gets the grey of its slot; one-polygon fragments stay light grey. Empty (the
  /// default): the slots of this picture's own frame (the same rule, a history of one frame), so
  /// that the largest fragment of disc A is blue and that of disc B orange (docs/VIEWER.md).
  std::vector<std::int32_t> color_slot;
};

/// A picture in memory: Cairo's RGB24 pixels, one native-endian 32-bit word 0x00RRGGBB per
/// pixel (bytes B, G, R, unused on little-endian machines), `stride` bytes per row.
struct PictureImage {
  int width = 0, height = 0;  ///< (unit: px)
  int stride = 0;             ///< (unit: bytes)
  std::vector<unsigned char> pixels;
};
/// Draws the state as write_picture_png does, into memory. Throws std::runtime_error.
PictureImage render_picture(const Snapshot& s, const PictureOptions& opt = {});

/// Writes an SVG. Throws std::runtime_error naming the path when it cannot.
void write_picture_svg(const Snapshot& s, const std::filesystem::path& path, const PictureOptions& opt = {});
/// Writes a PNG. Throws std::runtime_error naming the path when it cannot.
void write_picture_png(const Snapshot& s, const std::filesystem::path& path, const PictureOptions& opt = {});

}  // namespace fragsim
