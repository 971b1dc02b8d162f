#include "core/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/error.hpp"

namespace rocklab::core {

std::filesystem::path PartialName(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::string name = target.filename().string();
  return target.parent_path() /
         fmt::format(".{}.partial-{}-{}", name, static_cast<long>(::getpid()), counter++);
}

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(PartialName(target_)) {}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicFile::Commit() {
  ROCKLAB_CHECK(!committed_, "AtomicFile committed twice");
  if (!std::filesystem::exists(temp_)) {
    throw RuntimeFailure(fmt::format("{}: nothing was written to its temporary file {}",
                                     target_.string(), temp_.string()));
  }
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    throw RuntimeFailure(
        fmt::format("cannot rename {} to {}: {}", temp_.string(), target_.string(), ec.message()));
  }
  committed_ = true;
}

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (f == nullptr) {
    throw RuntimeFailure(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
  }
  const std::size_t written = std::fwrite(content.data(), 1, content.size(), f);
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (written != content.size() || !flushed || !closed) {
    throw RuntimeFailure(fmt::format("cannot write {}: {}", path.string(), std::strerror(saved)));
  }
  file.Commit();
}

}  // namespace rocklab::core
