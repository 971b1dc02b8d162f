// What the reduction's tests share: the thesis' bar set-up as a virtual test, its round trip
// through the files `rocklab synth shpb` writes, and the checks of issue 3's tolerances.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "shpb/reduce.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::shpb::reduce_test {

// A steel bar set-up like the thesis' (25 mm maraging steel bars), gauges 1.5 m and 0.5 m from
// the specimen, a 0.3 m striker at 12 m/s.
inline SynthConfig Base(SpecimenKind kind) {
  SynthConfig c;
  c.seed = 11;
  c.bars.youngs_modulus = 200e9;
  c.bars.density = 7850;
  c.bars.diameter = 0.025;
  c.bars.poisson_ratio = 0.29;
  c.gauges.incident_distance = 1.5;
  c.gauges.transmitted_distance = 0.5;
  c.specimen.kind = kind;
  c.specimen.diameter = kind == SpecimenKind::kDisc ? 0.04 : 0.02;
  if (kind == SpecimenKind::kDisc) {
    c.specimen.thickness = 0.016;
  } else {
    c.specimen.length = 0.02;
  }
  c.striker = {0.3, 12.0, 25e-6};
  c.material.law = MaterialLaw::kElasticDamage;
  c.material.youngs_modulus = kind == SpecimenKind::kDisc ? 8e9 : 60e9;
  c.material.peak_stress = kind == SpecimenKind::kDisc ? 20e6 : 200e6;
  c.recorder.sample_rate = 10e6;
  c.recorder.pre_trigger = 100e-6;
  c.recorder.duration = 1.2e-3;
  // The same signal-to-noise ratio on the transmitted bar for both: the disc transmits about a
  // third of the cylinder's force (20 kN against 63 kN), so its gauge noise is a third.
  c.recorder.noise = kind == SpecimenKind::kDisc ? 0.6e-6 : 2e-6;
  c.recorder.dispersion = true;
  return c;
}

struct RoundTrip {
  VirtualTest truth;
  nlohmann::json true_scalars;
  ShpbConfig config;
  BarRecord record;
  ReduceResult result;
};

// Runs the virtual test, lets `alter` add a lab's artefacts to what it recorded, writes it as
// `rocklab synth shpb` does, and reduces what was written with the config `edit` changes.
inline RoundTrip VirtualRoundTrip(const SynthConfig& synth,
                                  const std::function<void(ShpbConfig&)>& edit = {},
                                  const std::function<void(VirtualTest&)>& alter = {}) {
  testing::TempDir dir;
  RoundTrip run;
  run.truth = RunVirtualTest(synth);
  if (alter) alter(run.truth);
  run.true_scalars = TruthSummary(run.truth, synth);
  {
    auto out = core::OutputFolder::Begin(dir / "v", false);
    core::WriteCsv(out.File("signals.csv"), SignalColumns(run.truth));
    std::ofstream(out.File("shpb.toml")) << ReduceConfigToml(synth, "signals.csv");
    out.Commit();
  }
  run.config = core::LoadConfig<ShpbConfig>(dir / "v" / "shpb.toml");
  if (edit) edit(run.config);
  run.record = LoadRecord(run.config);
  run.result = Reduce(run.config, run.record);
  return run;
}

inline double Rel(double a, double b) { return std::abs(a / b - 1.0); }

// The work of the face forces on the virtual specimen, A_s l integral sigma d eps from its truth,
// up to time t (linear in the last part interval): what the specimen took up to then.
inline double TruthWorkUpTo(const RoundTrip& r, double t) {
  const VirtualTest& v = r.truth;
  double work = 0.0;
  for (std::size_t k = 1; k < v.face_time.size() && v.face_time[k - 1] < t; ++k) {
    const double f =
        std::min(1.0, (t - v.face_time[k - 1]) / (v.face_time[k] - v.face_time[k - 1]));
    const double stress = v.stress[k - 1] + f * (v.stress[k] - v.stress[k - 1]);
    work += 0.5 * (v.stress[k - 1] + stress) * f * (v.strain[k] - v.strain[k - 1]);
  }
  return work * r.config.specimen.Volume();
}

inline void ExpectRoundTrip(const RoundTrip& r) {
  const auto& t = r.true_scalars;
  EXPECT_LT(Rel(r.result.peak_stress, t["peak_stress_Pa"]), 0.01)
      << r.result.peak_stress << " vs " << t["peak_stress_Pa"];
  EXPECT_LT(Rel(r.result.plateau.mean, t["strain_rate_plateau_per_s"]), 0.02)
      << r.result.plateau.mean << " vs " << t["strain_rate_plateau_per_s"];
  EXPECT_LT(Rel(r.result.strain_at_peak, t["strain_at_peak"]), 0.03)
      << r.result.strain_at_peak << " vs " << t["strain_at_peak"];
}

// The round trips: peak within 1 %, plateau strain rate within 2 %, strain at peak

inline std::string ErrorText(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

}  // namespace rocklab::shpb::reduce_test
