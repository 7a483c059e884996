// fragsim movie: every frame of a run's frames file drawn by the pictures of a run
// (picture.cpp, one fixed world box for the whole run) and piped as raw pixels into
// ffmpeg (H.264, yuv420p). Without ffmpeg on PATH: a folder of PNG frames. Fragment colours
// follow the fragments through time (colour_slots, src/io/frames.hpp), as in the viewer.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "fragsim/config/config.hpp"
#include "fragsim/io/picture.hpp"
#include "fragsim/io/viewer.hpp"
#include "io/frames.hpp"

extern char** environ;

namespace fragsim {
namespace fs = std::filesystem;
namespace {

/// The first executable `name` on PATH, or nothing.
std::optional<fs::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::string p(path);
  std::size_t b = 0;
  while (b <= p.size()) {
    std::size_t e = p.find(':', b);
    if (e == std::string::npos) e = p.size();
    const fs::path dir = e > b ? fs::path(p.substr(b, e - b)) : fs::path(".");
    const fs::path cand = dir / name;
    std::error_code ec;
    if (fs::is_regular_file(cand, ec) && ::access(cand.c_str(), X_OK) == 0) return cand;
    b = e + 1;
  }
  return std::nullopt;
}

struct Box {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;  ///< (unit: cm)
  [[nodiscard]] bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  void add(const Box& b) {
    x0 = std::min(x0, b.x0);
    y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1);
    y1 = std::max(y1, b.y1);
  }
};

/// The view of each frame, as the viewer computes it (src/io/viewer/viewer.js, "follow"):
/// the box of the centroids of the polygons in pieces, fragments of at least
/// max(2, P / 200) polygons (all polygons when there is none), padded by the largest
/// polygon radius; its union over the frames up to this one (the view grows with the
/// collision, it never jumps in), with the walls: that union grown to hold a little of each
/// wall (view_with_walls, src/io/frames.hpp), and the union of those over the frames so far;
/// grown by 8% and widened to the aspect ratio of the last frame's view, that ratio
/// (height / width) first widened into 0.5 .. 1.25. The picture adds its 4% margin.
std::vector<Box> frame_views(const Frames& f) {
  double rmax = 0.0;
  for (std::size_t v = 0; v < f.ref_x.size(); ++v)
    rmax = std::max(rmax, std::hypot(static_cast<double>(f.ref_x[v]), static_cast<double>(f.ref_y[v])));
  const std::size_t piece = std::max<std::size_t>(2, f.polygons() / 200);
  std::vector<Box> views;
  Box cum, with_walls;  // the pieces seen so far; those with the walls (grown from cum, never from itself)
  for (const Frame& fr : f.frames) {
    std::vector<std::uint32_t> size;
    for (std::int32_t id : fr.fragment)
      if (id >= 0) {
        if (static_cast<std::size_t>(id) >= size.size()) size.resize(static_cast<std::size_t>(id) + 1, 0);
        ++size[static_cast<std::size_t>(id)];
      }
    Box b;
    for (const bool pieces : {true, false}) {
      for (std::size_t k = 0; k < f.polygons(); ++k) {
        if (pieces && !(fr.fragment[k] >= 0 && size[static_cast<std::size_t>(fr.fragment[k])] >= piece)) continue;
        const double x = fr.x[k], y = fr.y[k];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        b.add({x - rmax, y - rmax, x + rmax, y + rmax});
      }
      if (!b.empty()) break;
    }
    if (!b.empty()) cum.add(b);
    Box v = cum.empty() ? Box{-1, -1, 1, 1} : cum;
    if (!f.walls.empty()) {
      const std::array<double, 4> g = view_with_walls({v.x0, v.y0, v.x1, v.y1}, f.walls);
      with_walls.add({g[0], g[1], g[2], g[3]});
      v = with_walls;
    }
    const double g = 0.08 * std::max({v.x1 - v.x0, v.y1 - v.y0, 1e-9});
    views.push_back({v.x0 - g, v.y0 - g, v.x1 + g, v.y1 + g});
  }
  if (views.empty()) return views;
  const Box& last = views.back();
  const double aspect = std::clamp((last.y1 - last.y0) / (last.x1 - last.x0), 0.5, 1.25);  // height / width
  for (Box& v : views) {
    const double w = v.x1 - v.x0, h = v.y1 - v.y0, cx = 0.5 * (v.x0 + v.x1), cy = 0.5 * (v.y0 + v.y1);
    const double W = std::max(w, h / aspect), H = W * aspect;
    v = {cx - 0.5 * W, cy - 0.5 * H, cx + 0.5 * W, cy + 0.5 * H};
  }
  return views;
}

/// `img` on a white page of width x height, top left aligned (views of one aspect ratio can
/// round to pictures a pixel apart).
PictureImage fit_to(PictureImage img, int width, int height) {
  if (img.width == width && img.height == height) return img;
  PictureImage out;
  out.width = width;
  out.height = height;
  out.stride = width * 4;
  out.pixels.assign(static_cast<std::size_t>(out.stride) * static_cast<std::size_t>(height), 0xff);
  for (int y = 0; y < std::min(height, img.height); ++y)
    std::memcpy(out.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(out.stride),
                img.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(img.stride),
                static_cast<std::size_t>(std::min(width, img.width)) * 4);
  return out;
}

/// The 99.5th percentile of every speed of the run (the viewer's scale too) (unit: cm/s).
double speed_scale(const Frames& f) {
  std::vector<float> all;
  all.reserve(f.frames.size() * f.polygons());
  for (const Frame& fr : f.frames) all.insert(all.end(), fr.speed.begin(), fr.speed.end());
  if (all.empty()) return 1.0;
  const std::size_t k = std::min(all.size() - 1, static_cast<std::size_t>(std::floor(0.995 * static_cast<double>(all.size()))));
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
  return std::max(static_cast<double>(all[k]), 1e-9);
}

std::string time_label(double t) {
  char b[64];
  if (t == 0.0)
    std::snprintf(b, sizeof b, "0 s");
  else if (t < 1e-3)
    std::snprintf(b, sizeof b, "%.1f us", t * 1e6);
  else if (t < 1.0)
    std::snprintf(b, sizeof b, "%.3f ms", t * 1e3);
  else
    std::snprintf(b, sizeof b, "%.4f s", t);
  return b;
}

/// Progress on stderr: a line redrawn in place on a terminal, else a line every 10 s.
class MovieProgress {
 public:
  MovieProgress(std::size_t n, bool quiet) : n_(n), quiet_(quiet), tty_(::isatty(STDERR_FILENO) && !std::getenv("CI")) {}
  void operator()(std::size_t done) {
    if (quiet_) return;
    const double wall = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (done < n_ && wall - last_ < (tty_ ? 0.5 : 10.0)) return;
    if (done < n_ && wall < 2.0) return;  // short renders print nothing until the end
    last_ = wall;
    const double eta = done > 0 ? wall / static_cast<double>(done) * static_cast<double>(n_ - done) : 0.0;
    std::fprintf(stderr, tty_ ? "\r\033[Kmovie: frame %zu of %zu, %.0f s, ETA %.0f s" : "movie: frame %zu of %zu, %.0f s, ETA %.0f s\n",
                 done, n_, wall, eta);
    if (tty_ && done == n_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::size_t n_;
  bool quiet_, tty_;
  Clock::time_point t0_ = Clock::now();
  double last_ = -1e300;
};

/// ffmpeg reading raw frames on its standard input.
class Encoder {
 public:
  Encoder(const fs::path& ffmpeg, const fs::path& out, int width, int height, int fps) {
    const char* pix = std::endian::native == std::endian::little ? "bgr0" : "0rgb";  // Cairo's RGB24 words
    args_ = {ffmpeg.string(), "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f", "rawvideo",
             "-pix_fmt", pix, "-s", std::to_string(width) + "x" + std::to_string(height), "-r", std::to_string(fps),
             "-i", "pipe:0", "-an", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20", "-preset", "medium",
             "-movflags", "+faststart", "-f", "mp4", out.string()};
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error(std::string("fragsim movie: cannot make a pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    std::vector<char*> argv;
    for (auto& a : args_) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args_[0].c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[0]);
    if (rc != 0) {
      ::close(fds[1]);
      throw std::runtime_error("fragsim movie: cannot start " + args_[0] + ": " + std::strerror(rc));
    }
    fd_ = fds[1];
    old_pipe_ = std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg gives EPIPE, not a killed fragsim
  }
  ~Encoder() {
    if (fd_ >= 0) ::close(fd_);
    if (pid_ > 0) {
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    std::signal(SIGPIPE, old_pipe_);
  }
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  void write(const PictureImage& img) {
    const auto row = static_cast<std::size_t>(img.width) * 4;
    for (int y = 0; y < img.height; ++y) {
      const unsigned char* p = img.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(img.stride);
      std::size_t left = row;
      while (left > 0) {
        const ssize_t n = ::write(fd_, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw std::runtime_error("fragsim movie: ffmpeg stopped reading frames (" + std::string(std::strerror(errno)) +
                                             "); its messages are above");
        p += n;
        left -= static_cast<std::size_t>(n);
      }
    }
  }
  /// Closes the input and waits; throws when ffmpeg failed.
  void finish() {
    ::close(fd_);
    fd_ = -1;
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
      throw std::runtime_error("fragsim movie: ffmpeg failed (" +
                               (WIFEXITED(st) ? "exit status " + std::to_string(WEXITSTATUS(st)) : std::string("killed")) +
                               "); its messages are above. It needs the libx264 encoder (Debian: apt-get install ffmpeg).");
  }

 private:
  std::vector<std::string> args_;
  pid_t pid_ = -1;
  int fd_ = -1;
  void (*old_pipe_)(int) = SIG_DFL;
};

fs::path temp_sibling(const fs::path& p) {
  std::string name(".");  // (built in steps: GCC 12 warns falsely about "." + std::string)
  name += p.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  return p.parent_path() / name;
}

}  // namespace

MovieResult make_movie(const MovieOptions& o) {
  if (o.fps < 1 || o.fps > 240) throw ConfigError("--fps " + std::to_string(o.fps) + " is not in 1 .. 240; give e.g. --fps 12");
  if (o.width_px < 64 || o.width_px > 7680)
    throw ConfigError("--width " + std::to_string(o.width_px) + " px is not in 64 .. 7680; give e.g. --width 1280");
  if (o.color != "fragment" && o.color != "speed")
    throw ConfigError("--color " + o.color + " is not known; give --color fragment or --color speed");
  std::error_code ec;
  if (!fs::is_directory(o.run_dir, ec))
    throw ConfigError("RUN_DIR " + o.run_dir.string() + " is not a folder; give the --out folder of a fragsim run");
  const fs::path frames_path = o.run_dir / "frames.bin";
  if (!fs::exists(frames_path, ec))
    throw ConfigError(o.run_dir.string() + " has no frames.bin: the run was made without snapshots. Run it again "
                      "with snapshots on, e.g. `fragsim run CONFIG --set run.snapshots=10 --out " +
                      o.run_dir.string() + "`, then make the movie.");
  const Frames f = read_frames(frames_path);
  if (f.frames.empty()) throw ConfigError(frames_path.string() + " holds no frame; run again with --set run.snapshots=N");

  const std::optional<fs::path> ffmpeg = find_on_path("ffmpeg");
  MovieResult res;
  res.mp4 = ffmpeg.has_value();
  const fs::path movie = o.out.empty() ? o.run_dir / "movie.mp4" : o.out;
  res.path = res.mp4 ? movie : movie.parent_path() / (movie.stem().string() + "_frames");
  if (fs::exists(res.path, ec) && !o.force)
    throw ConfigError(res.path.string() + " already exists; fragsim does not overwrite results. Add --force to "
                      "replace it, or give another --out.");
  if (!res.path.parent_path().empty() && !fs::is_directory(res.path.parent_path(), ec))
    throw ConfigError("--out " + movie.string() + ": the folder " + res.path.parent_path().string() + " does not exist");
  if (!res.mp4)
    std::fprintf(stderr,
                 "fragsim movie: ffmpeg was not found on PATH, so no MP4: writing the frames as PNG files to %s/ "
                 "instead. Install ffmpeg (Debian: apt-get install ffmpeg) for movie.mp4.\n",
                 res.path.string().c_str());

  PictureOptions opt;
  opt.width_px = o.width_px + (o.width_px % 2);
  opt.even_size = true;
  opt.color_by_speed = o.color == "speed";
  opt.speed_max = speed_scale(f);
  opt.fixed_box = true;
  const std::vector<Box> views = frame_views(f);
  const std::vector<std::vector<std::int32_t>> slots = colour_slots(f);
  const std::string title0 = f.meta.title.empty() ? std::string("fragsim run") : f.meta.title;

  MovieProgress progress(f.frames.size(), o.quiet);
  const fs::path tmp = temp_sibling(res.path);
  fs::remove_all(tmp, ec);
  try {
    std::optional<Encoder> enc;
    if (!res.mp4) fs::create_directories(tmp);
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      const Snapshot s = frame_snapshot(f, k);
      opt.title = title0 + ", t = " + time_label(s.time);
      opt.box_x0 = views[k].x0;
      opt.box_y0 = views[k].y0;
      opt.box_x1 = views[k].x1;
      opt.box_y1 = views[k].y1;
      opt.color_slot = slots[k];
      if (res.mp4) {
        PictureImage img = render_picture(s, opt);
        if (k == 0) {
          res.width = img.width;
          res.height = img.height;
          enc.emplace(*ffmpeg, tmp, img.width, img.height, o.fps);
        } else if (std::abs(img.width - res.width) > 2 || std::abs(img.height - res.height) > 2) {
          throw std::runtime_error("fragsim movie: frame " + std::to_string(k) + " is " + std::to_string(img.width) +
                                   " x " + std::to_string(img.height) + " px, the first " + std::to_string(res.width) +
                                   " x " + std::to_string(res.height));
        }
        enc->write(fit_to(std::move(img), res.width, res.height));
      } else {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05zu.png", k);
        write_picture_png(s, tmp / name, opt);
        if (k == 0) {
          const PictureImage img = render_picture(s, opt);
          res.width = img.width;
          res.height = img.height;
        }
      }
      ++res.frames;
      progress(res.frames);
    }
    if (enc) enc->finish();
    if (fs::exists(res.path, ec)) fs::remove_all(res.path);  // only with --force (checked above)
    fs::rename(tmp, res.path);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return res;
}

}  // namespace fragsim
