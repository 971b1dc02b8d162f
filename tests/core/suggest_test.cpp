#include "core/suggest.hpp"

#include <gtest/gtest.h>

namespace rocklab::core {
namespace {

// Expected distances counted by hand from the edit operations named in each case.
TEST(EditDistance, CountsInsertDeleteSubstituteAndTranspose) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("sbset_radius", "subset_radius"), 1u);  // one insertion
  EXPECT_EQ(EditDistance("raduis", "radius"), 1u);               // one transposition
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);              // classic example
  EXPECT_EQ(EditDistance("Step", "step"), 0u);                   // case-insensitive
}

TEST(ClosestName, SuggestsOnlyLikelyTypos) {
  const std::vector<std::string> keys = {"subset_radius", "step", "shape_function"};
  EXPECT_EQ(ClosestName("sbset_radius", keys), "subset_radius");
  EXPECT_EQ(ClosestName("stpe", keys), "step");
  EXPECT_FALSE(ClosestName("interpolation", keys).has_value());
}

TEST(QuotedList, JoinsWithCommasAndAnd) {
  EXPECT_EQ(QuotedList({"a"}), "'a'");
  EXPECT_EQ(QuotedList({"a", "b", "c"}), "'a', 'b' and 'c'");
}

}  // namespace
}  // namespace rocklab::core
