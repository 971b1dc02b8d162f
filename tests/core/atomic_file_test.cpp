#include "core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t CountEntries(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WriteReplacesContentAndLeavesNoTemporary) {
  testing::TempDir dir;
  WriteFileAtomic(dir / "a.txt", "first");
  WriteFileAtomic(dir / "a.txt", "second");
  EXPECT_EQ(Read(dir / "a.txt"), "second");
  EXPECT_EQ(CountEntries(dir.path()), 1u);
}

TEST(AtomicFile, UncommittedFileIsRemoved) {
  testing::TempDir dir;
  {
    AtomicFile f(dir / "b.txt");
    std::ofstream(f.temp_path()) << "half";
    EXPECT_TRUE(std::filesystem::exists(f.temp_path()));
  }
  EXPECT_EQ(CountEntries(dir.path()), 0u);
}

TEST(AtomicFile, TemporaryIsHiddenSibling) {
  testing::TempDir dir;
  AtomicFile f(dir / "c.csv");
  EXPECT_EQ(f.temp_path().parent_path(), dir.path());
  EXPECT_EQ(f.temp_path().filename().string().rfind(".c.csv.partial-", 0), 0u);
}

TEST(AtomicFile, UnwritableFolderIsRuntimeFailure) {
  EXPECT_THROW(WriteFileAtomic("/nonexistent-dir/x.txt", "x"), RuntimeFailure);
}

}  // namespace
}  // namespace rocklab::core
