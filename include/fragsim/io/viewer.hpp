#pragma once
// A collision you can watch: the frames file of a run (frames.bin), the self-contained
// HTML viewer beside it (viewer.html) and the movie of a run folder (fragsim movie).
// docs/VIEWER.md describes the frames file byte by byte; src/io/frames.hpp is its codec.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fragsim/base/records.hpp"
#include "fragsim/base/snapshot.hpp"

namespace fragsim {

/// What the frames file says about its run, besides the frames (stored as JSON text).
struct FramesMeta {
  std::string title;          ///< e.g. "R = 20 cm, v0 = 1500 cm/s"
  double R_A = 0.0, R_B = 0.0; ///< disc radii (unit: cm)
  double v0 = 0.0;            ///< speed of each disc (unit: cm/s)
  double wave_time = 0.0;     ///< 2R/c (unit: s)
  std::string code_version;
};

/// One recorded frame: what changes in a run. Polygons are rigid: their shapes are stored
/// once (Frames::ref_x/ref_y), a frame holds each polygon's pose.
struct Frame {
  double time = 0.0;                   ///< (unit: s)
  std::vector<float> x, y;             ///< centroid (unit: cm)
  std::vector<float> phi;              ///< rotation from the reference shape, in (-pi, pi] (unit: rad)
  std::vector<float> speed;            ///< centroid speed |v| (unit: cm/s)
  std::vector<std::int32_t> fragment;  ///< fragment id (0 = heaviest), -1 = none
  std::vector<std::uint8_t> beams;     ///< bit b of byte b/8 (LSB first): reference beam b is intact
  [[nodiscard]] bool beam_intact(std::size_t b) const { return b / 8 < beams.size() && ((beams[b / 8] >> (b % 8)) & 1u); }
};

/// The contents of a frames file.
struct Frames {
  FramesMeta meta;
  std::vector<std::uint8_t> body;      ///< 0 = disc A, 1 = disc B, per polygon
  std::vector<std::uint32_t> vbeg;     ///< polygon k has reference vertices vbeg[k] .. vbeg[k+1]-1
  std::vector<float> ref_x, ref_y;     ///< vertices relative to the centroid at phi = 0 (unit: cm)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> beam_pairs;  ///< every beam seen (polygon pairs)
  std::vector<std::array<double, 4>> walls;  ///< the rigid walls, as Snapshot::walls (they do not move; empty in a version 1 file)
  std::vector<Frame> frames;           ///< in time order
  std::vector<EnergySample> energy;    ///< the ledger series of the run
  [[nodiscard]] std::size_t polygons() const { return body.size(); }
};

/// Collects the snapshots of a run as compact frames (the first fixes the reference shapes and
/// the walls), then writes the frames file. Keeps about 20 bytes per polygon per frame in memory.
class FramesRecorder {
 public:
  /// Throws std::invalid_argument when s does not have the polygons of the first snapshot.
  void add(const Snapshot& s);
  [[nodiscard]] std::size_t size() const { return frames_.frames.size(); }
  [[nodiscard]] const Frames& frames() const { return frames_; }
  /// The frames file's bytes with this ledger and metadata.
  [[nodiscard]] std::string encode(const std::vector<EnergySample>& energy, const FramesMeta& meta) const;
  /// Everything recorded so far as an opaque image (for a run's checkpoint), and back: a
  /// recorder given the image records the next snapshots as the one that wrote it would.
  [[nodiscard]] std::string state() const;
  /// Throws std::runtime_error for a damaged image.
  void restore(const std::string& image);

 private:
  Frames frames_;
  std::vector<double> ref_x_, ref_y_;          // the reference shapes at full precision (unit: cm)
  std::vector<std::uint64_t> beam_keys_;       // sorted (i << 32 | j) of beam_pairs
  std::vector<std::uint32_t> beam_index_;      // beam_pairs index of beam_keys_[k]
};

/// Writes bytes of FramesRecorder::encode to `path` atomically; throws std::runtime_error naming it.
void write_frames(const std::filesystem::path& path, const std::string& bytes);
/// Reads a frames file. Throws std::runtime_error naming the path and what is wrong.
Frames read_frames(const std::filesystem::path& path);
/// Frame k as a Snapshot (world vertices from the reference shapes and the poses; ux = speed,
/// uy = omega = 0; the walls), e.g. to draw it with the pictures of a run.
Snapshot frame_snapshot(const Frames& f, std::size_t k);

/// Writes the self-contained viewer (HTML, JavaScript, the frames file in base64) to `path`.
void write_viewer_html(const std::filesystem::path& path, const std::string& frames_bytes, const std::string& title);

/// fragsim movie.
struct MovieOptions {
  std::filesystem::path run_dir;  ///< a run folder with frames.bin
  std::filesystem::path out;      ///< default run_dir/movie.mp4 (or run_dir/movie_frames/ without ffmpeg)
  int fps = 12;                   ///< frames per second of the movie (unit: 1/s)
  int width_px = 1280;            ///< picture width (unit: px), rounded up to even
  std::string color = "fragment"; ///< "fragment" or "speed"
  bool force = false;             ///< overwrite an existing movie
  bool quiet = false;             ///< no progress on stderr
};
struct MovieResult {
  std::filesystem::path path;     ///< the MP4, or the folder of PNG frames
  bool mp4 = false;               ///< false: ffmpeg was not found, PNG frames instead
  std::size_t frames = 0;
  int width = 0, height = 0;      ///< (unit: px)
};
/// Renders every frame of run_dir's frames file with the pictures of a run and encodes an
/// H.264 MP4 through ffmpeg (searched on PATH). Throws ConfigError for a bad option, a
/// missing frames file or an existing movie without force; std::runtime_error when
/// rendering or encoding fails.
MovieResult make_movie(const MovieOptions& opt);

}  // namespace fragsim
