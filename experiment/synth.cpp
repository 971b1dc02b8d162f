#include "experiment/synth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dic/config.hpp"
#include "dic/synth.hpp"
#include "dic/synth_config.hpp"
#include "experiment/series.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"

namespace rocklab::experiment {

namespace {

core::InputError KeyError(const std::string& config, const std::string& key,
                          const std::string& what, const std::string& expected) {
  return core::InputError(core::Error{core::Location{config, 0, 0, key}, what, expected});
}

// The true histories on the specimen clock: the peak, and the crack when the stress first
// reaches `fraction` of the peak (interpolated between samples).
struct TrueHistory {
  std::size_t peak_index = 0;
  double peak = 0.0, time_of_peak = 0.0, strain_at_peak = 0.0, crack_time = 0.0, crack_stress = 0.0;
};

TrueHistory HistoryOf(const shpb::VirtualTest& test, double fraction) {
  TrueHistory h;
  h.peak_index = static_cast<std::size_t>(std::max_element(test.stress.begin(), test.stress.end()) -
                                          test.stress.begin());
  h.peak = test.stress[h.peak_index];
  h.time_of_peak = test.face_time[h.peak_index];
  h.strain_at_peak = test.strain[h.peak_index];
  h.crack_stress = fraction * h.peak;
  std::size_t ic = 0;
  while (test.stress[ic] < h.crack_stress) ++ic;
  h.crack_time = test.face_time[ic];
  if (ic > 0) {
    const double f =
        (h.crack_stress - test.stress[ic - 1]) / (test.stress[ic] - test.stress[ic - 1]);
    h.crack_time = test.face_time[ic - 1] + f * (test.face_time[ic] - test.face_time[ic - 1]);
  }
  return h;
}

void CheckSpeckleShows(const ExperimentSynthConfig& config, const dic::SpeckleSynthConfig& speckle,
                       bool disc) {
  const dic::FieldKind field_kind = disc ? dic::FieldKind::kBrazilian : dic::FieldKind::kStrain;
  if (speckle.field.kind != field_kind) {
    throw KeyError(config.speckle.string(), "field.kind",
                   fmt::format("field.kind = \"{}\" does not show a {} (the bar config's specimen)",
                               core::EnumToString(speckle.field.kind), disc ? "disc" : "cylinder"),
                   fmt::format("field.kind = \"{}\"", core::EnumToString(field_kind)));
  }
  if (!speckle.crack.enabled) {
    throw KeyError(config.speckle.string(), "crack.enabled", "a virtual experiment needs its crack",
                   "crack.enabled = true");
  }
}

// The first frame at or after the crack; InputError when the frames miss the peak or the crack.
int OnsetFrame(const ExperimentSynthConfig& config, const std::string& name, const TrueHistory& h,
               int frames, double rate) {
  const auto time_of = [&](int k) { return config.trigger_offset + k / rate; };
  if (time_of(frames - 1) < std::max(h.time_of_peak, h.crack_time)) {
    throw KeyError(
        name, "trigger_offset",
        fmt::format(
            "the {} frames at {:.6g} fps end at {:.4g} us, before the stress peak at {:.4g} us",
            frames, rate, 1e6 * time_of(frames - 1), 1e6 * h.time_of_peak),
        "more frames, or an earlier trigger_offset");
  }
  int onset = 0;
  while (time_of(onset) < h.crack_time) ++onset;
  if (onset < 1) {
    throw KeyError(name, "trigger_offset",
                   fmt::format("frame 0 at {:.4g} us comes after the crack at {:.4g} us",
                               1e6 * time_of(0), 1e6 * h.crack_time),
                   "a trigger_offset before the crack, so that frame 0 shows the specimen whole");
  }
  return onset;
}

// The camera's track config with the lab's virtual gauges: across and along the loaded diameter
// of the disc (the one along it off the crack line by a tenth of the radius), axial and lateral
// on the cylinder; the overlays show the strain across the crack (disc) or along the load.
dic::DicConfig CameraConfig(const dic::SpeckleSynthConfig& speckle, bool disc) {
  dic::DicConfig c = dic::TrackingConfig(speckle);
  const auto [cx, cy] = speckle.Centre();
  const double r =
      disc ? speckle.field.radius : 0.4 * std::min(speckle.camera.width, speckle.camera.height);
  const auto gauge = [](const std::string& name, double x0, double y0, double x1, double y1) {
    const auto tenth = [](double v) {
      return std::round(10 * v) / 10;
    };  // the 0.1 px a person would write
    dic::GaugeOptions g;
    g.name = name;
    g.points = {{tenth(x0), tenth(y0)}, {tenth(x1), tenth(y1)}};
    return g;
  };
  if (disc) {
    c.gauge = {gauge("horizontal", cx - 0.4 * r, cy, cx + 0.4 * r, cy),
               gauge("vertical", cx + 0.1 * r, cy - 0.4 * r, cx + 0.1 * r, cy + 0.4 * r)};
  } else {
    c.gauge = {gauge("axial", cx + 0.2 * r, cy - 0.6 * r, cx + 0.2 * r, cy + 0.6 * r),
               gauge("lateral", cx - 0.6 * r, cy + 0.3 * r, cx + 0.6 * r, cy + 0.3 * r)};
  }
  c.output.field = disc ? dic::OverlayField::kExx : dic::OverlayField::kEyy;
  return c;
}

}  // namespace

VirtualTruth WriteVirtualExperiment(const ExperimentSynthConfig& config,
                                    const std::string& config_name, const core::OutputFolder& out) {
  const auto bar = core::LoadConfig<shpb::SynthConfig>(config.bar);
  auto speckle = core::LoadConfig<dic::SpeckleSynthConfig>(config.speckle);
  const bool disc = bar.specimen.kind == shpb::SpecimenKind::kDisc;
  CheckSpeckleShows(config, speckle, disc);
  const shpb::VirtualTest test = shpb::RunVirtualTest(bar);
  const TrueHistory h = HistoryOf(test, config.crack_stress_fraction);
  const int frames = speckle.frames;
  const double rate = speckle.camera.frame_rate;
  const int onset = OnsetFrame(config, config_name, h, frames, rate);
  const auto time_of = [&](int k) { return config.trigger_offset + k / rate; };
  // The field follows the specimen: the disc's elastic field grows with its load (full size at
  // the peak stress, sigma_t / E at the centre); the cylinder's homogeneous strain is the
  // specimen's strain (full size at the strain of the peak, compression along y).
  if (disc) {
    speckle.field.tensile_strain = h.peak / bar.material.youngs_modulus;
  } else {
    speckle.field.strain = {speckle.field.poisson * h.strain_at_peak, -h.strain_at_peak, 0.0};
  }
  dic::CrackOptions crack = speckle.crack;
  crack.onset_frame = onset;
  std::vector<double> scale(static_cast<std::size_t>(frames)), opening(scale.size());
  for (int k = 0; k < frames; ++k) {
    const double t = time_of(k);
    const double s = disc ? Interpolate(test.face_time, test.stress, t) / h.peak
                          : Interpolate(test.face_time, test.strain, t) / h.strain_at_peak;
    scale[static_cast<std::size_t>(k)] =
        std::isfinite(s) ? std::max(0.0, s) : (t < test.face_time.front() ? 0.0 : 1.0);
    opening[static_cast<std::size_t>(k)] = crack.OpeningAt(k, frames);
  }

  {
    auto sub = core::OutputFolder::Begin(out.File("bar"), false);
    shpb::WriteVirtualTest(sub, bar, test);
    sub.Commit();
  }
  {
    auto sub = core::OutputFolder::Begin(out.File("camera"), false);
    dic::RenderSpeckle(speckle, scale, opening, sub, false);
    core::WriteFileAtomic(sub.File("dic.toml"), dic::TrackingToml(CameraConfig(speckle, disc)));
    sub.Commit();
  }
  ExperimentConfig run{"bar/shpb.toml", "camera/dic.toml", rate, config.trigger_offset};
  core::WriteFileAtomic(
      out.File("experiment.toml"),
      core::ConfigToToml(
          run, fmt::format("The virtual experiment written by `rocklab synth experiment {}`.\n"
                           "Run it: rocklab experiment experiment.toml --out DIR",
                           config_name)));
  const nlohmann::json bar_truth = shpb::TruthSummary(test, bar);
  nlohmann::json truth = {{"specimen", disc ? "disc" : "cylinder"},
                          {"peak_stress_Pa", h.peak},
                          {"time_of_peak_s", h.time_of_peak},
                          {"strain_at_peak", h.strain_at_peak},
                          {"strain_rate_plateau_per_s", bar_truth["strain_rate_plateau_per_s"]},
                          {"crack_time_s", h.crack_time},
                          {"crack_damage_stress_Pa", h.crack_stress},
                          {"crack_damage_ratio", config.crack_stress_fraction},
                          {"crack_onset_frame", onset},
                          {"crack_onset_frame_time_s", time_of(onset)},
                          {"frames", frames},
                          {"frame_interval_s", 1.0 / rate},
                          {"first_frame_time_s", time_of(0)},
                          {"field_scale", scale},
                          {"crack_opening_px", opening}};
  core::WriteSummary(out, "synth experiment", truth, core::ConfigToJson(config));
  return VirtualTruth{h.peak, h.time_of_peak, h.crack_time, h.crack_stress, onset, frames};
}

}  // namespace rocklab::experiment
