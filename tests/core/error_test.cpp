#include "core/error.hpp"

#include <gtest/gtest.h>

namespace rocklab::core {
namespace {

TEST(Error, FormatsFileLineWhatAndExpected) {
  Error e{Location{"scene.toml", 14, 0, "bond.tensile_strength"}, "bond.tensile_strength = -1",
          "must be > 0"};
  EXPECT_EQ(e.ToString(), "scene.toml:14: bond.tensile_strength = -1: must be > 0");
}

TEST(Error, FormatsCsvColumn) {
  Error e{Location{"signals.csv", 120, 3, "incident"}, "'abc'", "a number"};
  EXPECT_EQ(e.ToString(), "signals.csv:120: column 3 'incident': 'abc': a number");
}

TEST(ErrorList, ThrowsAllCollectedProblemsAtOnce) {
  ErrorList list;
  list.ThrowIfAny();  // nothing collected: no throw
  list.Add(Location{"a.toml", 1, 0, {}}, "first");
  list.Add(Location{"a.toml", 2, 0, {}}, "second", "something else");
  try {
    list.ThrowIfAny();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.errors().size(), 2u);
    EXPECT_STREQ(e.what(), "a.toml:1: first\na.toml:2: second: something else");
  }
}

TEST(NumericalError, NamesStepTimeAndEntity) {
  NumericalError e("kinetic energy grew without bound", {12, 3.5e-6, 42, "particle"});
  EXPECT_STREQ(e.what(), "kinetic energy grew without bound (step 12, t = 3.5e-06 s, particle 42)");
  EXPECT_EQ(e.context().entity, 42);
}

TEST(Check, ThrowsLogicErrorNamingCondition) {
  try {
    ROCKLAB_CHECK(1 + 1 == 3, "arithmetic");
    FAIL() << "expected a logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("check '1 + 1 == 3' failed: arithmetic"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace rocklab::core
