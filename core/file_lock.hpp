// An advisory lock that the kernel releases when its process dies.
//
// FileLock::TryAcquire takes an exclusive flock(2) on a lock file (created if missing) and writes
// the holder's pid into it; a second process asking for the same lock is refused at once and
// told the holder's pid. The lock file is removed when the lock is released; a lock taken on a
// file that another holder removed meanwhile is retaken on the new file, so two processes never
// both believe they hold it. A process killed with the lock leaves the file, unlocked, for the
// next one to take.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace rocklab::core {

class FileLock {
 public:
  // The lock, or nullopt when another process holds it (`holder` then says which, if known).
  // RuntimeFailure when the lock file cannot be created.
  static std::optional<FileLock> TryAcquire(const std::filesystem::path& path,
                                            std::string* holder = nullptr);

  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&&) = delete;
  FileLock(const FileLock&) = delete;
  ~FileLock();

 private:
  FileLock(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::filesystem::path path_;
  int fd_ = -1;
};

// The lock of a folder that a run writes: ".NAME.lock" beside it.
std::filesystem::path FolderLockPath(const std::filesystem::path& folder);

}  // namespace rocklab::core
