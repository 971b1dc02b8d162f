#include "apps/dic_command.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/hdf5_io.hpp"
#include "core/output_folder.hpp"
#include "core/plot.hpp"
#include "dic/config.hpp"
#include "dic/crack.hpp"
#include "dic/sequence.hpp"
#include "dic/synth_config.hpp"
#include "dic/tracker.hpp"

namespace rocklab::apps {

namespace {

void WriteFields(const core::OutputFolder& out, const dic::DicConfig& config, const dic::Sequence& sequence, const dic::TrackResult& r,
                 const dic::CrackResult& crack) {
  core::H5Writer h5(out.File("fields.h5"));
  const std::size_t n = r.points(), f = static_cast<std::size_t>(r.frames);
  h5.Write<double>("/x", r.x, {n}, "px", "reference x of each point");
  h5.Write<double>("/y", r.y, {n}, "px", "reference y of each point");
  h5.Write<double>("/u", r.u, {f, n}, "px", "horizontal displacement from frame 0");
  h5.Write<double>("/v", r.v, {f, n}, "px", "vertical displacement from frame 0");
  if (config.images.pixel_size) {
    h5.Write<double>("/u_mm", core::Scaled(r.u, 1e3 * *config.images.pixel_size), {f, n}, "mm", "horizontal displacement from frame 0");
    h5.Write<double>("/v_mm", core::Scaled(r.v, 1e3 * *config.images.pixel_size), {f, n}, "mm", "vertical displacement from frame 0");
    h5.SetAttribute("/", "pixel_size_m", *config.images.pixel_size);
  }
  h5.Write<double>("/time", sequence.times, {f}, "s",
                   sequence.times_from_file ? "each frame's time on the gauge clock, from the file's own frame times"
                                            : "each frame's time on the gauge clock, from images.frame_rate");
  const std::string measure(core::EnumToString(r.strain_measure));
  h5.Write<double>("/exx", r.exx, {f, n}, "", measure + " strain exx");
  h5.Write<double>("/eyy", r.eyy, {f, n}, "", measure + " strain eyy");
  h5.Write<double>("/exy", r.exy, {f, n}, "", measure + " strain exy (tensor shear)");
  h5.Write<double>("/sigma_u", r.sigma_u, {f, n}, "px", "standard deviation of u from the image noise");
  h5.Write<double>("/sigma_v", r.sigma_v, {f, n}, "px", "standard deviation of v from the image noise");
  h5.Write<double>("/noise", r.noise, {f}, "grey levels", "image noise estimated from the matches' residuals");
  h5.Write<double>("/e1", r.e1, {f, n}, "", "major principal strain");
  h5.Write<double>("/e2", r.e2, {f, n}, "", "minor principal strain");
  h5.Write<std::uint8_t>("/crack", crack.flagged, {f, n}, "", "1: flagged as cracked (correlation lost or a displacement jump)");
  std::vector<std::int32_t> reference(r.reference_frame.begin(), r.reference_frame.end());
  h5.Write<std::int32_t>("/reference_frame", reference, {f}, "", "the frame each frame was matched against");
  h5.Write<double>("/zncc", r.zncc, {f, n}, "", "zero-mean normalised cross-correlation");
  std::vector<std::uint8_t> valid(r.valid.begin(), r.valid.end());
  h5.Write<std::uint8_t>("/valid", valid, {f, n}, "", "1: displacement and strain valid");
  std::vector<std::int32_t> status(r.status.size());
  for (std::size_t i = 0; i < status.size(); ++i) status[i] = static_cast<std::int32_t>(r.status[i]);
  h5.Write<std::int32_t>("/status", status, {f, n}, "",
                         "0 ok, 1 untextured, 2 leaves the image, 3 not converged, 4 low ZNCC, 5 not reached or outside the ROI, "
                         "6 lost when the reference moved, 7 inconsistent with its neighbours or the frame's correlation");
  h5.SetAttribute("/", "grid_cols", static_cast<double>(r.cols));
  h5.SetAttribute("/", "grid_rows", static_cast<double>(r.rows));
  h5.SetAttribute("/", "grid_step_px", r.step);
  h5.Commit();
}

}  // namespace

TrackOutcome TrackInto(const dic::DicConfig& config, const dic::Sequence& sequence, const core::OutputFolder& out,
                       core::Progress& progress) {
  TrackOutcome outcome{dic::Track(config, sequence.frames, progress), {}, {}};
  outcome.crack = dic::DetectCrack(outcome.track, config.crack);
  const dic::TrackResult& r = outcome.track;
  const dic::CrackResult& crack = outcome.crack;
  WriteFields(out, config, sequence, r, crack);

  const std::size_t n = r.points();
  const auto time_of = [&sequence](int f) { return sequence.times[static_cast<std::size_t>(f)]; };
  std::vector<double> frame_index(static_cast<std::size_t>(r.frames)), time(frame_index.size());
  for (std::size_t f = 0; f < frame_index.size(); ++f) {
    frame_index[f] = static_cast<double>(f);
    time[f] = time_of(static_cast<int>(f));
  }
  std::vector<core::CsvOutColumn> cols = {{"frame", frame_index}, {"time_s", time}};
  for (std::size_t g = 0; g < config.gauge.size(); ++g) cols.push_back({config.gauge[g].name, r.gauges[g]});
  core::WriteCsv(out.File("gauges.csv"), cols);

  std::size_t roi_points = 0, valid = 0;
  double zncc = 0;
  for (int f = 1; f < r.frames; ++f) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k]) continue;
      ++roi_points;
      const std::size_t i = static_cast<std::size_t>(f) * n + k;
      if (r.status[i] == dic::PointStatus::kOk) {
        ++valid;
        zncc += r.zncc[i];
      }
    }
  }
  nlohmann::json& results = outcome.results;
  results = {{"frames", r.frames},
                            {"points", std::count(r.in_roi.begin(), r.in_roi.end(), 1)},
                            {"valid_fraction", roi_points ? static_cast<double>(valid) / static_cast<double>(roi_points) : 0.0},
                            {"mean_zncc", valid ? zncc / static_cast<double>(valid) : 0.0},
                            {"reference_updates", std::set<int>(r.reference_frame.begin(), r.reference_frame.end()).size() - 1}};
  if (crack.onset_frame) {
    results["crack_onset_frame"] = *crack.onset_frame;
    results["crack_onset_time_s"] = time_of(*crack.onset_frame);
    results["crack_onset_points"] = crack.onset_points;
    results["crack_onset_length_px"] = crack.onset_length;
  } else {
    results["crack_onset_frame"] = nullptr;
    results["crack_onset_time_s"] = nullptr;
  }
  core::WriteSummary(out, "dic track", results, core::ConfigToJson(config));

  // Overlays of the chosen field on the chosen frames (default: the last, and around the crack onset).
  std::vector<int> shown = config.output.frames;
  if (shown.empty()) {
    if (crack.onset_frame) {
      if (*crack.onset_frame > 1) shown.push_back(*crack.onset_frame - 1);
      shown.push_back(*crack.onset_frame);
    }
    if (std::find(shown.begin(), shown.end(), r.frames - 1) == shown.end()) shown.push_back(r.frames - 1);
  }
  const std::string& name = config.output.field;
  const std::map<std::string, const std::vector<double>*> fields = {
      {"u", &r.u}, {"v", &r.v}, {"exx", &r.exx}, {"eyy", &r.eyy}, {"exy", &r.exy}, {"e1", &r.e1}, {"e2", &r.e2}, {"zncc", &r.zncc}};
  const std::vector<double>& field = *fields.at(name);
  const bool displacement = name == "u" || name == "v" || name == "zncc";
  const std::vector<dic::Image>& frames = sequence.frames;
  for (const int f : shown) {
    core::FieldOverlay overlay;
    const bool is_onset = crack.onset_frame && f == *crack.onset_frame;
    overlay.title = fmt::format("{}, frame {} (t = {:.3g} us){}", name, f, 1e6 * time_of(f), is_onset ? ", crack onset" : "");
    overlay.label = displacement ? (name == "zncc" ? "ZNCC (-)" : name + " (px)") : name + " (-)";
    overlay.width = frames[0].width;
    overlay.height = frames[0].height;
    overlay.background.assign(frames[static_cast<std::size_t>(f)].pixels.begin(), frames[static_cast<std::size_t>(f)].pixels.end());
    overlay.field_cols = r.cols;
    overlay.field_rows = r.rows;
    overlay.origin_x = r.origin_x;
    overlay.origin_y = r.origin_y;
    overlay.step = r.step;
    const std::size_t base = static_cast<std::size_t>(f) * n;
    for (std::size_t k = 0; k < n; ++k) {
      const bool ok = displacement ? r.status[base + k] == dic::PointStatus::kOk : r.valid[base + k] != 0;
      overlay.field.push_back(ok ? field[base + k] : std::nan(""));
    }
    core::WriteFieldOverlay(overlay, out.File(fmt::format("{}_frame_{:04d}.png", name, f)));
  }
  return outcome;
}

namespace {

void RunTrack(const ConfigArgs& args, int threads, const AppContext& context) {
  auto config = core::LoadConfig<dic::DicConfig>(args.config);
  if (threads > 0) config.correlation.threads = threads;
  std::vector<std::filesystem::path> inputs = config.Inputs();
  inputs.emplace_back(args.config);
  core::CheckOutputApart(args.out, inputs);
  config.roi.LoadMask();
  const dic::Sequence sequence = dic::LoadSequence(config.images);
  const std::vector<dic::Image>& frames = sequence.frames;
  config.CheckFrames(frames.front().width, frames.front().height);
  for (const int f : config.output.frames) {
    if (f < 0 || static_cast<std::size_t>(f) >= frames.size()) {
      throw core::InputError(core::Error{core::Location{args.config, 0, 0, "output.frames"},
                                         fmt::format("frame {} is not in the {}-frame sequence", f, frames.size()),
                                         fmt::format("frames from 0 to {}", frames.size() - 1)});
    }
  }
  auto out = core::OutputFolder::Begin(args.out, context.force, inputs);
  auto progress = context.MakeProgress();
  const TrackOutcome outcome = TrackInto(config, sequence, out, *progress);
  const dic::TrackResult& r = outcome.track;
  const dic::CrackResult& crack = outcome.crack;
  const nlohmann::json& results = outcome.results;
  const auto time_of = [&sequence](int f) { return sequence.times[static_cast<std::size_t>(f)]; };
  out.Commit();
  if (!context.quiet) {
    std::cout << fmt::format("{} frames, {} points, {:.1f} % valid, mean ZNCC {:.4f}\n", r.frames,
                             results["points"].get<long>(), 100.0 * results["valid_fraction"].get<double>(),
                             results["mean_zncc"].get<double>());
    if (crack.onset_frame) {
      std::cout << fmt::format("crack onset: frame {} (t = {:.6g} s), {} points over {:.0f} px\n", *crack.onset_frame,
                               time_of(*crack.onset_frame), crack.onset_points, crack.onset_length);
    } else {
      std::cout << "no crack detected\n";
    }
    std::cout << "results in " << out.final_path().string() << '\n';
  }
}

}  // namespace

std::string SpeckleTrackToml(const dic::SpeckleSynthConfig& c) {
  const auto [cx, cy] = c.Centre();
  const bool disc = c.field.kind == "brazilian";
  const double radius = disc ? 0.85 * c.field.radius : 0.4 * std::min(c.camera.width, c.camera.height);
  return fmt::format("# Track the frames written by `rocklab synth speckle`.\n[images]\nfolder = \"frames\"\n"
                     "pattern = \"frame_*.png\"\nframe_rate = {}\n\n[roi]\nshape = \"circle\"\n"
                     "center = [{}, {}]\nradius = {}\n\n[correlation]\nsubset_radius = 10\nstep = 5\n",
                     c.camera.frame_rate, cx, cy, radius);
}

std::array<double, 2> RenderSpeckle(const dic::SpeckleSynthConfig& c, const std::vector<double>& scale, const std::vector<double>& opening,
                                    const core::OutputFolder& out, bool truth_fields) {
  dic::SpeckleOptions o;
  o.width = c.camera.width;
  o.height = c.camera.height;
  o.bit_depth = c.camera.bit_depth;
  o.full_scale = c.camera.full_scale;
  o.noise = c.camera.noise;
  o.dot_sigma = c.camera.dot_sigma;
  o.density = c.camera.density;
  o.supersample = c.camera.supersample;
  o.seed = c.seed;
  const dic::SpecklePattern pattern(o);
  std::filesystem::create_directories(out.File("frames"));
  const auto [cx, cy] = c.Centre();
  const auto frames = static_cast<std::size_t>(c.frames);
  ROCKLAB_CHECK(scale.size() == frames && opening.size() == frames, "one scale and one opening per frame");
  const std::size_t w = static_cast<std::size_t>(o.width), h = static_cast<std::size_t>(o.height);
  std::vector<float> tu(truth_fields ? frames * w * h : 0), tv(tu.size());
  dic::CrackOpening crack;
  crack.x = cx;
  const double half = c.crack.length > 0 ? 0.5 * c.crack.length : static_cast<double>(o.height);
  crack.y0 = cy - half;
  crack.y1 = cy + half;
  crack.intensity = c.crack.intensity;
  for (std::size_t f = 0; f < frames; ++f) {
    const auto field = c.field.At(scale[f], cx, cy);
    crack.opening = opening[f];
    dic::SaveImage(pattern.Render(field, f, &crack), out.File(fmt::format("frames/frame_{:04d}.png", f)));
    for (std::size_t y = 0; truth_fields && y < h; ++y) {
      for (std::size_t x = 0; x < w; ++x) {
        const auto d = field(static_cast<double>(x), static_cast<double>(y));
        const std::size_t i = (f * h + y) * w + x;
        tu[i] = static_cast<float>(d[0] + crack.Jump(static_cast<double>(x), static_cast<double>(y)));
        tv[i] = static_cast<float>(d[1]);
      }
    }
  }
  if (truth_fields) {
    core::H5Writer h5(out.File("truth.h5"));
    h5.Write<double>("/scale", scale, {frames}, "", "fraction of the field's full size per frame");
    h5.Write<float>("/u", tu, {frames, h, w}, "px",
                    "true horizontal displacement of the material point at each reference pixel");
    h5.Write<float>("/v", tv, {frames, h, w}, "px", "true vertical displacement");
    h5.Write<double>("/crack_opening", opening, {frames}, "px", "crack opening per frame (0: closed or no crack)");
    h5.Commit();
  }
  return {crack.y0, crack.y1};
}

namespace {

void RunSynth(const ConfigArgs& args, const AppContext& context) {
  const auto c = core::LoadConfig<dic::SpeckleSynthConfig>(args.config);
  auto out = core::OutputFolder::Begin(args.out, context.force, {args.config});
  std::vector<double> scale(static_cast<std::size_t>(c.frames)), opening(scale.size());
  for (std::size_t f = 0; f < scale.size(); ++f) {
    scale[f] = static_cast<double>(f) / static_cast<double>(c.frames - 1);
    opening[f] = c.crack.OpeningAt(static_cast<int>(f), c.frames);
  }
  const auto [cx, cy] = c.Centre();
  const auto [y0, y1] = RenderSpeckle(c, scale, opening, out);
  core::WriteFileAtomic(out.File("dic.toml"), SpeckleTrackToml(c));
  nlohmann::json truth = {{"frames", c.frames}};
  if (c.crack.enabled) {
    truth["crack_onset_frame"] = c.crack.onset_frame;
    truth["crack_onset_time_s"] = c.crack.onset_frame / c.camera.frame_rate;
    truth["crack_line"] = {{"x", cx}, {"y0", y0}, {"y1", y1}};
  }
  core::WriteSummary(out, "synth speckle", truth, core::ConfigToJson(c));
  out.Commit();
  if (!context.quiet) {
    std::cout << "track it with: rocklab dic track " << (out.final_path() / "dic.toml").string() << " --out DIR\n";
  }
}

}  // namespace

void RegisterDic(CLI::App& app, AppContext& context) {
  CLI::App* dic = app.add_subcommand("dic", "Digital image correlation of high-speed frames");
  dic->require_subcommand(1)->fallthrough();
  static int threads = 0;
  CLI::App* track = AddConfigCommand(*dic, "track", "Displacement and strain fields, gauges, on every frame", "dic config (TOML)",
                                     [&context](const ConfigArgs& args) { RunTrack(args, threads, context); });
  track->add_option("--threads", threads, "matching threads (0: correlation.threads, or one per core)")->capture_default_str();
}

void RegisterSynthSpeckle(CLI::App& synth, AppContext& context) {
  AddConfigCommand(synth, "speckle", "Speckle frames with a known displacement field", "synth config (TOML)",
                   [&context](const ConfigArgs& args) { RunSynth(args, context); });
}

}  // namespace rocklab::apps
