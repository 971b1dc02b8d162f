#include "apps/dic_command.hpp"

#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/hdf5_io.hpp"
#include "core/output_folder.hpp"
#include "core/plot.hpp"
#include "dic/config.hpp"
#include "dic/sequence.hpp"
#include "dic/synth_config.hpp"
#include "dic/tracker.hpp"

namespace rocklab::apps {

namespace {

void WriteFields(const core::OutputFolder& out, const dic::TrackResult& r) {
  core::H5Writer h5(out.File("fields.h5"));
  const std::size_t n = r.points(), f = static_cast<std::size_t>(r.frames);
  h5.Write<double>("/x", r.x, {n}, "px", "reference x of each point");
  h5.Write<double>("/y", r.y, {n}, "px", "reference y of each point");
  h5.Write<double>("/u", r.u, {f, n}, "px", "horizontal displacement from frame 0");
  h5.Write<double>("/v", r.v, {f, n}, "px", "vertical displacement from frame 0");
  h5.Write<double>("/exx", r.exx, {f, n}, "", "Green-Lagrange strain exx");
  h5.Write<double>("/eyy", r.eyy, {f, n}, "", "Green-Lagrange strain eyy");
  h5.Write<double>("/exy", r.exy, {f, n}, "", "Green-Lagrange strain exy");
  h5.Write<double>("/zncc", r.zncc, {f, n}, "", "zero-mean normalised cross-correlation");
  std::vector<std::uint8_t> valid(r.valid.begin(), r.valid.end());
  h5.Write<std::uint8_t>("/valid", valid, {f, n}, "", "1: displacement and strain valid");
  std::vector<std::int32_t> status(r.status.size());
  for (std::size_t i = 0; i < status.size(); ++i) status[i] = static_cast<std::int32_t>(r.status[i]);
  h5.Write<std::int32_t>("/status", status, {f, n}, "",
                         "0 ok, 1 untextured, 2 leaves the image, 3 not converged, 4 low ZNCC, 5 not reached or outside the ROI");
  h5.SetAttribute("/", "grid_cols", static_cast<double>(r.cols));
  h5.SetAttribute("/", "grid_rows", static_cast<double>(r.rows));
  h5.SetAttribute("/", "grid_step_px", r.step);
  h5.Commit();
}

void RunTrack(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<dic::DicConfig>(args.config);
  const auto files = dic::ListFrames(config.images.folder, config.images.pattern);
  const auto frames = dic::LoadFrames(files);
  auto out = core::OutputFolder::Begin(args.out, context.force);
  auto progress = context.MakeProgress();
  const dic::TrackResult r = dic::Track(config, frames, *progress);
  WriteFields(out, r);

  const std::size_t n = r.points();
  std::vector<double> frame_index(static_cast<std::size_t>(r.frames)), time(frame_index.size());
  for (std::size_t f = 0; f < frame_index.size(); ++f) {
    frame_index[f] = static_cast<double>(f);
    time[f] = config.images.time_of_first_frame + static_cast<double>(f) / config.images.frame_rate;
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
  nlohmann::json results = {{"frames", r.frames},
                            {"points", std::count(r.in_roi.begin(), r.in_roi.end(), 1)},
                            {"valid_fraction", roi_points ? static_cast<double>(valid) / static_cast<double>(roi_points) : 0.0},
                            {"mean_zncc", valid ? zncc / static_cast<double>(valid) : 0.0}};
  core::WriteSummary(out, "dic track", results, core::ConfigToJson(config));

  // eyy on the last frame over the reference image.
  core::FieldOverlay overlay;
  overlay.title = fmt::format("eyy, frame {}", r.frames - 1);
  overlay.label = "eyy (-)";
  overlay.width = frames[0].width;
  overlay.height = frames[0].height;
  overlay.background.assign(frames[0].pixels.begin(), frames[0].pixels.end());
  overlay.field_cols = r.cols;
  overlay.field_rows = r.rows;
  overlay.origin_x = r.origin_x;
  overlay.origin_y = r.origin_y;
  overlay.step = r.step;
  const std::size_t last = static_cast<std::size_t>(r.frames - 1) * n;
  for (std::size_t k = 0; k < n; ++k) overlay.field.push_back(r.valid[last + k] ? r.eyy[last + k] : std::nan(""));
  core::WriteFieldOverlay(overlay, out.File("eyy_last_frame.png"));
  out.Commit();
  if (!context.quiet) {
    std::cout << fmt::format("{} frames, {} points, {:.1f} % valid, mean ZNCC {:.4f}\n", r.frames,
                             results["points"].get<long>(), 100.0 * results["valid_fraction"].get<double>(),
                             results["mean_zncc"].get<double>());
    std::cout << "results in " << out.final_path().string() << '\n';
  }
}

void RunSynth(const ConfigArgs& args, const AppContext& context) {
  const auto c = core::LoadConfig<dic::SpeckleSynthConfig>(args.config);
  auto out = core::OutputFolder::Begin(args.out, context.force);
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
  const double cx = 0.5 * (o.width - 1), cy = 0.5 * (o.height - 1);
  const auto frames = static_cast<std::size_t>(c.frames);
  std::vector<float> tu(frames * o.width * o.height), tv(tu.size());
  for (std::size_t f = 0; f < frames; ++f) {
    const auto field = c.field.At(static_cast<double>(f) / static_cast<double>(frames - 1), cx, cy);
    dic::SaveImage(pattern.Render(field, f), out.File(fmt::format("frames/frame_{:04d}.png", f)));
    for (int y = 0; y < o.height; ++y) {
      for (int x = 0; x < o.width; ++x) {
        const auto d = field(x, y);
        const std::size_t i = (f * o.height + y) * o.width + x;
        tu[i] = static_cast<float>(d[0]);
        tv[i] = static_cast<float>(d[1]);
      }
    }
  }
  core::H5Writer h5(out.File("truth.h5"));
  h5.Write<float>("/u", tu, {frames, static_cast<std::size_t>(o.height), static_cast<std::size_t>(o.width)}, "px",
                  "true horizontal displacement of the material point at each reference pixel");
  h5.Write<float>("/v", tv, {frames, static_cast<std::size_t>(o.height), static_cast<std::size_t>(o.width)}, "px",
                  "true vertical displacement");
  h5.Commit();
  const double radius = 0.4 * std::min(o.width, o.height);
  core::WriteFileAtomic(out.File("dic.toml"),
                        fmt::format("# Track the frames written by `rocklab synth speckle`.\n[images]\nfolder = \"frames\"\n"
                                    "pattern = \"frame_*.png\"\nframe_rate = {}\n\n[roi]\nshape = \"circle\"\n"
                                    "center = [{}, {}]\nradius = {}\n\n[correlation]\nsubset_radius = 10\nstep = 5\n",
                                    c.camera.frame_rate, cx, cy, radius));
  core::WriteSummary(out, "synth speckle", {{"frames", c.frames}}, core::ConfigToJson(c));
  out.Commit();
  if (!context.quiet) {
    std::cout << "track it with: rocklab dic track " << (out.final_path() / "dic.toml").string() << " --out DIR\n";
  }
}

}  // namespace

void RegisterDic(CLI::App& app, AppContext& context) {
  CLI::App* dic = app.add_subcommand("dic", "Digital image correlation of high-speed frames");
  dic->require_subcommand(1)->fallthrough();
  AddConfigCommand(*dic, "track", "Displacement and strain fields, gauges, on every frame", "dic config (TOML)",
                   [&context](const ConfigArgs& args) { RunTrack(args, context); });
}

void RegisterSynthSpeckle(CLI::App& synth, AppContext& context) {
  AddConfigCommand(synth, "speckle", "Speckle frames with a known displacement field", "synth config (TOML)",
                   [&context](const ConfigArgs& args) { RunSynth(args, context); });
}

}  // namespace rocklab::apps
