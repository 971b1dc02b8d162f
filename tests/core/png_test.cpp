// core/png.hpp: pictures encoded by libpng decode, through OpenCV's independent decoder, to the
// very samples written (grey 8 and 16 bit, BGR, BGRA, a padded stride); kFast writes the bytes
// OpenCV's own encoder writes by default; ReadPngBgr reads them back; bad shapes and files fail
// with a message that names them.
#include "core/png.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

PngPicture Of(const cv::Mat& m) {
  return {m.data, m.cols, m.rows, m.channels(), m.depth() == CV_16U ? 16 : 8, m.step[0]};
}

cv::Mat Decoded(const std::string& bytes) {
  const std::vector<std::uint8_t> buffer(bytes.begin(), bytes.end());
  return cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
}

void ExpectSame(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.type(), b.type());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

cv::Mat Ramp(int type) {
  cv::Mat m(37, 53, type);
  cv::randu(m, 0, m.depth() == CV_16U ? 65536 : 256);
  return m;
}

TEST(Png, EverySupportedShapeDecodesToItsSamples) {
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_8UC4}) {
    const cv::Mat m = Ramp(type);
    for (const PngCompression c : {PngCompression::kFast, PngCompression::kSmall})
      ExpectSame(Decoded(EncodePng(Of(m), c)), m);
  }
  // A region of a larger picture: its rows are the parent's stride apart.
  const cv::Mat parent = Ramp(CV_8UC3);
  const cv::Mat part = parent(cv::Rect(5, 3, 20, 11));
  ExpectSame(Decoded(EncodePng(Of(part), PngCompression::kFast)), part.clone());
}

TEST(Png, FastIsOpenCvsDefaultEncodingByteForByte) {
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3}) {
    const cv::Mat m = Ramp(type);
    std::vector<std::uint8_t> opencv;
    ASSERT_TRUE(cv::imencode(".png", m, opencv));
    const std::string ours = EncodePng(Of(m), PngCompression::kFast);
    EXPECT_EQ(ours, std::string(opencv.begin(), opencv.end())) << type;
  }
}

TEST(Png, ReadsBackAsBgr) {
  testing::TempDir dir;
  const cv::Mat m = Ramp(CV_8UC3);
  const auto file = dir / "picture.png";
  std::ofstream(file, std::ios::binary) << EncodePng(Of(m), PngCompression::kSmall);
  const BgrImage read = ReadPngBgr(file);
  ASSERT_EQ(read.width, m.cols);
  ASSERT_EQ(read.height, m.rows);
  const cv::Mat back(read.height, read.width, CV_8UC3,
                     const_cast<std::uint8_t*>(read.pixels.data()));
  ExpectSame(back, m);
}

TEST(Png, BadShapesAndFilesAreNamed) {
  const cv::Mat m = Ramp(CV_8UC1);
  PngPicture two = Of(m);
  two.channels = 2;
  EXPECT_THROW(EncodePng(two, PngCompression::kFast), RuntimeFailure);
  PngPicture empty = Of(m);
  empty.width = 0;
  EXPECT_THROW(EncodePng(empty, PngCompression::kFast), RuntimeFailure);
  testing::TempDir dir;
  const auto file = dir / "not_a.png";
  std::ofstream(file) << "GIF89a, not a PNG";
  try {
    ReadPngBgr(file);
    FAIL() << "a file that is not a PNG was read";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("not_a.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPngBgr(dir / "missing.png"), RuntimeFailure);
}

}  // namespace
}  // namespace rocklab::core
