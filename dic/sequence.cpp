#include "dic/sequence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "core/machine.hpp"
#include "dic/cine.hpp"
#include "dic/median_test.hpp"
#include "dic/tiff.hpp"

namespace rocklab::dic {

bool WildcardMatch(std::string_view p, std::string_view s) {
  std::size_t pi = 0, si = 0, star = std::string_view::npos, mark = 0;
  while (si < s.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == s[si])) {
      ++pi;
      ++si;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
    } else if (star != std::string_view::npos) {
      pi = star + 1;
      si = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string_view na(a.data() + i, ie - i), nb(b.data() + j, je - j);
      while (na.size() > 1 && na.front() == '0') na.remove_prefix(1);
      while (nb.size() > 1 && nb.front() == '0') nb.remove_prefix(1);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<std::filesystem::path> ListFrames(const std::filesystem::path& folder,
                                              const std::string& pattern) {
  if (!std::filesystem::is_directory(folder)) {
    throw core::InputError(core::Error{core::Location{folder.string(), 0, 0, "images.folder"},
                                       "no such folder of frames", "an existing folder"});
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.is_regular_file() && WildcardMatch(pattern, e.path().filename().string()))
      files.push_back(e.path());
  }
  if (files.size() < 2) {
    throw core::InputError(core::Error{core::Location{folder.string(), 0, 0, "images.pattern"},
                                       fmt::format("{} frame(s) match '{}'", files.size(), pattern),
                                       "a reference frame and at least one more"});
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    return NaturalLess(a.filename().string(), b.filename().string());
  });
  return files;
}

std::vector<Image> LoadFrames(const std::vector<std::filesystem::path>& files) {
  std::vector<Image> frames;
  frames.reserve(files.size());
  for (const auto& f : files) {
    frames.push_back(LoadImage(f));
    if (frames.size() == 1) {
      // Held as float grey levels, with a prefiltered copy and a spline of the reference.
      const double bytes =
          4.0 * (static_cast<double>(files.size()) + 3) * frames[0].width * frames[0].height;
      if (bytes > 0.7 * core::PhysicalMemoryBytes()) {
        throw core::InputError(core::Error{
            core::Location{f.parent_path().string(), 0, 0, "images.pattern"},
            fmt::format("{} frames of {} x {} px need {}, more than this machine can give",
                        files.size(), frames[0].width, frames[0].height, core::ByteText(bytes)),
            "fewer frames (a pattern that picks some)"});
      }
    }
    const Image& a = frames.front();
    const Image& b = frames.back();
    if (b.width != a.width || b.height != a.height || b.bit_depth != a.bit_depth) {
      throw core::InputError(
          core::Error{core::Location{f.string(), 0, 0, {}},
                      fmt::format("frame of {}x{} px, {} bit", b.width, b.height, b.bit_depth),
                      fmt::format("the size and depth of frame 0 ({}x{} px, {} bit)", a.width,
                                  a.height, a.bit_depth)});
    }
  }
  return frames;
}

namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

core::Location RateKey(const ImagesOptions& images) {
  return core::Location{images.file.string(), 0, 0, "images.frame_rate"};
}

// Seconds from frame 0 for n frames: the file's own times, checked against a given frame rate,
// or k / rate.
std::vector<double> FrameOffsets(const ImagesOptions& images, std::vector<double> file_times,
                                 std::optional<double> file_rate, std::size_t n) {
  if (!file_times.empty()) {
    if (images.frame_rate) {
      std::vector<double> steps(file_times.size() - 1);
      for (std::size_t i = 1; i < file_times.size(); ++i)
        steps[i - 1] = file_times[i] - file_times[i - 1];
      const double rate = 1.0 / MedianInPlace(steps);
      if (std::abs(*images.frame_rate / rate - 1.0) > 1e-3) {
        throw core::InputError(core::Error{
            RateKey(images),
            fmt::format("images.frame_rate = {} 1/s, but the file's frame times step at {:.6g} 1/s",
                        *images.frame_rate, rate),
            "no frame_rate (the file's times are used) or the camera's rate"});
      }
    }
    return file_times;
  }
  if (file_rate && images.frame_rate && std::abs(*images.frame_rate / *file_rate - 1.0) > 1e-6) {
    throw core::InputError(
        core::Error{RateKey(images),
                    fmt::format("images.frame_rate = {} 1/s, but the cine's SETUP says {} 1/s",
                                *images.frame_rate, *file_rate),
                    "the camera's frame rate (or a cine re-timed on purpose: fix its SETUP)"});
  }
  const std::optional<double> rate = images.frame_rate ? images.frame_rate : file_rate;
  if (!rate) {
    throw core::InputError(
        core::Error{RateKey(images),
                    "missing key 'images.frame_rate': these frames carry no times of their own",
                    "the camera's frame rate in 1/s"});
  }
  std::vector<double> offsets(n);
  for (std::size_t k = 0; k < n; ++k) offsets[k] = static_cast<double>(k) / *rate;
  return offsets;
}

}  // namespace

Sequence LoadSequence(const ImagesOptions& images) {
  const std::string ext = Lower(images.file.extension().string());
  Sequence sequence;
  std::vector<double> file_times;
  std::optional<double> file_rate;
  if (ext == ".cine") {
    CineMovie movie = ReadCine(images.file);
    if (movie.frames.size() < 2) {
      throw core::InputError(
          core::Error{core::Location{images.file.string(), 0, 0, "images.file"},
                      fmt::format("{} frame(s) in the cine", movie.frames.size()),
                      "a reference frame and at least one more"});
    }
    if (movie.frame_rate > 0) file_rate = movie.frame_rate;
    if (movie.times.size() == movie.frames.size()) file_times = std::move(movie.times);
    sequence.frames = std::move(movie.frames);
  } else if (!images.file.empty()) {
    sequence.frames = LoadSequenceFile(images.file);
    if (ext == ".tif" || ext == ".tiff")
      file_times = ReadTiffFrameTimes(images.file, sequence.frames.size());
  } else {
    sequence.frames = LoadFrames(ListFrames(images.folder, images.pattern));
  }
  sequence.times_from_file = !file_times.empty();
  sequence.times = FrameOffsets(images, std::move(file_times), file_rate, sequence.frames.size());
  for (double& t : sequence.times) t += images.time_of_first_frame;
  return sequence;
}

}  // namespace rocklab::dic
