#pragma once
// Output files that are never half written: each is written under a temporary name in its
// own folder and renamed into place once complete. A run or study killed at any moment
// leaves either the previous file (or none) or the complete new one, never a torn one.
// (A rename within a folder is atomic on POSIX file systems. The data are not fsync'ed:
// this protects against a killed process, not against a power cut.)
#include <filesystem>
#include <fstream>
#include <string>

namespace fragsim {

class AtomicFile {
 public:
  /// Opens `path`'s temporary sibling for writing; throws std::runtime_error naming the
  /// path when the folder is missing or not writable.
  explicit AtomicFile(std::filesystem::path path, std::ios::openmode mode = std::ios::out);
  /// Without commit(), the temporary is removed and `path` is left as it was.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// The temporary's path, for writers that open files themselves (Cairo): close the
  /// stream() first with release_stream().
  [[nodiscard]] const std::filesystem::path& temp_path() const { return tmp_; }
  void release_stream() { out_.close(); }
  /// Flushes and closes the file, checks that every byte was written (a full disk gives a
  /// std::runtime_error that says so) and renames it to `path`.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  bool done_ = false;
};

/// `text` written to `path` through an AtomicFile.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace fragsim
