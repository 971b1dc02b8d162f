// dic/codecs.hpp: the readers' module loads from the places TheCodecs tries, the places follow
// their documented order (ROCKLAB_CODECS first, the build tree last), and where no place holds a
// loadable module the failure names every place with its reason.
#include "dic/codecs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::dic {
namespace {

TEST(Codecs, TheDefaultPlacesLoadTheReaders) {
  const std::vector<std::string> places = CodecsPlaces();
  ASSERT_FALSE(places.empty());
  EXPECT_NE(places.back().find("librocklab_codecs.so"), std::string::npos) << places.back();
  const Codecs* table = LoadCodecs(places);
  ASSERT_NE(table, nullptr);
  EXPECT_NE(table->read, nullptr);
  EXPECT_NE(table->read_pages, nullptr);
  EXPECT_NE(table->read_video, nullptr);
  EXPECT_EQ(&TheCodecs(), table);  // the same module, loaded once
}

TEST(Codecs, TheEnvironmentComesFirst) {
  ::setenv("ROCKLAB_CODECS", "/somewhere/else.so", 1);
  const std::vector<std::string> places = CodecsPlaces();
  ::unsetenv("ROCKLAB_CODECS");
  ASSERT_GE(places.size(), 2u);
  EXPECT_EQ(places.front(), "/somewhere/else.so");
}

TEST(Codecs, NoLoadablePlaceNamesEachWithItsReason) {
  testing::TempDir dir;
  const auto text = (dir / "not_a_module.so").string();
  std::ofstream(text) << "not an ELF file";
  const std::string missing = (dir / "missing.so").string();
  try {
    LoadCodecs({missing, text});
    FAIL() << "nothing loadable was loaded";
  } catch (const core::RuntimeFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(missing + ": no such file"), std::string::npos) << what;
    EXPECT_NE(what.find(text + ": "), std::string::npos) << what;
    EXPECT_NE(what.find("ROCKLAB_CODECS"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rocklab::dic
