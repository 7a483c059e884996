// libFuzzer target: the frames file (frames.bin, src/io/frames.hpp), which `fragsim movie`
// reads from a folder a user names. Properties: decode_frames either throws
// std::runtime_error (a damaged or foreign file) or returns frames whose arrays have the
// sizes the header gives, whose re-encoding decodes to the same bytes, and which every
// reader of the frames (frame_snapshot, colour_slots) takes without reading out of bounds.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fragsim/io/viewer.hpp"
#include "io/frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fragsim::Frames f;
  try {
    f = fragsim::decode_frames(bytes, "fuzz input");
  } catch (const std::runtime_error&) {
    return 0;
  }
  const std::size_t P = f.polygons();
  if (f.vbeg.size() != P + 1 || f.vbeg.back() != f.ref_x.size() || f.ref_x.size() != f.ref_y.size()) std::abort();
  for (std::size_t k = 0; k < P; ++k) {
    if (f.vbeg[k] > f.vbeg[k + 1]) std::abort();
  }
  for (const auto& [i, j] : f.beam_pairs) {
    if (i >= P || j >= P) std::abort();
  }
  for (const fragsim::Frame& fr : f.frames) {
    if (fr.x.size() != P || fr.y.size() != P || fr.phi.size() != P || fr.speed.size() != P ||
        fr.fragment.size() != P || fr.beams.size() != (f.beam_pairs.size() + 7) / 8)
      std::abort();
  }
  // What the file says, it says again when written back.
  const std::string again = fragsim::encode_frames(f);
  if (fragsim::encode_frames(fragsim::decode_frames(again, "re-encoded")) != again) std::abort();
  for (std::size_t k = 0; k < f.frames.size(); ++k) {
    const fragsim::Snapshot s = fragsim::frame_snapshot(f, k);
    if (s.size() != P) std::abort();
  }
  const auto slots = fragsim::colour_slots(f);
  if (slots.size() != f.frames.size()) std::abort();
  return 0;
}
