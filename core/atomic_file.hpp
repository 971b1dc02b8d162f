// Files that appear whole or not at all.
//
// AtomicFile gives a temporary path beside the target (same folder, so the final rename is
// atomic on POSIX file systems); whatever writes the file (an ofstream, HDF5, gnuplot) writes
// there, and Commit renames it to the target. An AtomicFile destroyed without Commit (an
// exception, an early return) removes its temporary file; a process killed mid-write leaves
// only a hidden ".name.partial-PID-N" file, never a file under the target name.
#pragma once

#include <filesystem>
#include <string_view>

namespace rocklab::core {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // Renames the temporary file to the target; RuntimeFailure when the file is missing or the
  // rename fails.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// Writes `content` to `path` through an AtomicFile; RuntimeFailure naming the path on error.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

// A hidden sibling name for work in progress: "dir/.name.partial-<pid>-<n>".
std::filesystem::path PartialName(const std::filesystem::path& target);

}  // namespace rocklab::core
