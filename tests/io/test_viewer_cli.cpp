// fragsim run with snapshots writes frames.bin and a self-contained viewer.html holding
// exactly those frames; fragsim movie makes an MP4 with ffmpeg, PNG frames without it,
// never overwrites a movie unasked, and tells how to make the frames when they are missing.
// A run with a rigid wall shows it in final.png, in the frames (and so the viewer and the
// movie) and in the VTK files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

// Through its folder, as in test_picture.cpp (cairo reaches the tests as a link dependency).
#include <cairo/cairo.h>

#include "fragsim/io/viewer.hpp"
#include "io/frames.hpp"
#include "run_cli.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using fragsim::testing::CliResult;
using fragsim::testing::run_cli;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Pixels of the colour 0xRRGGBB in a PNG file, -1 when it cannot be read.
long pixels_of_colour(const fs::path& png, std::uint32_t rgb) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  long n = -1;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    n = 0;
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        std::uint32_t px = 0;
        std::memcpy(&px, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
        n += (px & 0xffffffu) == rgb;
      }
  }
  cairo_surface_destroy(s);
  return n;
}

constexpr std::uint32_t kWallRgb = 0x4F555B;  // the band of a wall (src/io/picture.cpp kWall)

bool have_ffmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

class Viewer : public ::testing::Test {
 protected:
  /// One small run with snapshots, shared by the tests (about a second).
  static void SetUpTestSuite() {
    run_dir_ = new fs::path(fs::temp_directory_path() / ("fragsim_viewer_" + std::to_string(::getpid())));
    fs::remove_all(*run_dir_);
    const CliResult r = run_cli("run " + std::string(FRAGSIM_SOURCE_DIR) +
                                "/examples/reference.toml --set collision.R_A=3 --set run.snapshots=3 -q --out " +
                                run_dir_->string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*run_dir_);
    delete run_dir_;
  }
  void SetUp() override {
    dir_ = *run_dir_ / ("t_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  /// A copy of the run's frames in a folder of the test's own.
  fs::path copy_of_run(const std::string& name) {
    const fs::path d = dir_ / name;
    fs::create_directories(d);
    fs::copy_file(*run_dir_ / "frames.bin", d / "frames.bin");
    return d;
  }
  static fs::path* run_dir_;
  fs::path dir_;
};
fs::path* Viewer::run_dir_ = nullptr;

TEST_F(Viewer, RunWritesFramesOfEverySnapshotAndTheViewerHoldsThem) {
  const fs::path d = *run_dir_;
  ASSERT_TRUE(fs::exists(d / "frames.bin"));
  ASSERT_TRUE(fs::exists(d / "viewer.html"));
  const fragsim::Frames f = fragsim::read_frames(d / "frames.bin");
  // One frame per VTK file (the snapshots and the final state), in time order.
  std::size_t vtp = 0;
  for (const auto& e : fs::directory_iterator(d / "vtk"))  // the polygons' files (not beams_*.vtp)
    vtp += e.path().extension() == ".vtp" && e.path().filename().string().rfind("beams_", 0) != 0;
  EXPECT_EQ(f.frames.size(), vtp);
  ASSERT_GE(f.frames.size(), 3u);
  for (std::size_t k = 1; k < f.frames.size(); ++k) EXPECT_GT(f.frames[k].time, f.frames[k - 1].time);
  EXPECT_GT(f.polygons(), 20u);
  EXPECT_FALSE(f.energy.empty());
  EXPECT_EQ(f.energy.back().time, f.frames.back().time);  // the ledger runs to the end of the run
  EXPECT_THAT(f.meta.title, HasSubstr("R = 3 cm"));
  // The viewer embeds exactly this file, and loads nothing from elsewhere.
  const std::string html = slurp(d / "viewer.html");
  const std::string b64 = fragsim::base64_encode(slurp(d / "frames.bin"));
  EXPECT_NE(html.find(">" + b64 + "</script>"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find('@'), std::string::npos) << "a placeholder of the template was left";
}

TEST_F(Viewer, RunWithoutSnapshotsWritesNoFramesAndMovieSaysHowToMakeThem) {
  const fs::path d = dir_ / "plain";
  CliResult r = run_cli("run " + std::string(FRAGSIM_SOURCE_DIR) + "/examples/reference.toml --set collision.R_A=3 -q --out " +
                        d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "frames.bin"));
  EXPECT_FALSE(fs::exists(d / "viewer.html"));
  r = run_cli("movie " + d.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("frames.bin"));
  EXPECT_THAT(r.output, HasSubstr("--set run.snapshots="));
  EXPECT_FALSE(fs::exists(d / "movie.mp4"));
}

TEST_F(Viewer, MovieIsAnMp4OfEveryFrameAndIsNotOverwrittenUnasked) {
  if (!have_ffmpeg()) GTEST_SKIP() << "ffmpeg is not installed";
  const fs::path d = copy_of_run("mp4");
  CliResult r = run_cli("movie " + d.string() + " --width 321 --fps 8");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string mp4 = slurp(d / "movie.mp4");
  ASSERT_GT(mp4.size(), 1000u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
  EXPECT_THAT(r.output, HasSubstr("322 x"));  // the width rounded up to even
  if (std::system("command -v ffprobe >/dev/null 2>&1") == 0) {
    const fragsim::Frames f = fragsim::read_frames(d / "frames.bin");
    FILE* p = popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                     "stream=nb_read_frames,width,height,pix_fmt,codec_name -of default=nw=1 " +
                     (d / "movie.mp4").string())
                        .c_str(),
                    "r");
    ASSERT_NE(p, nullptr);
    std::string probe;
    char buf[512];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) probe.append(buf, n);
    pclose(p);
    EXPECT_THAT(probe, HasSubstr("codec_name=h264"));
    EXPECT_THAT(probe, HasSubstr("pix_fmt=yuv420p"));
    EXPECT_THAT(probe, HasSubstr("width=322"));
    EXPECT_THAT(probe, HasSubstr("nb_read_frames=" + std::to_string(f.frames.size())));
  }
  const auto before = fs::last_write_time(d / "movie.mp4");
  r = run_cli("movie " + d.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--force"));
  EXPECT_EQ(fs::last_write_time(d / "movie.mp4"), before);
  r = run_cli("movie " + d.string() + " --force --color speed -q");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(slurp(d / "movie.mp4"), mp4);  // by speed, another movie
}

TEST_F(Viewer, WithoutFfmpegTheMovieIsAFolderOfPngFrames) {
  const fs::path d = copy_of_run("png");
  const CliResult r = run_cli("movie " + d.string() + " --width 200", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ffmpeg was not found"));
  EXPECT_FALSE(fs::exists(d / "movie.mp4"));
  const fragsim::Frames f = fragsim::read_frames(d / "frames.bin");
  std::size_t png = 0;
  for (const auto& e : fs::directory_iterator(d / "movie_frames")) {
    png += e.path().extension() == ".png";
    EXPECT_EQ(slurp(e.path()).substr(1, 3), "PNG");
  }
  EXPECT_EQ(png, f.frames.size());
  // The first and the last frame differ (the discs moved).
  EXPECT_NE(slurp(d / "movie_frames" / "frame_00000.png"),
            slurp(d / "movie_frames" / ("frame_" + std::string(5 - std::to_string(png - 1).size(), '0') +
                                        std::to_string(png - 1) + ".png")));
}

TEST_F(Viewer, AWallRunShowsItsWallInThePicturesTheFramesAndTheVtkFiles) {
  const fs::path d = dir_ / "wall";
  CliResult r = run_cli("run " + std::string(FRAGSIM_SOURCE_DIR) +
                        "/examples/reference.toml --set setup.kind=wall --set collision.R_A=1.5 --set "
                        "collision.gap_rel=3 --set wall.alpha_deg=30 --set run.snapshots=1 -q --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // The frames hold the wall x > x_w of the set-up (normal -x), the same in every frame.
  const fragsim::Frames f = fragsim::read_frames(d / "frames.bin");
  ASSERT_EQ(f.walls.size(), 1u);
  EXPECT_EQ(f.walls[0][2], -1.0);
  EXPECT_EQ(f.walls[0][3], 0.0);
  EXPECT_GT(f.walls[0][0], 1.5);  // beyond the disc's rightmost vertex
  ASSERT_GE(f.frames.size(), 2u);
  EXPECT_EQ(fragsim::frame_snapshot(f, f.frames.size() - 1).walls, f.walls);
  // final.png shows it; so does every movie frame (PNG frames without ffmpeg), also the first,
  // where the wall is 3 cm from the disc: outside the view of the pieces (the movie's view
  // holds a little of each wall).
  EXPECT_GT(pixels_of_colour(d / "final.png", kWallRgb), 10000);
  r = run_cli("movie " + d.string() + " --width 320 -q", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::size_t k : {std::size_t{0}, f.frames.size() - 1}) {
    const std::string name = "frame_" + std::string(5 - std::to_string(k).size(), '0') + std::to_string(k) + ".png";
    EXPECT_GT(pixels_of_colour(d / "movie_frames" / name, kWallRgb), 1000) << name;
  }
  // The VTK files name it.
  EXPECT_NE(slurp(d / "vtk" / "final.vtp").find("Name=\"walls\""), std::string::npos);
  // The collision of the suite (no wall): none, in its frames or its movie.
  EXPECT_TRUE(fragsim::read_frames(*run_dir_ / "frames.bin").walls.empty());
  const fs::path c = copy_of_run("no_wall");
  r = run_cli("movie " + c.string() + " --width 320 -q", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(pixels_of_colour(c / "movie_frames" / "frame_00000.png", kWallRgb), 0);
}

TEST_F(Viewer, MovieRefusesBadOptionsNamingThem) {
  const fs::path d = copy_of_run("bad");
  CliResult r = run_cli("movie " + d.string() + " --color rainbow");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--color rainbow"));
  r = run_cli("movie " + d.string() + " --fps 0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--fps 0"));
  r = run_cli("movie " + (dir_ / "nothing_here").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("nothing_here"));
  EXPECT_FALSE(fs::exists(d / "movie.mp4"));
}

}  // namespace
