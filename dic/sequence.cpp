#include "dic/sequence.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/machine.hpp"
#include "dic/cine.hpp"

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
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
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

std::vector<std::filesystem::path> ListFrames(const std::filesystem::path& folder, const std::string& pattern) {
  if (!std::filesystem::is_directory(folder)) {
    throw core::InputError(core::Error{core::Location{folder.string(), 0, 0, "images.folder"}, "no such folder of frames",
                                       "an existing folder"});
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.is_regular_file() && WildcardMatch(pattern, e.path().filename().string())) files.push_back(e.path());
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
      const double bytes = 4.0 * (static_cast<double>(files.size()) + 3) * frames[0].width * frames[0].height;
      if (bytes > 0.7 * core::PhysicalMemoryBytes()) {
        throw core::InputError(core::Error{core::Location{f.parent_path().string(), 0, 0, "images.pattern"},
                                           fmt::format("{} frames of {} x {} px need {}, more than this machine can give", files.size(),
                                                       frames[0].width, frames[0].height, core::ByteText(bytes)),
                                           "fewer frames (a pattern that picks some)"});
      }
    }
    const Image& a = frames.front();
    const Image& b = frames.back();
    if (b.width != a.width || b.height != a.height || b.bit_depth != a.bit_depth) {
      throw core::InputError(core::Error{
          core::Location{f.string(), 0, 0, {}},
          fmt::format("frame of {}x{} px, {} bit", b.width, b.height, b.bit_depth),
          fmt::format("the size and depth of frame 0 ({}x{} px, {} bit)", a.width, a.height, a.bit_depth)});
    }
  }
  return frames;
}

std::vector<Image> LoadSequence(const ImagesOptions& images) {
  std::string ext = images.file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".cine") {
    CineMovie movie = ReadCine(images.file);
    if (movie.frame_rate > 0 && std::abs(images.frame_rate / movie.frame_rate - 1.0) > 1e-6) {
      throw core::InputError(core::Error{core::Location{images.file.string(), 0, 0, "images.frame_rate"},
                                         fmt::format("images.frame_rate = {} 1/s, but the cine's SETUP says {} 1/s", images.frame_rate,
                                                     movie.frame_rate),
                                         "the camera's frame rate (or a cine re-timed on purpose: fix its SETUP)"});
    }
    if (movie.frames.size() < 2) {
      throw core::InputError(core::Error{core::Location{images.file.string(), 0, 0, "images.file"},
                                         fmt::format("{} frame(s) in the cine", movie.frames.size()), "a reference frame and at least one more"});
    }
    return std::move(movie.frames);
  }
  if (!images.file.empty()) return LoadSequenceFile(images.file);
  return LoadFrames(ListFrames(images.folder, images.pattern));
}

}  // namespace rocklab::dic
