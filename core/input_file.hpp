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

}  // namespace rocklab::core
