#include "core/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <unistd.h>

#include <fstream>
#include <system_error>

#include "core/error.hpp"

namespace rocklab::core {

void CheckInputFile(const std::filesystem::path& path, std::string_view what) {
  const Location where{path.string(), 0, 0, {}};
  if (path.empty()) throw InputError(Error{where, fmt::format("no {} named", what), "a file name"});
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(
        Error{where, fmt::format("cannot open {}: no such file", what), "an existing file"});
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(
        Error{where, fmt::format("the {} is a folder", what), "a file (not a folder)"});
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(
        Error{where, fmt::format("the {} is not a regular file", what), "a plain file"});
  }
}

std::string ReadInputFile(const std::filesystem::path& path, std::string_view what) {
  CheckInputFile(path, what);
  const auto fail = [&] {
    return InputError(Error{Location{path.string(), 0, 0, {}}, fmt::format("cannot read {}", what),
                            "a readable file"});
  };
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw fail();
  // Read in one piece into a string of the file's size (a 1e7-row record is 400 MB).
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) throw fail();
  return text;
}

MappedInput::MappedInput(const std::filesystem::path& path, std::string_view what) {
  CheckInputFile(path, what);
  std::error_code ec;
  size_ = static_cast<std::size_t>(std::filesystem::file_size(path, ec));
  const int fd = ec ? -1 : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(Error{Location{path.string(), 0, 0, {}}, fmt::format("cannot read {}", what),
                           "a readable file"});
  }
  if (size_ > 0) {
    map_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map_ == MAP_FAILED) map_ = nullptr;
    if (map_ != nullptr) ::madvise(map_, size_, MADV_SEQUENTIAL);
  }
  ::close(fd);
  if (size_ > 0 && map_ == nullptr) {
    throw InputError(Error{Location{path.string(), 0, 0, {}}, fmt::format("cannot map {}", what),
                           "a readable file"});
  }
}

MappedInput::~MappedInput() {
  if (map_ != nullptr) ::munmap(map_, size_);
}

}  // namespace rocklab::core
