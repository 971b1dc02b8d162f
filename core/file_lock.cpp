#include "core/file_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace rocklab::core {

namespace {

std::string ReadHolder(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string pid = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "another rocklab process" : fmt::format("rocklab process {}", pid);
}

// True when `fd` is still the file at `path` (no holder removed it between open and flock).
bool StillLinked(int fd, const std::filesystem::path& path) {
  struct stat held {
  }, named{};
  if (::fstat(fd, &held) != 0 || ::stat(path.c_str(), &named) != 0) return false;
  return held.st_dev == named.st_dev && held.st_ino == named.st_ino;
}

}  // namespace

std::optional<FileLock> FileLock::TryAcquire(const std::filesystem::path& path,
                                             std::string* holder) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw RuntimeFailure(
          fmt::format("cannot create the lock file {}: {}", path.string(), std::strerror(errno)));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      if (holder != nullptr) *holder = ReadHolder(fd);
      ::close(fd);
      return std::nullopt;
    }
    if (!StillLinked(fd, path)) {
      ::close(fd);
      continue;
    }
    const std::string pid = fmt::format("{}\n", ::getpid());
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      ::close(fd);
      throw RuntimeFailure(fmt::format("cannot write the lock file {}", path.string()));
    }
    return FileLock(path, fd);
  }
  throw RuntimeFailure(
      fmt::format("cannot take the lock {}: it keeps being replaced", path.string()));
}

FileLock::FileLock(FileLock&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

std::filesystem::path FolderLockPath(const std::filesystem::path& folder) {
  const std::filesystem::path f = folder.lexically_normal();
  std::filesystem::path name = f.filename();
  std::filesystem::path parent = f.parent_path();
  if (name.empty()) {  // "dir/"
    name = f.parent_path().filename();
    parent = f.parent_path().parent_path();
  }
  return parent / fmt::format(".{}.lock", name.string());
}

}  // namespace rocklab::core
