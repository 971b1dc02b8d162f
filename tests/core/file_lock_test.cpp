#include "core/file_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

TEST(FileLock, OneHolderAtATimeAndTheHolderIsNamed) {
  testing::TempDir dir;
  int ready[2], done[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(done), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto lock = FileLock::TryAcquire(dir / "x.lock");
    const char byte = lock ? 'y' : 'n';
    if (::write(ready[1], &byte, 1) != 1) ::_exit(3);
    char wait = 0;
    if (::read(done[0], &wait, 1) != 1) ::_exit(4);
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ASSERT_EQ(byte, 'y');
  std::string holder;
  EXPECT_FALSE(FileLock::TryAcquire(dir / "x.lock", &holder).has_value());
  EXPECT_EQ(holder, "rocklab process " + std::to_string(child));
  // A holder killed without releasing: the kernel drops its lock, the file stays and is retaken.
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "x.lock"));
  {
    auto lock = FileLock::TryAcquire(dir / "x.lock");
    ASSERT_TRUE(lock.has_value());
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.lock"));  // released: removed
  for (int* fds : {ready, done}) {
    ::close(fds[0]);
    ::close(fds[1]);
  }
}

TEST(FileLock, FolderLockSitsBesideTheFolder) {
  EXPECT_EQ(FolderLockPath("a/b/run"), std::filesystem::path("a/b/.run.lock"));
  EXPECT_EQ(FolderLockPath("a/b/run/"), std::filesystem::path("a/b/.run.lock"));
  EXPECT_EQ(FolderLockPath("run"), std::filesystem::path(".run.lock"));
}

}  // namespace
}  // namespace rocklab::core
