#include "core/output_folder.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

std::vector<std::string> Names(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OutputFolder, AppearsOnlyOnCommit) {
  testing::TempDir dir;
  auto out = OutputFolder::Begin(dir / "run", false);
  WriteFileAtomic(out.File("a.txt"), "a");
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  out.Commit();
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "a.txt"));
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"run"}));
}

TEST(OutputFolder, ExistingFolderRefusedWithoutForce) {
  testing::TempDir dir;
  std::filesystem::create_directory(dir / "run");
  std::ofstream(dir / "run" / "old.txt") << "old";
  try {
    OutputFolder::Begin(dir / "run", false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "old.txt"));  // untouched
}

TEST(OutputFolder, ForceReplacesWholeFolder) {
  testing::TempDir dir;
  std::filesystem::create_directory(dir / "run");
  std::ofstream(dir / "run" / "old.txt") << "old";
  auto out = OutputFolder::Begin(dir / "run", true);
  WriteFileAtomic(out.File("new.txt"), "new");
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "old.txt"));  // still there until commit
  out.Commit();
  EXPECT_EQ(Names(dir / "run"), (std::vector<std::string>{"new.txt"}));
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"run"}));
}

TEST(OutputFolder, FailedRunLeavesNothing) {
  testing::TempDir dir;
  try {
    auto out = OutputFolder::Begin(dir / "run", false);
    WriteFileAtomic(out.File("partial.csv"), "1,2\n");
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(OutputFolder, PathThatIsAFileIsInputError) {
  testing::TempDir dir;
  std::ofstream(dir / "run") << "x";
  EXPECT_THROW(OutputFolder::Begin(dir / "run", true), InputError);
}

// A process killed while writing leaves no folder under the result name, only a hidden staging
// folder, and the next run for the same name clears it.
TEST(OutputFolder, KilledRunLeavesNoCompleteLookingFolder) {
  testing::TempDir dir;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto out = OutputFolder::Begin(dir / "run", false);
    WriteFileAtomic(out.File("summary.json"), "{}");
    std::ofstream big(out.File("history.csv"));
    big << "time_s,stress_Pa\n";
    big.flush();
    const char byte = 'x';
    if (::write(ready[1], &byte, 1) != 1) ::_exit(3);
    for (;;) {
      big << "0,0\n";  // still writing when the kill arrives
      ::usleep(1000);
    }
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  ASSERT_TRUE(WIFSIGNALED(status));

  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  const auto left = Names(dir.path());
  // The staging folder and the lock file, which the kernel unlocked when the process died.
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0], ".run.lock");
  EXPECT_EQ(left[1].rfind(".run.partial-" + std::to_string(child), 0), 0u) << left[1];

  auto again =
      OutputFolder::Begin(dir / "run", false);  // takes the lock, clears the dead run's staging
  again.Commit();
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"run"}));
}

// Issue 18, case 1: --force on the folder that holds the inputs would delete them.
TEST(OutputFolder, RefusesAFolderThatIsHoldsOrLiesInsideAnInput) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "test" / "frames");
  std::ofstream(dir / "test" / "shpb.toml") << "x";
  const std::vector<std::filesystem::path> inputs = {dir / "test" / "shpb.toml",
                                                     dir / "test" / "frames"};
  for (const auto& out :
       {dir / "test", dir.path(), dir / "test" / "shpb.toml", dir / "test" / "frames" / "r"}) {
    try {
      OutputFolder::Begin(out, true, inputs);
      ADD_FAILURE() << out << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.errors()[0].where.key, "--out") << e.what();
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "test" / "shpb.toml"));
  // Beside the inputs, and in the config's folder (not holding any input), is fine.
  OutputFolder::Begin(dir / "result", true, inputs).Commit();
  OutputFolder::Begin(dir / "test" / "result", true, inputs).Commit();
  // A symbolic link to the inputs' folder is the same folder.
  std::filesystem::create_directory_symlink(dir / "test", dir / "link");
  EXPECT_THROW(OutputFolder::Begin(dir / "link", true, inputs), InputError);
}

TEST(OutputFolder, EmptyPathIsInputError) {
  try {
    OutputFolder::Begin("", false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.errors()[0].where.key, "--out");
  }
}

// Issue 18, case 8: a second run to the same folder is refused while the first writes, and a
// folder that appears under the final name keeps the run's results where the message says.
TEST(OutputFolder, SecondRunToTheSameFolderIsRefused) {
  testing::TempDir dir;
  auto first = OutputFolder::Begin(dir / "run", false);
  try {
    OutputFolder::Begin(dir / "run", false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("being written by rocklab process"), std::string::npos)
        << e.what();
  }
  WriteFileAtomic(first.File("a.txt"), "a");
  first.Commit();
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"run"}));  // the lock went with the run
}

TEST(OutputFolder, ResultsAreKeptWhenTheFolderAppearsMeanwhile) {
  testing::TempDir dir;
  std::filesystem::path staging;
  {
    auto out = OutputFolder::Begin(dir / "run", false);
    staging = out.staging();
    WriteFileAtomic(out.File("a.txt"), "a");
    std::filesystem::create_directory(dir / "run");  // another program made it
    try {
      out.Commit();
      FAIL() << "expected a RuntimeFailure";
    } catch (const RuntimeFailure& e) {
      EXPECT_NE(std::string(e.what()).find(staging.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(std::filesystem::exists(staging / "a.txt"));
}

TEST(Summary, HoldsVersionCommandResultsAndConfig) {
  testing::TempDir dir;
  auto out = OutputFolder::Begin(dir / "run", false);
  WriteSummary(out, "shpb reduce", {{"peak_stress_Pa", 1.5e8}}, {{"bars", {{"density", 8000.0}}}});
  out.Commit();
  std::ifstream in(dir / "run" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["command"], "shpb reduce");
  EXPECT_EQ(j["results"]["peak_stress_Pa"], 1.5e8);
  EXPECT_EQ(j["config"]["bars"]["density"], 8000.0);
  EXPECT_TRUE(j.contains("rocklab_version"));
}

}  // namespace
}  // namespace rocklab::core
