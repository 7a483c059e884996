#pragma once
// Snapshots as VTK XML PolyData (.vtp, ASCII) and a ParaView collection (.pvd).
// Cell data: fragment id, body, velocity (3-vector), angular velocity.
#include <filesystem>
#include <utility>
#include <vector>

#include "fragsim/snapshot.hpp"

namespace fragsim {

void write_vtp(const Snapshot& s, const std::filesystem::path& path);
/// `entries`: (time in s, file name relative to the .pvd's folder).
void write_pvd(const std::vector<std::pair<double, std::string>>& entries, const std::filesystem::path& path);

}  // namespace fragsim
