#include "core/input_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

std::string Message(const std::filesystem::path& path) {
  try {
    ReadInputFile(path, "config file");
  } catch (const InputError& e) {
    return e.errors()[0].ToString();
  }
  return "no error";
}

// Issue 18, case 9: a folder given as a config read as an empty file.
TEST(InputFile, MissingFolderAndFileAreToldApart) {
  testing::TempDir dir;
  std::filesystem::create_directory(dir / "folder");
  std::ofstream(dir / "a.toml") << "x = 1\n";
  EXPECT_EQ(ReadInputFile(dir / "a.toml", "config file"), "x = 1\n");
  EXPECT_NE(Message(dir / "folder").find("the config file is a folder"), std::string::npos)
      << Message(dir / "folder");
  EXPECT_NE(Message(dir / "none.toml").find("no such file"), std::string::npos);
  EXPECT_NE(Message(dir / "none.toml").find((dir / "none.toml").string()), std::string::npos);
  EXPECT_NE(Message("/dev/null").find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace rocklab::core
