#pragma once
// Pictures of a state, drawn with Cairo: polygons filled by fragment (large
// fragments in distinct colours, small ones in greys), intact beams as thin lines
// between centroids, broken beams absent.
#include <filesystem>
#include <string>

#include "fragsim/snapshot.hpp"

namespace fragsim {

struct PictureOptions {
  int width_px = 1400;          ///< PNG width (unit: px); height follows the aspect ratio
  bool draw_beams = true;       ///< intact beams as lines between centroids
  std::string title;            ///< drawn at the top when not empty
  bool frame_pieces = true;     ///< frame the fragments of >= 2 polygons (lone far debris may fall outside)
};

/// Writes an SVG. Throws std::runtime_error naming the path when it cannot.
void write_picture_svg(const Snapshot& s, const std::filesystem::path& path, const PictureOptions& opt = {});
/// Writes a PNG. Throws std::runtime_error naming the path when it cannot.
void write_picture_png(const Snapshot& s, const std::filesystem::path& path, const PictureOptions& opt = {});

}  // namespace fragsim
