#include "core/input_file.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rocklab::core {

void CheckInputFile(const std::filesystem::path& path, std::string_view what) {
  const Location where{path.string(), 0, 0, {}};
  if (path.empty()) throw InputError(Error{where, fmt::format("no {} named", what), "a file name"});
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(Error{where, fmt::format("cannot open {}: no such file", what), "an existing file"});
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(Error{where, fmt::format("the {} is a folder", what), "a file (not a folder)"});
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(Error{where, fmt::format("the {} is not a regular file", what), "a plain file"});
  }
}

std::string ReadInputFile(const std::filesystem::path& path, std::string_view what) {
  CheckInputFile(path, what);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) {
    throw InputError(Error{Location{path.string(), 0, 0, {}}, fmt::format("cannot read {}", what),
                           "a readable file"});
  }
  return text.str();
}

}  // namespace rocklab::core
