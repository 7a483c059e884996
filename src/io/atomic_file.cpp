#include "io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fragsim {

namespace {

std::filesystem::path temp_name(const std::filesystem::path& path) {
  std::filesystem::path t = path;
  t += ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  return t;
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path, std::ios::openmode mode)
    : path_(std::move(path)), tmp_(temp_name(path_)) {
  errno = 0;
  out_.open(tmp_, mode | std::ios::out | std::ios::trunc);
  if (!out_) {
    const std::string why = errno != 0 ? std::strerror(errno) : "cannot open the file";
    throw std::runtime_error("cannot write " + path_.string() + " (" + why +
                             "): check that the folder exists and is writable");
  }
}

AtomicFile::~AtomicFile() {
  if (done_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok || !out_) {
      std::error_code sec;
      const auto space = std::filesystem::space(path_.parent_path().empty() ? "." : path_.parent_path(), sec);
      const std::string why = !sec && space.available < (std::uintmax_t{1} << 20)
                                  ? "the disk is full (" + std::to_string(space.available / 1024) +
                                        " KiB free): free space and run the command again"
                                  : "disk full?";
      throw std::runtime_error("writing " + path_.string() + " failed (" + why + "); the previous file, if any, is kept");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot move the new " + path_.string() + " into place: " + ec.message());
  done_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path, std::ios::binary);
  f.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  f.commit();
}

}  // namespace fragsim
