#include "fragsim/io/checkpoint.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "base/blob.hpp"
#include "io/atomic_file.hpp"

namespace fragsim {
namespace {
const std::string kMagic = "fragsim checkpoint file 1";
}  // namespace

void write_checkpoint(const std::filesystem::path& path, const RunCheckpoint& c) {
  BlobWriter b;
  b.str(kMagic);
  b.str(c.code_version);
  b.str(c.config_toml);
  b.str(c.run_image);
  b.pod(c.snapshots);
  b.pod(static_cast<std::uint64_t>(c.vtk_files.size()));
  for (const PvdEntry& e : c.vtk_files) {
    b.pod(e.time);
    b.pod(e.part);
    b.str(e.file);
  }
  b.str(c.frames_image);
  try {
    write_file_atomically(path, b.bytes());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot write the checkpoint '" + path.string() + "': " + e.what());
  }
}

RunCheckpoint read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the checkpoint '" + path.string() + "'");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  RunCheckpoint c;
  try {
    BlobReader b(bytes);
    if (b.str() != kMagic) throw std::runtime_error("it is not a fragsim checkpoint");
    c.code_version = b.str();
    c.config_toml = b.str();
    c.run_image = b.str();
    b.pod(c.snapshots);
    const auto n = b.pod<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      PvdEntry e;
      b.pod(e.time);
      b.pod(e.part);
      e.file = b.str();
      c.vtk_files.push_back(std::move(e));
    }
    c.frames_image = b.str();
    if (!b.done()) throw std::runtime_error("it has bytes after its end");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("the checkpoint '" + path.string() + "' cannot be used: " + e.what());
  }
  return c;
}

void write_run_config(const std::filesystem::path& dir, const std::string& toml) {
  try {
    write_file_atomically(dir / "config.toml", toml);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot write '" + (dir / "config.toml").string() + "': " + e.what());
  }
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t p = name.rfind(".tmp-");
    if (p != std::string::npos && p + 5 < name.size() &&
        name.find_first_not_of("0123456789", p + 5) == std::string::npos && it->is_regular_file(ec))
      stale.push_back(it->path());
  }
  for (const auto& p : stale) n += std::filesystem::remove(p, ec) ? 1 : 0;
  return n;
}

}  // namespace fragsim
