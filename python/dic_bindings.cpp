// rocklab.dic.track for Python: the tracker of `rocklab dic track` on the frames the config names
// or on frames given as numpy arrays, with the fields back as arrays of (frames, rows, cols).
#include "python/dic_bindings.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "dic/config.hpp"
#include "dic/crack.hpp"
#include "dic/output.hpp"
#include "dic/sequence.hpp"
#include "dic/tracker.hpp"
#include "python/convert.hpp"

namespace py = pybind11;

namespace rocklab::python {
namespace {

// Frames given as 2-D arrays of one shape (bit depth 16 for uint16 ones, else 8), with their
// times: given, else time_of_first_frame + k / frame_rate, else the frame index k.
dic::Sequence SequenceOf(const py::list& frames, const py::object& times,
                         const dic::ImagesOptions& images) {
  dic::Sequence s;
  for (const py::handle& f : frames) {
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(f);
    if (!a || a.ndim() != 2) throw py::value_error("frames: each frame a 2-D array of grey levels");
    dic::Image im;
    im.height = static_cast<int>(a.shape(0));
    im.width = static_cast<int>(a.shape(1));
    im.bit_depth = py::isinstance<py::array_t<std::uint16_t>>(f) ? 16 : 8;
    im.pixels.assign(a.data(), a.data() + a.size());
    if (!s.frames.empty() && (im.width != s.frames[0].width || im.height != s.frames[0].height))
      throw py::value_error("frames: every frame of the first one's shape");
    s.frames.push_back(std::move(im));
  }
  if (s.frames.size() < 2) throw py::value_error("frames: at least two frames");
  if (!times.is_none()) {
    s.times = times.cast<std::vector<double>>();
    s.times_from_file = true;
    if (s.times.size() != s.frames.size()) throw py::value_error("times: one a frame");
    return s;
  }
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    const double t =
        images.frame_rate ? static_cast<double>(k) / *images.frame_rate : static_cast<double>(k);
    s.times.push_back(images.time_of_first_frame + t);
  }
  return s;
}

// The grid's shape: (rows, cols) when every grid point is there, else (N).
struct Grid {
  std::vector<py::ssize_t> shape;
  py::ssize_t frames = 0;
  // A frame-major F x N field as (frames, rows, cols), or (frames, N).
  py::array Field(std::vector<double>&& v) const {
    std::vector<py::ssize_t> s = {frames};
    s.insert(s.end(), shape.begin(), shape.end());
    return Array(std::move(v)).reshape(s);
  }
};

py::dict FieldsDict(dic::TrackResult& r) {
  Grid g;
  g.frames = r.frames;
  const auto n = static_cast<py::ssize_t>(r.points());
  if (py::ssize_t{r.rows} * r.cols == n)
    g.shape = {r.rows, r.cols};
  else
    g.shape = {n};
  py::dict d;
  d["x"] = Array(std::move(r.x)).reshape(g.shape);
  d["y"] = Array(std::move(r.y)).reshape(g.shape);
  for (auto [name, field] : {std::pair{"u", &r.u},
                             {"v", &r.v},
                             {"zncc", &r.zncc},
                             {"sigma_u", &r.sigma_u},
                             {"sigma_v", &r.sigma_v},
                             {"exx", &r.exx},
                             {"eyy", &r.eyy},
                             {"exy", &r.exy},
                             {"e1", &r.e1},
                             {"e2", &r.e2}})
    d[name] = g.Field(std::move(*field));
  std::vector<double> valid(r.valid.begin(), r.valid.end());
  d["valid"] = g.Field(std::move(valid)).attr("astype")("bool");
  d["noise"] = Array(std::move(r.noise));
  return d;
}

py::dict Track(const std::optional<std::string>& path, const std::string& text,
               const std::string& name, const std::string& base_dir, const py::object& frames) {
  const auto config = ReadConfig<dic::DicConfig>(path, text, name, base_dir);
  const dic::Sequence sequence =
      frames.is_none() ? dic::LoadSequence(config.images)
                       : SequenceOf(frames.attr("__getitem__")("frames").cast<py::list>(),
                                    frames.attr("get")("times"), config.images);
  core::NullProgress progress;
  dic::TrackResult track;
  dic::CrackResult crack;
  {
    py::gil_scoped_release release;
    track = dic::Track(config, sequence.frames, progress);
    crack = dic::DetectCrack(track, config.crack);
  }
  py::dict out;
  out["results"] = ToPython(dic::TrackResults(sequence, track, crack));
  out["config"] = ToPython(core::ConfigToJson(config));
  out["times"] = sequence.times;
  out["fields"] = FieldsDict(track);
  return out;
}

// The config's frames as numpy arrays of their own depth (uint8, or uint16 for 16-bit files),
// with their times.
py::dict Frames(const std::optional<std::string>& path, const std::string& text,
                const std::string& name, const std::string& base_dir) {
  const auto config = ReadConfig<dic::DicConfig>(path, text, name, base_dir);
  dic::Sequence s;
  {
    py::gil_scoped_release release;
    s = dic::LoadSequence(config.images);
  }
  py::list frames;
  for (const dic::Image& im : s.frames) {
    const std::vector<py::ssize_t> shape = {im.height, im.width};
    if (im.bit_depth > 8) {
      py::array_t<std::uint16_t> a(shape);
      std::copy(im.pixels.begin(), im.pixels.end(), a.mutable_data());
      frames.append(std::move(a));
    } else {
      py::array_t<std::uint8_t> a(shape);
      std::copy(im.pixels.begin(), im.pixels.end(), a.mutable_data());
      frames.append(std::move(a));
    }
  }
  py::dict out;
  out["frames"] = std::move(frames);
  out["times"] = s.times;
  return out;
}

}  // namespace

void BindDic(py::module_& m) {
  m.def("dic_frames", &Frames, py::arg("path"), py::arg("text"), py::arg("name"),
        py::arg("base_dir"), "The frames [images] names, as arrays, with their times.");
  m.def("dic_track", &Track, py::arg("path"), py::arg("text"), py::arg("name"), py::arg("base_dir"),
        py::arg("frames"),
        "Tracks the config's frames, or {'frames': [2-D arrays], 'times': [s] or None}.");
}

}  // namespace rocklab::python
