#include "dic/output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/csv.hpp"
#include "core/hdf5_io.hpp"
#include "core/plot.hpp"

namespace rocklab::dic {

namespace {

void WriteGauges(const core::OutputFolder& out, const DicConfig& config, const Sequence& sequence,
                 const TrackResult& r) {
  std::vector<double> frame_index(static_cast<std::size_t>(r.frames));
  for (std::size_t f = 0; f < frame_index.size(); ++f) frame_index[f] = static_cast<double>(f);
  std::vector<core::CsvOutColumn> cols = {{"frame", frame_index}, {"time_s", sequence.times}};
  for (std::size_t g = 0; g < config.gauge.size(); ++g)
    cols.push_back({config.gauge[g].name, r.gauges[g]});
  core::WriteCsv(out.File("gauges.csv"), cols);
}

// The frames overlaid: output.frames, or the last and those around the crack onset.
std::vector<int> ShownFrames(const DicConfig& config, const TrackResult& r,
                             const CrackResult& crack) {
  std::vector<int> shown = config.output.frames;
  if (shown.empty()) {
    if (crack.onset_frame) {
      if (*crack.onset_frame > 1) shown.push_back(*crack.onset_frame - 1);
      shown.push_back(*crack.onset_frame);
    }
    if (std::find(shown.begin(), shown.end(), r.frames - 1) == shown.end())
      shown.push_back(r.frames - 1);
  }
  return shown;
}

const std::vector<double>& FieldOf(const TrackResult& r, OverlayField field) {
  switch (field) {
    case OverlayField::kU:
      return r.u;
    case OverlayField::kV:
      return r.v;
    case OverlayField::kExx:
      return r.exx;
    case OverlayField::kEyy:
      return r.eyy;
    case OverlayField::kExy:
      return r.exy;
    case OverlayField::kE1:
      return r.e1;
    case OverlayField::kE2:
      return r.e2;
    case OverlayField::kZncc:
      return r.zncc;
  }
  return r.u;
}

void WriteOverlays(const core::OutputFolder& out, const DicConfig& config, const Sequence& sequence,
                   const TrackResult& r, const CrackResult& crack) {
  const std::size_t n = r.points();
  const OverlayField which = config.output.field;
  const std::string name(core::EnumToString(which));
  const std::vector<double>& field = FieldOf(r, which);
  // Displacements and ZNCC show where the match held; strains where their fit is valid.
  const bool displacement =
      which == OverlayField::kU || which == OverlayField::kV || which == OverlayField::kZncc;
  const std::vector<Image>& frames = sequence.frames;
  for (const int f : ShownFrames(config, r, crack)) {
    core::FieldOverlay overlay;
    const bool is_onset = crack.onset_frame && f == *crack.onset_frame;
    overlay.title = fmt::format("{}, frame {} (t = {:.3g} us){}", name, f,
                                1e6 * sequence.times[static_cast<std::size_t>(f)],
                                is_onset ? ", crack onset" : "");
    overlay.label =
        which == OverlayField::kZncc ? "ZNCC (-)" : name + (displacement ? " (px)" : " (-)");
    overlay.width = frames[0].width;
    overlay.height = frames[0].height;
    overlay.background.assign(frames[static_cast<std::size_t>(f)].pixels.begin(),
                              frames[static_cast<std::size_t>(f)].pixels.end());
    overlay.field_cols = r.cols;
    overlay.field_rows = r.rows;
    overlay.origin_x = r.origin_x;
    overlay.origin_y = r.origin_y;
    overlay.step = r.step;
    const std::size_t base = static_cast<std::size_t>(f) * n;
    for (std::size_t k = 0; k < n; ++k) {
      const bool ok =
          displacement ? r.status[base + k] == PointStatus::kOk : r.valid[base + k] != 0;
      overlay.field.push_back(ok ? field[base + k] : std::nan(""));
    }
    core::WriteFieldOverlay(overlay, out.File(fmt::format("{}_frame_{:04d}.png", name, f)));
  }
}

}  // namespace

void WriteFields(const core::OutputFolder& out, const DicConfig& config, const Sequence& sequence,
                 const TrackResult& r, const CrackResult& crack) {
  core::H5Writer h5(out.File("fields.h5"));
  const std::size_t n = r.points(), f = static_cast<std::size_t>(r.frames);
  h5.Write<double>("/x", r.x, {n}, "px", "reference x of each point");
  h5.Write<double>("/y", r.y, {n}, "px", "reference y of each point");
  h5.Write<double>("/u", r.u, {f, n}, "px", "horizontal displacement from frame 0");
  h5.Write<double>("/v", r.v, {f, n}, "px", "vertical displacement from frame 0");
  if (config.images.pixel_size) {
    h5.Write<double>("/u_mm", core::Scaled(r.u, 1e3 * *config.images.pixel_size), {f, n}, "mm",
                     "horizontal displacement from frame 0");
    h5.Write<double>("/v_mm", core::Scaled(r.v, 1e3 * *config.images.pixel_size), {f, n}, "mm",
                     "vertical displacement from frame 0");
    h5.SetAttribute("/", "pixel_size_m", *config.images.pixel_size);
  }
  h5.Write<double>("/time", sequence.times, {f}, "s",
                   sequence.times_from_file
                       ? "each frame's time on the gauge clock, from the file's own frame times"
                       : "each frame's time on the gauge clock, from images.frame_rate");
  const std::string measure(core::EnumToString(r.strain_measure));
  h5.Write<double>("/exx", r.exx, {f, n}, "", measure + " strain exx");
  h5.Write<double>("/eyy", r.eyy, {f, n}, "", measure + " strain eyy");
  h5.Write<double>("/exy", r.exy, {f, n}, "", measure + " strain exy (tensor shear)");
  h5.Write<double>("/sigma_u", r.sigma_u, {f, n}, "px",
                   "standard deviation of u from the image noise");
  h5.Write<double>("/sigma_v", r.sigma_v, {f, n}, "px",
                   "standard deviation of v from the image noise");
  h5.Write<double>("/noise", r.noise, {f}, "grey levels",
                   "image noise estimated from the matches' residuals");
  h5.Write<double>("/e1", r.e1, {f, n}, "", "major principal strain");
  h5.Write<double>("/e2", r.e2, {f, n}, "", "minor principal strain");
  h5.Write<std::uint8_t>("/crack", crack.flagged, {f, n}, "",
                         "1: flagged as cracked (correlation lost or a displacement jump)");
  std::vector<std::int32_t> reference(r.reference_frame.begin(), r.reference_frame.end());
  h5.Write<std::int32_t>("/reference_frame", reference, {f}, "",
                         "the frame each frame was matched against");
  h5.Write<double>("/zncc", r.zncc, {f, n}, "", "zero-mean normalised cross-correlation");
  std::vector<std::uint8_t> valid(r.valid.begin(), r.valid.end());
  h5.Write<std::uint8_t>("/valid", valid, {f, n}, "", "1: displacement and strain valid");
  std::vector<std::int32_t> status(r.status.size());
  for (std::size_t i = 0; i < status.size(); ++i)
    status[i] = static_cast<std::int32_t>(r.status[i]);
  h5.Write<std::int32_t>("/status", status, {f, n}, "",
                         "0 ok, 1 untextured, 2 leaves the image, 3 not converged, 4 low ZNCC, 5 "
                         "not reached or outside the ROI, "
                         "6 lost when the reference moved, 7 inconsistent with its neighbours or "
                         "the frame's correlation");
  h5.SetAttribute("/", "grid_cols", static_cast<double>(r.cols));
  h5.SetAttribute("/", "grid_rows", static_cast<double>(r.rows));
  h5.SetAttribute("/", "grid_step_px", r.step);
  h5.Commit();
}

nlohmann::json TrackResults(const Sequence& sequence, const TrackResult& r,
                            const CrackResult& crack) {
  const std::size_t n = r.points();
  std::size_t roi_points = 0, valid = 0;
  double zncc = 0;
  for (int f = 1; f < r.frames; ++f) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.in_roi[k]) continue;
      ++roi_points;
      const std::size_t i = static_cast<std::size_t>(f) * n + k;
      if (r.status[i] == PointStatus::kOk) {
        ++valid;
        zncc += r.zncc[i];
      }
    }
  }
  nlohmann::json results = {
      {"frames", r.frames},
      {"points", std::count(r.in_roi.begin(), r.in_roi.end(), 1)},
      {"valid_fraction",
       roi_points ? static_cast<double>(valid) / static_cast<double>(roi_points) : 0.0},
      {"mean_zncc", valid ? zncc / static_cast<double>(valid) : 0.0},
      {"reference_updates",
       std::set<int>(r.reference_frame.begin(), r.reference_frame.end()).size() - 1}};
  if (crack.onset_frame) {
    results["crack_onset_frame"] = *crack.onset_frame;
    results["crack_onset_time_s"] = sequence.times[static_cast<std::size_t>(*crack.onset_frame)];
    results["crack_onset_points"] = crack.onset_points;
    results["crack_onset_length_px"] = crack.onset_length;
  } else {
    results["crack_onset_frame"] = nullptr;
    results["crack_onset_time_s"] = nullptr;
  }
  return results;
}

TrackOutcome TrackAndWrite(const DicConfig& config, const Sequence& sequence,
                           const core::OutputFolder& out, core::Progress& progress) {
  TrackOutcome outcome{Track(config, sequence.frames, progress), {}, {}};
  outcome.crack = DetectCrack(outcome.track, config.crack);
  WriteFields(out, config, sequence, outcome.track, outcome.crack);
  WriteGauges(out, config, sequence, outcome.track);
  outcome.results = TrackResults(sequence, outcome.track, outcome.crack);
  core::WriteSummary(out, "dic track", outcome.results, core::ConfigToJson(config));
  WriteOverlays(out, config, sequence, outcome.track, outcome.crack);
  return outcome;
}

}  // namespace rocklab::dic
