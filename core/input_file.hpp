// A user's input file read whole, with the errors a user can act on.
//
// Every reader of a config, a data file or a journal goes through ReadInputFile, so that a
// missing file, a folder given where a file belongs and an unreadable file are told apart and
// named with the file (a folder read as a stream looks like an empty file otherwise).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace rocklab::core {

// Throws InputError naming `path` when it is missing, a folder, not a regular file or cannot be
// read; `what` says what the file is for ("config file", "CSV file").
void CheckInputFile(const std::filesystem::path& path, std::string_view what);

// The bytes of `path`, after CheckInputFile.
std::string ReadInputFile(const std::filesystem::path& path, std::string_view what);

// A file mapped read-only for its reader's life (a 1e7-row record is 400 MB: neither copied nor
// read through a stream); after CheckInputFile, with the same errors.
class MappedInput {
 public:
  MappedInput(const std::filesystem::path& path, std::string_view what);
  MappedInput(const MappedInput&) = delete;
  MappedInput& operator=(const MappedInput&) = delete;
  ~MappedInput();
  std::string_view text() const { return {static_cast<const char*>(map_), size_}; }

 private:
  std::size_t size_ = 0;
  void* map_ = nullptr;
};

}  // namespace rocklab::core
