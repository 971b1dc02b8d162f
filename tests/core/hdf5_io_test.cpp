#include "core/hdf5_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

TEST(Hdf5, RoundTripsDatasetsWithUnitsAndAttributes) {
  testing::TempDir dir;
  const std::vector<double> u = {0.0, 0.5, -1.25, 3.0, 4.5, 1e-9};
  const std::vector<std::int32_t> status = {0, 1, 2};
  const std::vector<std::uint16_t> image = {0, 4095, 65535, 12};
  {
    H5Writer w(dir / "f.h5");
    w.Write<double>("/fields/u_x", u, {2, 3}, "m", "horizontal displacement");
    w.Write<std::int32_t>("/status", status, {3}, "");
    w.Write<std::uint16_t>("/frames/0", image, {2, 2}, "counts");
    w.SetAttribute("/", "rocklab_version", "0.1.0");
    w.SetAttribute("/fields", "frame_rate", 663000.0);
    w.Commit();
  }
  H5Reader r(dir / "f.h5");
  const auto back = r.Read<double>("/fields/u_x");
  EXPECT_EQ(back.data, u);
  EXPECT_EQ(back.dims, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(back.units, "m");
  EXPECT_EQ(back.description, "horizontal displacement");
  EXPECT_EQ(r.Read<std::int32_t>("/status").data, status);
  EXPECT_EQ(r.Read<std::uint16_t>("/frames/0").data, image);  // full 16-bit range kept
  EXPECT_EQ(r.StringAttribute("/", "rocklab_version"), "0.1.0");
  EXPECT_EQ(r.NumberAttribute("/fields", "frame_rate"), 663000.0);
  EXPECT_EQ(r.List("/fields"), (std::vector<std::string>{"u_x"}));
  EXPECT_TRUE(r.Exists("/fields/u_x"));
  EXPECT_FALSE(r.Exists("/fields/u_y"));
  EXPECT_FALSE(r.Exists("/nothing/here"));
}

TEST(Hdf5, ConvertsOnRead) {
  testing::TempDir dir;
  const std::vector<float> v = {1.5f, -2.0f};
  H5Writer w(dir / "f.h5");
  w.Write<float>("/v", v, {2}, "Pa");
  w.Commit();
  H5Reader r(dir / "f.h5");
  EXPECT_EQ(r.Read<double>("/v").data, (std::vector<double>{1.5, -2.0}));
}

TEST(Hdf5, LargeDatasetsAreChunkedAndCompressed) {
  testing::TempDir dir;
  std::vector<double> big(400 * 500);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i % 97);
  H5Writer w(dir / "big.h5");
  w.Write<double>("/field", big, {400, 500}, "");
  w.Commit();
  // Deflate on a 97-periodic pattern: far below the raw 1.6 MB.
  EXPECT_LT(std::filesystem::file_size(dir / "big.h5"), big.size() * sizeof(double) / 4);
  H5Reader r(dir / "big.h5");
  EXPECT_EQ(r.Read<double>("/field").data, big);
}

TEST(Hdf5, UncommittedWriterLeavesNoFile) {
  testing::TempDir dir;
  {
    H5Writer w(dir / "f.h5");
    const std::vector<double> v = {1.0};
    w.Write<double>("/v", v, {1}, "");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "f.h5"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Hdf5, MissingFileDatasetAndCorruptFileAreInputErrors) {
  testing::TempDir dir;
  EXPECT_THROW(H5Reader(dir / "none.h5"), InputError);
  std::ofstream(dir / "bad.h5") << "not an hdf5 file";
  EXPECT_THROW(H5Reader(dir / "bad.h5"), InputError);
  const std::vector<double> v = {1.0};
  H5Writer w(dir / "f.h5");
  w.Write<double>("/v", v, {1}, "");
  w.Commit();
  H5Reader r(dir / "f.h5");
  EXPECT_THROW(r.Read<double>("/w"), InputError);
}

}  // namespace
}  // namespace rocklab::core
