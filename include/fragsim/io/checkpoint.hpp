#pragma once
// A run's checkpoint file (fragsim run, run.checkpoint_every; docs/OUTPUTS.md): the run's state
// (Simulation's image), what the command has written so far (the snapshots' files and the
// frames recorder), and what it belongs to (the code version and the configuration's text).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fragsim/io/vtk.hpp"

namespace fragsim {

struct RunCheckpoint {
  std::string code_version;     ///< code_version() of the build that wrote it
  std::string config_toml;      ///< the run's configuration, as in its folder's config.toml
  std::string run_image;        ///< RunHooks::on_checkpoint's image
  std::uint64_t snapshots = 0;  ///< numbered snapshots written so far
  std::vector<PvdEntry> vtk_files;  ///< states.pvd's entries so far
  std::string frames_image;     ///< FramesRecorder::state()
};

/// Writes the checkpoint atomically (whole or not at all). Throws std::runtime_error naming the path.
void write_checkpoint(const std::filesystem::path& path, const RunCheckpoint& c);
/// Reads a checkpoint. Throws std::runtime_error naming the path and what is wrong.
RunCheckpoint read_checkpoint(const std::filesystem::path& path);
/// Writes a run's configuration to DIR/config.toml atomically (what fragsim run --resume DIR reads).
void write_run_config(const std::filesystem::path& dir, const std::string& toml);
/// Removes the temporary files (NAME.tmp-PID) that a killed run's atomic writes left in DIR
/// and its subfolders; returns how many.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

}  // namespace fragsim
