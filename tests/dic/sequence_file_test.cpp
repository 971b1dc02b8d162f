// Frame sequences from one file (multi-page TIFF, video) and ROIs from a mask image.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/config.hpp"
#include "core/error.hpp"
#include "dic/cine.hpp"
#include "dic/config.hpp"
#include "dic/sequence.hpp"
#include "dic/speckle.hpp"
#include "dic/tiff.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::dic {
namespace {

cv::Mat ToMat16(const Image& image) {
  cv::Mat m(image.height, image.width, CV_16UC1);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x)
      m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(image.at(x, y));
  }
  return m;
}

// A 12-bit sequence stored as one multi-page 16-bit TIFF keeps every page at full depth.
TEST(SequenceFile, MultiPageTiffAtFullDepth) {
  testing::TempDir dir;
  SpeckleOptions o;
  o.width = o.height = 48;
  o.bit_depth = 16;
  o.full_scale = 4095;
  const SpecklePattern pattern(o);
  std::vector<Image> truth;
  std::vector<cv::Mat> pages;
  for (int f = 0; f < 3; ++f) {
    truth.push_back(pattern.Render(Translation(0.3 * f, 0), static_cast<std::uint64_t>(f)));
    pages.push_back(ToMat16(truth.back()));
  }
  ASSERT_TRUE(cv::imwritemulti((dir / "seq.tif").string(), pages));
  ImagesOptions images;
  images.file = dir / "seq.tif";
  images.frame_rate = 1e5;
  const std::vector<Image> frames = LoadSequence(images).frames;
  ASSERT_EQ(frames.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(frames[f].bit_depth, 16);
    EXPECT_EQ(frames[f].pixels, truth[f].pixels);
  }
  // One page is not a sequence; a text file is not a TIFF; a missing file is named.
  ASSERT_TRUE(cv::imwrite((dir / "one.tif").string(), pages[0]));
  images.file = dir / "one.tif";
  EXPECT_THROW(LoadSequence(images), core::InputError);
  std::ofstream(dir / "bad.tif") << "not a tiff";
  images.file = dir / "bad.tif";
  EXPECT_THROW(LoadSequence(images), core::InputError);
  images.file = dir / "none.avi";
  try {
    LoadSequence(images);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.avi"), std::string::npos) << e.what();
  }
}

// A video (Motion JPEG in AVI, which OpenCV writes itself) reads back frame by frame.
TEST(SequenceFile, VideoFrames) {
  testing::TempDir dir;
  const std::string path = (dir / "seq.avi").string();
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(64, 48),
                         false);
  if (!writer.isOpened()) GTEST_SKIP() << "this OpenCV build cannot write Motion-JPEG AVI files";
  SpeckleOptions o;
  o.width = 64;
  o.height = 48;
  const SpecklePattern pattern(o);
  for (int f = 0; f < 4; ++f) {
    const Image image = pattern.Render(Translation(0.5 * f, 0), static_cast<std::uint64_t>(f));
    cv::Mat m(image.height, image.width, CV_8UC1);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x)
        m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(image.at(x, y));
    }
    writer.write(m);
  }
  writer.release();
  ImagesOptions images;
  images.file = dir / "seq.avi";
  images.frame_rate = 1e5;
  const std::vector<Image> frames = LoadSequence(images).frames;
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].width, 64);
  EXPECT_EQ(frames[0].height, 48);
  EXPECT_EQ(frames[0].bit_depth, 8);
}

// roi.shape = "mask": the nonzero pixels of an image; the bounding box is theirs.
TEST(RoiMask, NonzeroPixelsAreInside) {
  testing::TempDir dir;
  Image mask;
  mask.width = 40;
  mask.height = 30;
  mask.pixels.assign(40 * 30, 0.0f);
  for (int y = 5; y <= 20; ++y) {
    for (int x = 10; x <= 30; ++x) mask.at(x, y) = 255.0f;
  }
  SaveImage(mask, dir / "mask.png");
  std::ofstream(dir / "dic.toml") << "[images]\nfolder = \"frames\"\nframe_rate = "
                                     "1e5\n[roi]\nshape = \"mask\"\nmask = \"mask.png\"\n";
  DicConfig c = core::LoadConfig<DicConfig>(dir / "dic.toml");
  c.roi.LoadMask();
  EXPECT_TRUE(c.roi.Contains(10, 5));
  EXPECT_TRUE(c.roi.Contains(30.4, 20.4));
  EXPECT_FALSE(c.roi.Contains(9, 12));
  EXPECT_FALSE(c.roi.Contains(31, 12));
  const auto box = c.roi.BoundingBox();
  EXPECT_EQ(box[0], 10);
  EXPECT_EQ(box[1], 5);
  EXPECT_EQ(box[2], 30);
  EXPECT_EQ(box[3], 20);
  // Neither folder nor file, or a mask shape without its file: config errors.
  std::ofstream(dir / "bad.toml") << "[images]\nframe_rate = 1e5\n[roi]\nshape = \"mask\"\n";
  try {
    core::LoadConfig<DicConfig>(dir / "bad.toml");
    FAIL();
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("images.folder"), std::string::npos) << what;
    EXPECT_NE(what.find("roi.mask"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rocklab::dic

namespace rocklab::dic {
namespace {

// A Phantom cine as the camera writes it (16-bit grey, bottom-up rows, SETUP, a TimeOnly
// block): the frames read back pixel for pixel the right way up, with the SETUP's frame rate and
// real bits and each frame's time; a frame rate that disagrees with the config, a truncated
// copy and a file that is no cine are refused with the cause.
TEST(Cine, ReadsTheCamerasLayout) {
  testing::TempDir dir;
  std::vector<Image> frames(3);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames[f].width = 24;
    frames[f].height = 16;
    frames[f].bit_depth = 16;
    frames[f].pixels.resize(24 * 16);
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 24; ++x)
        frames[f].at(x, y) = static_cast<float>(100 * f + 10 * y + x);  // rows differ: a flip shows
    }
  }
  WriteCine(dir / "shot.cine", frames, 250000.0, 12);
  const CineMovie movie = ReadCine(dir / "shot.cine");
  ASSERT_EQ(movie.frames.size(), 3u);
  EXPECT_EQ(movie.frames[2].pixels, frames[2].pixels);
  EXPECT_EQ(movie.frames[0].bit_depth, 16);
  EXPECT_EQ(movie.frame_rate, 250000.0);
  EXPECT_EQ(movie.real_bits, 12);
  ASSERT_EQ(movie.times.size(), 3u);
  EXPECT_NEAR(movie.times[2], 2 / 250000.0, 1e-9);
  ImagesOptions images;
  images.file = dir / "shot.cine";
  images.frame_rate = 250000.0;
  EXPECT_EQ(LoadSequence(images).frames.size(), 3u);
  images.frame_rate.reset();  // the cine's own times
  const Sequence own = LoadSequence(images);
  EXPECT_TRUE(own.times_from_file);
  EXPECT_NEAR(own.times[2], 2 / 250000.0, 1e-9);
  images.frame_rate = 100000.0;
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([&] {
              LoadSequence(images);
            }).find("100000 1/s, but the file's frame times step at 2499"),
            std::string::npos)
      << message([&] { LoadSequence(images); });
  std::filesystem::resize_file(dir / "shot.cine",
                               std::filesystem::file_size(dir / "shot.cine") - 100);
  EXPECT_NE(message([&] { ReadCine(dir / "shot.cine"); }).find("cut short"), std::string::npos)
      << message([&] { ReadCine(dir / "shot.cine"); });
  std::ofstream(dir / "no.cine")
      << "not a cine file at all, but long enough to hold a header of 44 bytes";
  EXPECT_NE(message([&] { ReadCine(dir / "no.cine"); }).find("no \"CI\""), std::string::npos);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return std::string(e.what());
  }
  return "(no error)";
}

std::vector<Image> Ramps(int count, int depth) {
  std::vector<Image> frames(static_cast<std::size_t>(count));
  for (int f = 0; f < count; ++f) {
    Image& m = frames[static_cast<std::size_t>(f)];
    m.width = 20;
    m.height = 12;
    m.bit_depth = depth;
    m.pixels.resize(20 * 12);
    for (int y = 0; y < 12; ++y) {
      for (int x = 0; x < 20; ++x)
        m.at(x, y) = static_cast<float>((depth == 16 ? 300 : 3) * f + 7 * y + x);
    }
  }
  return frames;
}

// An OME-TIFF's Plane DeltaT are the frames' times, uneven as a camera's trigger log: OpenCV
// (libtiff, an independent reader) decodes our pages bit for bit, the times come back to the
// last digit, shifted by time_of_first_frame; a frame_rate that disagrees with them is refused.
TEST(TiffTimes, OmeTiffPlanesGiveEachFramesTime) {
  testing::TempDir dir;
  for (const int depth : {8, 16}) {
    const std::vector<Image> frames = Ramps(4, depth);
    const std::vector<double> times = {1e-3, 1e-3 + 10.0e-6, 1e-3 + 20.5e-6, 1e-3 + 30.0e-6};
    WriteOmeTiff(dir / "shot.ome.tif", frames, times);
    ImagesOptions images;
    images.file = dir / "shot.ome.tif";
    images.time_of_first_frame = -5e-6;
    const Sequence s = LoadSequence(images);
    ASSERT_EQ(s.frames.size(), 4u);
    EXPECT_TRUE(s.times_from_file);
    for (std::size_t f = 0; f < 4; ++f) {
      EXPECT_EQ(s.frames[f].pixels, frames[f].pixels) << "page " << f;
      EXPECT_EQ(s.frames[f].bit_depth, depth);
      EXPECT_NEAR(s.times[f], -5e-6 + times[f] - times[0], 1e-15) << "frame " << f;
    }
    images.frame_rate = 1e5;  // the median step is 10 us
    EXPECT_NO_THROW(LoadSequence(images));
    images.frame_rate = 2e5;
    EXPECT_NE(ErrorOf([&] { LoadSequence(images); }).find("step at 100000 1/s"), std::string::npos)
        << ErrorOf([&] { LoadSequence(images); });
  }
}

// ImageJ stacks space their frames by finterval in tunit; hyperstacks of slices are no time
// series; times that do not increase, or one too few, are refused naming the frame.
TEST(TiffTimes, ImageJIntervalsAndBadTimes) {
  testing::TempDir dir;
  const std::vector<Image> frames = Ramps(3, 16);
  WriteTiffPages(dir / "ij.tif", frames,
                 "ImageJ=1.54f\nimages=3\nframes=3\nfinterval=2\ntunit=ms\nloop=false\n");
  const std::vector<double> t = ReadTiffFrameTimes(dir / "ij.tif", 3);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[2], 4e-3);
  WriteTiffPages(dir / "stack.tif", frames, "ImageJ=1.54f\nimages=3\nslices=3\nfinterval=2\n");
  EXPECT_NE(
      ErrorOf([&] { ReadTiffFrameTimes(dir / "stack.tif", 3); }).find("hyperstack of 3 slices"),
      std::string::npos);
  WriteOmeTiff(dir / "back.tif", frames, {0.0, 2e-5, 1e-5});
  EXPECT_NE(ErrorOf([&] {
              ReadTiffFrameTimes(dir / "back.tif", 3);
            }).find("frame 2 at 1e-05 s, not after frame 1"),
            std::string::npos)
      << ErrorOf([&] { ReadTiffFrameTimes(dir / "back.tif", 3); });
  WriteOmeTiff(dir / "few.tif", frames, {0.0, 1e-5, 2e-5});
  EXPECT_NE(ErrorOf([&] {
              ReadTiffFrameTimes(dir / "few.tif", 4);
            }).find("3 frame times in the description for 4 pages"),
            std::string::npos);
  // No description, no times: the frame rate is then needed, and its absence is named.
  WriteTiffPages(dir / "plain.tif", frames, "");
  EXPECT_TRUE(ReadTiffFrameTimes(dir / "plain.tif", 3).empty());
  ImagesOptions images;
  images.file = dir / "plain.tif";
  EXPECT_NE(ErrorOf([&] { LoadSequence(images); }).find("images.frame_rate"), std::string::npos);
  images.frame_rate = 5e4;
  EXPECT_NEAR(LoadSequence(images).times[2], 4e-5, 1e-18);
  // A cut file and a file that is no TIFF name the cause.
  std::filesystem::resize_file(dir / "ij.tif", 20);
  EXPECT_NE(
      ErrorOf([&] { ReadTiffFrameTimes(dir / "ij.tif", 3); }).find("the file ends at byte 20"),
      std::string::npos)
      << ErrorOf([&] { ReadTiffFrameTimes(dir / "ij.tif", 3); });
  std::ofstream(dir / "text.tif") << "plain text, not an image";
  EXPECT_NE(ErrorOf([&] { ReadTiffFrameTimes(dir / "text.tif", 3); }).find("no \"II\" or \"MM\""),
            std::string::npos);
}

// The description read from a big-endian TIFF and from a BigTIFF (8-byte offsets), each laid
// out byte by byte here from the TIFF 6.0 and BigTIFF layouts, one IFD with only tag 270.
TEST(TiffTimes, BigEndianAndBigTiff) {
  testing::TempDir dir;
  const std::string text = "ImageJ=1.54f\nimages=3\nframes=3\nfinterval=0.5\ntunit=ms\n";
  const auto be = [](std::string& b, std::uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  const auto le = [](std::string& b, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  std::string mm = "MM";
  be(mm, 42, 2);
  be(mm, 8, 4);                // IFD at byte 8
  be(mm, 1, 2);                // one entry
  be(mm, 270, 2);              // ImageDescription
  be(mm, 2, 2);                // ASCII
  be(mm, text.size() + 1, 4);  // count with the NUL
  be(mm, 26, 4);               // its offset: after the IFD's 2 + 12 + 4 bytes
  be(mm, 0, 4);                // no next IFD
  mm += text + '\0';
  std::ofstream(dir / "mm.tif", std::ios::binary) << mm;
  std::string big = "II";
  le(big, 43, 2);
  le(big, 8, 2);  // offset size
  le(big, 0, 2);
  le(big, 16, 8);  // IFD at byte 16
  le(big, 1, 8);   // one entry
  le(big, 270, 2);
  le(big, 2, 2);
  le(big, text.size() + 1, 8);
  le(big, 16 + 8 + 20 + 8, 8);  // after the IFD
  le(big, 0, 8);
  big += text + '\0';
  std::ofstream(dir / "big.tif", std::ios::binary) << big;
  for (const char* f : {"mm.tif", "big.tif"}) {
    const std::vector<double> t = ReadTiffFrameTimes(dir / f, 3);
    ASSERT_EQ(t.size(), 3u) << f;
    EXPECT_DOUBLE_EQ(t[1], 0.5e-3) << f;
    EXPECT_DOUBLE_EQ(t[2], 1e-3) << f;
  }
}

}  // namespace
}  // namespace rocklab::dic
