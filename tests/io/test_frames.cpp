// The frames file (src/io/frames.*): a recorded run reads back as it was written, world
// vertices are rebuilt from the rigid shapes and the poses, broken beams stay broken, and a
// damaged file is refused with a message rather than misread. Walls go into the file (version
// 2) and come back out; a version 1 file (before walls) is still read.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fragsim/io/picture.hpp"
#include "fragsim/io/viewer.hpp"
#include "io/frames.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace fragsim {
namespace {

/// Two triangles and a square, posed at (x, y, phi) each, with the beams given.
Snapshot scene(double t, const std::array<std::array<double, 3>, 3>& pose,
               const std::vector<std::pair<std::uint32_t, std::uint32_t>>& beams,
               const std::vector<std::int32_t>& fragment) {
  const std::vector<std::vector<std::array<double, 2>>> shapes = {
      {{-0.5, -0.3}, {0.6, -0.2}, {-0.1, 0.5}},
      {{-0.4, -0.4}, {0.4, -0.4}, {0.4, 0.4}, {-0.4, 0.4}},
      {{-0.3, -0.4}, {0.5, 0.1}, {-0.2, 0.3}},
  };
  Snapshot s;
  s.time = t;
  s.vbeg.push_back(0);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const auto [x, y, phi] = pose[k];
    for (const auto& [rx, ry] : shapes[k]) {
      s.vx.push_back(x + std::cos(phi) * rx - std::sin(phi) * ry);
      s.vy.push_back(y + std::sin(phi) * rx + std::cos(phi) * ry);
    }
    s.vbeg.push_back(static_cast<std::uint32_t>(s.vx.size()));
    s.cx.push_back(x);
    s.cy.push_back(y);
    s.ux.push_back(3.0 * static_cast<double>(k) + t);
    s.uy.push_back(4.0 * static_cast<double>(k));
    s.omega.push_back(0.0);
    s.body.push_back(k < 2 ? 0 : 1);
  }
  s.fragment = fragment;
  s.beams = beams;
  return s;
}

TEST(Frames, RoundTripKeepsEveryFieldAndRebuildsTheVertices) {
  std::vector<Snapshot> shots = {
      scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {{0, 1}}, {0, 0, 1}),
      scene(1e-4, {{{0.1, 0.05, 0.3}, {1.1, -0.02, -0.7}, {2.8, 0.1, 2.9}}}, {{0, 1}}, {0, 0, 1}),
      scene(2e-4, {{{0.2, 0.1, 1.3}, {1.3, -0.1, -2.5}, {2.5, 0.2, -3.0}}}, {}, {1, 0, 2}),
  };
  FramesRecorder rec;
  for (const Snapshot& s : shots) rec.add(s);
  std::vector<EnergySample> energy(3);
  for (std::size_t i = 0; i < energy.size(); ++i) {
    EnergySample& e = energy[i];
    e.time = 1e-4 * static_cast<double>(i);
    e.K = 10.0 - static_cast<double>(i);
    e.U_beams = 0.5 * static_cast<double>(i);
    e.U_contacts = 0.25;
    e.E_R = 0.125 * static_cast<double>(i);
    e.E_diss = 0.1;
    e.E_diss_contact = 0.04;
    e.E_diss_relax = 0.06;
    e.E_0 = 10.5;
    e.broken = static_cast<std::uint32_t>(i);
  }
  const FramesMeta meta{"R = 1 cm, v0 = 2 cm/s", 1.0, 1.5, 2.0, 3e-5, "test"};
  const fs::path path = fs::temp_directory_path() / ("fragsim_frames_" + std::to_string(::getpid()) + ".bin");
  const std::string bytes = rec.encode(energy, meta);
  write_frames(path, bytes);
  const Frames f = read_frames(path);
  fs::remove(path);

  EXPECT_EQ(f.meta.title, meta.title);
  EXPECT_EQ(f.meta.R_B, 1.5);
  EXPECT_EQ(f.meta.wave_time, 3e-5);
  EXPECT_EQ(f.meta.code_version, "test");
  ASSERT_EQ(f.polygons(), 3u);
  EXPECT_EQ(f.body, (std::vector<std::uint8_t>{0, 0, 1}));
  EXPECT_EQ(f.vbeg, shots[0].vbeg);
  ASSERT_EQ(f.beam_pairs.size(), 1u);
  EXPECT_EQ(f.beam_pairs[0], (std::pair<std::uint32_t, std::uint32_t>{0, 1}));
  ASSERT_EQ(f.frames.size(), 3u);
  EXPECT_TRUE(f.frames[1].beam_intact(0));
  EXPECT_FALSE(f.frames[2].beam_intact(0));  // the beam broke between frames 1 and 2
  EXPECT_EQ(f.frames[2].fragment, (std::vector<std::int32_t>{1, 0, 2}));
  ASSERT_EQ(f.energy.size(), 3u);
  EXPECT_EQ(f.energy[2].U_beams, 1.0);
  EXPECT_EQ(f.energy[2].E_diss_relax, 0.06);
  EXPECT_EQ(f.energy[2].broken, 2u);
  EXPECT_DOUBLE_EQ(f.energy[2].error(), energy[2].error());
  // The encoder writes every field: encoding what was read gives the same bytes.
  EXPECT_EQ(encode_frames(f), bytes);

  for (std::size_t k = 0; k < shots.size(); ++k) {
    const Snapshot s = frame_snapshot(f, k);
    EXPECT_EQ(s.time, shots[k].time);
    ASSERT_EQ(s.vx.size(), shots[k].vx.size());
    for (std::size_t v = 0; v < s.vx.size(); ++v) {
      EXPECT_NEAR(s.vx[v], shots[k].vx[v], 1e-6) << "frame " << k << " vertex " << v;
      EXPECT_NEAR(s.vy[v], shots[k].vy[v], 1e-6) << "frame " << k << " vertex " << v;
    }
    for (std::size_t p = 0; p < 3; ++p)
      EXPECT_NEAR(s.ux[p], std::hypot(shots[k].ux[p], shots[k].uy[p]), 1e-5);  // the speed
    EXPECT_EQ(s.beams, shots[k].beams);
  }
  EXPECT_EQ(frame_snapshot(f, 0).fragment_size, (std::vector<std::uint32_t>{2, 1}));
  EXPECT_EQ(frame_snapshot(f, 2).fragment_size, (std::vector<std::uint32_t>{1, 1, 1}));
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A version 2 frames file without walls as version 1 wrote it: no wall count, 40-byte header.
std::string as_version_1(const std::string& v2) {
  EXPECT_EQ(v2[8], 2);
  EXPECT_EQ(v2.substr(40, 8), std::string(8, '\0'));  // no walls
  std::string v1 = v2.substr(0, 40) + v2.substr(48);
  v1[8] = 1;
  return v1;
}

TEST(Frames, RoundTripKeepsTheWalls) {
  const std::vector<std::array<double, 4>> walls = {{4.25, -1.0 / 3.0, -1.0, 0.0}, {0.0, -2.0, 0.6, 0.8}};
  FramesRecorder rec;
  for (double t : {0.0, 1e-4}) {
    Snapshot s = scene(t, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {{0, 1}}, {0, 0, 1});
    s.walls = walls;
    rec.add(s);
  }
  EXPECT_EQ(rec.frames().walls, walls);
  const std::string bytes = rec.encode({EnergySample{}}, FramesMeta{});
  EXPECT_EQ(bytes.substr(0, 12), std::string("FSFRAMES\x02\0\0\0", 12));  // version 2
  EXPECT_EQ(bytes[40], 2);  // the wall count
  const Frames f = decode_frames(bytes, "walls.bin");
  EXPECT_EQ(f.walls, walls);  // bit for bit (f64)
  for (std::size_t k = 0; k < f.frames.size(); ++k) EXPECT_EQ(frame_snapshot(f, k).walls, walls);
  EXPECT_EQ(encode_frames(f), bytes);
  // Without walls: none come back.
  FramesRecorder plain;
  plain.add(scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {}, {0, 1, 2}));
  EXPECT_TRUE(decode_frames(plain.encode({}, FramesMeta{}), "plain").walls.empty());
}

TEST(Frames, AVersion1FileIsStillRead) {
  // A file of the version 1 writer (the fuzz seed of a small run, fuzz/corpus/frames) ...
  const std::string old = slurp(fs::path(FRAGSIM_SOURCE_DIR) / "fuzz/corpus/frames/small_run.bin");
  ASSERT_GT(old.size(), 48u);
  ASSERT_EQ(old[8], 1);
  const Frames f = decode_frames(old, "small_run.bin");
  EXPECT_TRUE(f.walls.empty());
  EXPECT_EQ(f.polygons(), 15u);
  EXPECT_EQ(f.frames.size(), 7u);
  EXPECT_FALSE(f.meta.title.empty());
  // ... is written again as version 2, which reads back to the same frames.
  const std::string v2 = encode_frames(f);
  EXPECT_EQ(v2[8], 2);
  EXPECT_EQ(v2.size(), old.size() + 8);  // the wall count and its zero word
  EXPECT_EQ(as_version_1(v2), old);
  EXPECT_EQ(encode_frames(decode_frames(v2, "v2")), v2);
  // And a version 1 file made from a version 2 one reads as the same frames.
  FramesRecorder rec;
  rec.add(scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {{0, 1}, {1, 2}}, {0, 0, 1}));
  rec.add(scene(1e-4, {{{0.1, 0, 0.2}, {1, 0.1, 0}, {3, 0, -1}}}, {{1, 2}}, {0, 1, 2}));
  const std::string now = rec.encode({EnergySample{}, EnergySample{}}, FramesMeta{"t", 1, 1, 2, 3, "v"});
  EXPECT_EQ(encode_frames(decode_frames(as_version_1(now), "v1")), now);
  // The seed of the version 2 writer with a wall (a small run of setup.kind = "wall").
  const Frames w = decode_frames(slurp(fs::path(FRAGSIM_SOURCE_DIR) / "fuzz/corpus/frames/small_wall_run_v2.bin"), "seed");
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_EQ(w.walls[0][2], -1.0);  // the wall x > x_w, normal -x
  EXPECT_EQ(w.walls[0][3], 0.0);
}

TEST(Frames, DamagedWallsAreRefused) {
  FramesRecorder rec;
  Snapshot s = scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {}, {0, 1, 2});
  s.walls = {{4.0, 0.0, -1.0, 0.0}};
  rec.add(s);
  const Frames good = decode_frames(rec.encode({EnergySample{}}, FramesMeta{}), "good");
  for (const std::array<double, 4>& bad : {std::array<double, 4>{4.0, 0.0, 0.0, 0.0},
                                          std::array<double, 4>{NAN, 0.0, -1.0, 0.0},
                                          std::array<double, 4>{4.0, 0.0, -INFINITY, 0.0}}) {
    Frames f = good;
    f.walls = {bad};
    try {
      decode_frames(encode_frames(f), "walls.bin");
      ADD_FAILURE() << "the wall " << bad[0] << " " << bad[1] << " " << bad[2] << " " << bad[3] << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("walls.bin"));
      EXPECT_THAT(e.what(), HasSubstr("wall"));
    }
  }
  const std::string bytes = encode_frames(good);
  std::string bad = bytes;
  bad[40] = 100;  // more walls than the file holds
  EXPECT_THROW(decode_frames(bad, "count"), std::runtime_error);
  bad = bytes;
  bad[44] = 1;  // the word after the count
  EXPECT_THROW(decode_frames(bad, "reserved"), std::runtime_error);
  bad = bytes;
  bad[8] = 3;  // a later version
  try {
    decode_frames(bad, "v3");
    ADD_FAILURE() << "version 3 was read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("version 3"));
    EXPECT_THAT(e.what(), HasSubstr("versions 1 to 2"));
  }
  bad = bytes;
  bad[8] = 0;
  EXPECT_THROW(decode_frames(bad, "v0"), std::runtime_error);
}

TEST(Frames, TheViewHoldsTheWallLineAndABandOfTheWall) {
  const std::array<double, 4> box{0, 0, 3, 2};
  EXPECT_EQ(view_with_walls(box, {}), box);
  // A wall x > 5: its foot (5, 1); the box [0, 5] x [0, 2], 5 cm wide; 0.25 cm into the wall.
  EXPECT_EQ(view_with_walls(box, {{5, -7, -2, 0}}), (std::array<double, 4>{0, 0, 5.25, 2}));
  // A wall through the box changes only by the band.
  const auto through = view_with_walls(box, {{1.5, 0, 0, 1}});  // the wall y < 0, its foot (1.5, 0)
  EXPECT_EQ(through[0], 0);
  EXPECT_DOUBLE_EQ(through[1], -0.05 * 3);
  EXPECT_EQ(through[2], 3);
  EXPECT_EQ(through[3], 2);
  // A tilted wall x + y < -1: the foot of the centre (1.5, 1) is (-0.25, -0.75), the box
  // [-0.25, 3] x [-0.75, 2], and the band 0.05 * 3.25 cm deep along -(1, 1) / sqrt 2.
  const auto tilted = view_with_walls(box, {{-1, 0, 1, 1}});
  EXPECT_NEAR(tilted[0], -0.25 - 0.05 * 3.25 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(tilted[1], -0.75 - 0.05 * 3.25 * std::sqrt(0.5), 1e-12);
  EXPECT_EQ(tilted[2], 3);
  EXPECT_EQ(tilted[3], 2);
  // Walls that are not lines are left out; a wall too far to show leaves the box; an empty
  // box stays empty.
  EXPECT_EQ(view_with_walls(box, {{0, 0, 0, 0}, {NAN, 0, 1, 0}}), box);
  EXPECT_EQ(view_with_walls(box, {{1e308, 0, -1, 0}, {-1e308, 0, 1, 0}}), box);
  const std::array<double, 4> empty{1, 1, 0, 0};
  EXPECT_EQ(view_with_walls(empty, {{5, 0, -1, 0}}), empty);
}

TEST(Frames, ASnapshotOfOtherPolygonsIsRefused) {
  FramesRecorder rec;
  rec.add(scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {}, {0, 1, 2}));
  Snapshot s = scene(1.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {}, {0, 1, 2});
  s.vbeg.pop_back();
  s.cx.pop_back();
  s.cy.pop_back();
  EXPECT_THROW(rec.add(s), std::invalid_argument);
}

TEST(Frames, DamagedFilesAreRefusedWithAMessage) {
  FramesRecorder rec;
  rec.add(scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {{0, 1}, {1, 2}}, {0, 0, 0}));
  const std::string good = rec.encode({EnergySample{}}, FramesMeta{});
  EXPECT_NO_THROW(decode_frames(good, "good"));
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, std::size_t{40}, good.size() / 2, good.size() - 1}) {
    try {
      decode_frames(std::string_view(good).substr(0, cut), "cut.bin");
      ADD_FAILURE() << "a file cut at " << cut << " bytes was read";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("cut.bin"));
      EXPECT_THAT(e.what(), HasSubstr("run.snapshots"));
    }
  }
  std::string bad = good;
  bad[0] = 'X';
  EXPECT_THROW(decode_frames(bad, "magic"), std::runtime_error);
  bad = good;
  bad[8] = 9;  // version 9
  try {
    decode_frames(bad, "v9");
    ADD_FAILURE() << "version 9 was read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("version 9"));
  }
  EXPECT_THROW(decode_frames(good + std::string(8, '\0'), "long"), std::runtime_error);
  EXPECT_THROW(read_frames("/nonexistent/frames.bin"), std::runtime_error);
}

TEST(Frames, AFragmentIdBeyondThePolygonsIsRefused) {
  // fuzz/fuzz_frames.cpp found it: an id of 2^30 in a damaged file made frame_snapshot
  // size its fragment table by it (4 GiB) before anything else went wrong.
  FramesRecorder rec;
  rec.add(scene(0.0, {{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}}, {{0, 1}, {1, 2}}, {0, 0, 0}));
  Frames f = decode_frames(rec.encode({EnergySample{}}, FramesMeta{}), "good");
  for (const std::int32_t id : {std::int32_t{3}, std::int32_t{1} << 30, std::int32_t{-2}}) {
    Frames bad = f;
    bad.frames[0].fragment[1] = id;
    try {
      decode_frames(encode_frames(bad), "ids.bin");
      ADD_FAILURE() << "fragment id " << id << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("fragment id " + std::to_string(id)));
    }
  }
  f.frames[0].fragment = {2, -1, 0};  // the largest id allowed, and "none"
  EXPECT_NO_THROW(decode_frames(encode_frames(f), "edge.bin"));
}

/// Frames of P unit squares in a row (never moving), one frame per list of fragment ids.
Frames row_of_squares(const std::vector<std::uint8_t>& body, const std::vector<std::vector<std::int32_t>>& ids) {
  Frames f;
  f.body = body;
  f.vbeg.push_back(0);
  for (std::size_t k = 0; k < body.size(); ++k) {
    for (const auto& [x, y] : {std::pair{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) {
      f.ref_x.push_back(x);
      f.ref_y.push_back(y);
    }
    f.vbeg.push_back(static_cast<std::uint32_t>(f.ref_x.size()));
  }
  for (std::size_t t = 0; t < ids.size(); ++t) {
    Frame fr;
    fr.time = 1e-4 * static_cast<double>(t);
    for (std::size_t k = 0; k < body.size(); ++k) {
      fr.x.push_back(1.5f * static_cast<float>(k));
      fr.y.push_back(0.0f);
      fr.phi.push_back(0.0f);
      fr.speed.push_back(0.0f);
    }
    fr.fragment = ids[t];
    f.frames.push_back(std::move(fr));
  }
  return f;
}

TEST(Frames, ColourSlotsFollowTheFragmentsNotTheirMassRanks) {
  // Polygons 0-4 are disc B, 5-9 disc A (body 0), each one fragment of equal mass.
  const std::vector<std::uint8_t> body = {1, 1, 1, 1, 1, 0, 0, 0, 0, 0};
  const Frames f = row_of_squares(body, {
      {0, 0, 0, 0, 0, 1, 1, 1, 1, 1},     // 0: A is rank 1 (a tie in mass), B rank 0
      {1, 1, 1, 1, 1, 0, 0, 0, 0, 0},     // 1: the ranks swap
      {3, 3, 1, 1, 1, 0, 0, 0, 0, 0},     // 2: B splits: {0, 1} and the larger {2, 3, 4}
      {2, 2, 0, 0, 0, 1, 1, 3, 3, 4},     // 3: A splits: {5, 6}, {7, 8} (a tie in size), {9}
      {4, 4, 2, 2, 2, 1, 1, 0, 0, 3},     // 4: the ranks shuffle, nothing splits
      {4, 4, 2, 2, -1, 1, 1, 0, 0, 3},    // 5: polygon 4 has no fragment
      {4, 4, 2, 2, 5, 1, 1, 0, 0, 3},     // 6: ... and is back as a fragment of its own
  });
  const std::vector<std::vector<std::int32_t>> slots = colour_slots(f);
  ASSERT_EQ(slots.size(), 7u);
  // Frame 0 by body, then lowest polygon: A (body 0) slot 0, B slot 1, whatever the ranks.
  EXPECT_EQ(slots[0], (std::vector<std::int32_t>{1, 1, 1, 1, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(slots[1], slots[0]);  // a swap of ranks keeps the slots
  // The larger child keeps its parent's slot even without the parent's lowest polygon.
  EXPECT_EQ(slots[2], (std::vector<std::int32_t>{2, 2, 1, 1, 1, 0, 0, 0, 0, 0}));
  // Of equal children the one with the lowest polygon keeps the slot; new slots go in the
  // order of the fragments' lowest polygons.
  EXPECT_EQ(slots[3], (std::vector<std::int32_t>{2, 2, 1, 1, 1, 0, 0, 3, 3, 4}));
  EXPECT_EQ(slots[4], slots[3]);
  EXPECT_EQ(slots[5], (std::vector<std::int32_t>{2, 2, 1, 1, -1, 0, 0, 3, 3, 4}));
  EXPECT_EQ(slots[6], (std::vector<std::int32_t>{2, 2, 1, 1, 5, 0, 0, 3, 3, 4}));

  // Initial slots do not depend on the order of the ids (ties in mass).
  const Frames g = row_of_squares(body, {{1, 1, 1, 1, 1, 0, 0, 0, 0, 0}});
  EXPECT_EQ(colour_slots(g)[0], slots[0]);
  EXPECT_TRUE(colour_slots(Frames{}).empty());
}

TEST(Frames, EachDiscsColourGoesToItsLargestFragment) {
  // Polygons 0-9 are disc A, 10-13 disc B. The colour of a disc (slot 0 for A, 1 for B) follows
  // its largest fragment, also when the heir of its slot (the larger child at each split) is no
  // longer the largest: a picture of the last frame alone gives the discs the same colours.
  const std::vector<std::uint8_t> body = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1};
  const Frames f = row_of_squares(body, {
      {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1},  // 0: two intact discs
      {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2},  // 1: A splits 6 + 4; the 6 keep slot 0
      {2, 2, 2, 3, 3, 3, 1, 1, 1, 1, 0, 0, 0, 0},  // 2: the 6 split 3 + 3: the 4 are A's largest now
  });
  const auto slots = colour_slots(f);
  ASSERT_EQ(slots.size(), 3u);
  EXPECT_EQ(slots[0], (std::vector<std::int32_t>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(slots[1], (std::vector<std::int32_t>{0, 0, 0, 0, 0, 0, 2, 2, 2, 2, 1, 1, 1, 1}));
  // The heir of slot 0 (polygons 0-2, the first of two equal children) gives it to the 4 and
  // takes their slot 2; the other child gets the next new slot, 3.
  EXPECT_EQ(slots[2], (std::vector<std::int32_t>{2, 2, 2, 3, 3, 3, 0, 0, 0, 0, 1, 1, 1, 1}));
  // Frame 2 alone (a final.png): the largest of A slot 0, of B slot 1, then the others by lowest polygon.
  Frames last = row_of_squares(body, {{2, 2, 2, 3, 3, 3, 1, 1, 1, 1, 0, 0, 0, 0}});
  EXPECT_EQ(colour_slots(last)[0], (std::vector<std::int32_t>{2, 2, 2, 3, 3, 3, 0, 0, 0, 0, 1, 1, 1, 1}));
  // One disc only (a wall or an explosion): slot 1 stays unused, so no piece takes disc B's colour.
  const Frames one = row_of_squares({0, 0, 0, 0}, {{0, 0, 0, 0}, {0, 0, 1, 1}});
  EXPECT_EQ(colour_slots(one)[1], (std::vector<std::int32_t>{0, 0, 2, 2}));
}

TEST(Frames, PicturesColourTheDiscsAlikeWhicheverIsHeavier) {
  // Two fragments of two squares each swap mass ranks. A single picture (final.png) colours
  // each disc's largest fragment with the disc's colour, whatever the ranks, so frame 1 looks
  // like frame 0, as it does coloured by the slots of the run's history (the movie).
  const Frames f = row_of_squares({0, 0, 1, 1}, {{0, 0, 1, 1}, {1, 1, 0, 0}});
  const auto slots = colour_slots(f);
  PictureOptions opt;
  opt.width_px = 240;
  const PictureImage rank0 = render_picture(frame_snapshot(f, 0), opt);
  const PictureImage rank1 = render_picture(frame_snapshot(f, 1), opt);
  EXPECT_EQ(rank1.pixels, rank0.pixels);  // disc A blue, disc B orange in both
  opt.color_slot = slots[0];
  EXPECT_EQ(render_picture(frame_snapshot(f, 0), opt).pixels, rank0.pixels);
  opt.color_slot = slots[1];
  EXPECT_EQ(render_picture(frame_snapshot(f, 1), opt).pixels, rank0.pixels);
  // And the colour of disc A (polygons 0, 1) is the palette's first, blue #4E79A7; of B orange.
  PictureOptions svg;
  svg.width_px = 240;
  const fs::path dir = fs::temp_directory_path() / ("fragsim_disc_colours_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_picture_svg(frame_snapshot(f, 1), dir / "p.svg", svg);
  std::ifstream in(dir / "p.svg");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove_all(dir);
  // Cairo writes fill colours as rgb(r%, g%, b%): 0x4E79A7 = (30.6%, 47.5%, 65.5%), 0xF28E2B = (94.9%, 55.7%, 16.9%).
  const std::size_t blue = text.find("rgb(30.588235%,47.45098%,65.490196%)");
  const std::size_t orange = text.find("rgb(94.901961%,55.686275%,16.862745%)");
  ASSERT_NE(blue, std::string::npos) << text.substr(0, 2000);
  ASSERT_NE(orange, std::string::npos);
  EXPECT_LT(blue, orange);  // polygons are filled in index order: A's first
}

TEST(Frames, Base64MatchesRfc4648) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

}  // namespace
}  // namespace fragsim
