#include "core/progress.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <sstream>

namespace rocklab::core {
namespace {

// A clock the test moves by hand.
struct FakeClock {
  double now = 100.0;
  StreamProgress::Clock fn() {
    return [this] { return now; };
  }
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(Progress, NonTerminalPrintsPlainPeriodicLines) {
  std::ostringstream out;
  FakeClock clock;
  StreamProgress p(out, ProgressStyle::kLines, clock.fn());
  p.set_line_interval(10.0);
  p.Start("dem", 800);
  for (int i = 0; i < 800; ++i) {
    clock.now += 0.0625;  // exact in binary; 50 s in all, so a line every 160 steps
    p.Advance();
  }
  p.Finish();
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 7u) << out.str();  // start, 5 periodic, final
  EXPECT_EQ(lines[0], "dem: started (800 steps)");
  // 160 steps in 10 s: 16/s, 640 steps left: 40 s.
  EXPECT_EQ(lines[1], "dem:  20% 160/800  16/s  ETA 40 s");
  EXPECT_EQ(lines.back(), "dem: 100% 800/800  16/s  done in 50 s");
  EXPECT_EQ(out.str().find('\r'), std::string::npos);  // no bar control characters
  EXPECT_EQ(out.str().find("\x1b["), std::string::npos);
}

TEST(Progress, TerminalRedrawsABar) {
  std::ostringstream out;
  FakeClock clock;
  StreamProgress p(out, ProgressStyle::kBar, clock.fn());
  p.Start("dic", 4);
  for (int i = 0; i < 4; ++i) {
    clock.now += 1.0;
    p.Advance();
  }
  p.Finish();
  const std::string s = out.str();
  // 3 of 4 done after 3 s: 22 of 30 cells filled, 1/s, 1 s left.
  const std::string bar = "[" + std::string(22, '#') + std::string(8, '.') + "]";
  EXPECT_NE(s.find("\rdic  " + bar + "  75% 3/4  1/s  ETA 1 s"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, QuietPrintsNothing) {
  std::ostringstream out;
  StreamProgress p(out, ProgressStyle::kQuiet);
  p.Start("x", 10);
  p.Advance(10);
  p.Finish();
  EXPECT_TRUE(out.str().empty());
  EXPECT_EQ(ChooseProgressStyle(-1, true), ProgressStyle::kQuiet);
  EXPECT_EQ(ChooseProgressStyle(-1, false), ProgressStyle::kLines);  // not a terminal
}

TEST(Progress, CountsFromManyThreads) {
  std::ostringstream out;
  FakeClock clock;
  StreamProgress p(out, ProgressStyle::kLines, clock.fn());
  p.Start("points", 10000);
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 10000; ++i) p.Advance();
  clock.now += 1.0;
  p.Finish();
  EXPECT_NE(out.str().find("100% 10000/10000"), std::string::npos) << out.str();
}

TEST(Progress, DurationsReadNaturally) {
  EXPECT_EQ(FormatDuration(3.4), "3 s");
  EXPECT_EQ(FormatDuration(245), "4 min 05 s");
  EXPECT_EQ(FormatDuration(7800), "2 h 10 min");
}

}  // namespace
}  // namespace rocklab::core
