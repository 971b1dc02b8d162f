// The SHPB module's speed/accuracy table: reduction time for a 1e6-sample record with and
// without the Pochhammer-Chree correction, and the error each leaves on a dispersive virtual
// test (cylinder of data_synthetic/shpb/cylinder, five noise seeds).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/csv.hpp"
#include "core/output_folder.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"

namespace {

using namespace rocklab;

// The virtual cylinder of data_synthetic/shpb/cylinder at another sampling, length and seed.
shpb::SynthConfig Cylinder(double sample_rate, double duration, std::uint64_t seed) {
  auto c = core::LoadConfig<shpb::SynthConfig>(std::filesystem::path(ROCKLAB_SOURCE_DIR) /
                                               "data_synthetic/shpb/cylinder/synth.toml");
  c.seed = seed;
  c.recorder.sample_rate = sample_rate;
  c.recorder.duration = duration;
  return c;
}

// A record written to CSV once, as `synth shpb` does: 1e6 samples at 1 GS/s.
struct MillionSampleRecord {
  std::filesystem::path dir;
  shpb::ShpbConfig config;
  MillionSampleRecord() {
    dir = std::filesystem::temp_directory_path() / fmt::format("rocklab-shpb-bench-{}", ::getpid());
    std::filesystem::remove_all(dir);
    const auto synth = Cylinder(1e9, 1e-3, 1);
    const auto test = shpb::RunVirtualTest(synth);
    {
      auto out = core::OutputFolder::Begin(dir, true);
      shpb::WriteVirtualTest(out, synth, test);
      out.Commit();
    }
    config = core::LoadConfig<shpb::ShpbConfig>(dir / "shpb.toml");
  }
  ~MillionSampleRecord() { std::filesystem::remove_all(dir); }
};

const MillionSampleRecord& Record() {
  static const MillionSampleRecord record;
  return record;
}

void BM_Reduce1e6(benchmark::State& state) {
  shpb::ShpbConfig config = Record().config;
  config.analysis.dispersion_correction = state.range(0) != 0;
  const shpb::BarRecord record = shpb::LoadRecord(config);
  for (auto _ : state) benchmark::DoNotOptimize(shpb::Reduce(config, record).peak_stress);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(record.size()));
  state.SetLabel(config.analysis.dispersion_correction ? "dispersion correction"
                                                       : "time shift only");
}
BENCHMARK(BM_Reduce1e6)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_LoadAndReduce1e6(benchmark::State& state) {
  shpb::ShpbConfig config = Record().config;
  config.analysis.dispersion_correction = state.range(0) != 0;
  for (auto _ : state) {
    const shpb::BarRecord record = shpb::LoadRecord(config);
    benchmark::DoNotOptimize(shpb::Reduce(config, record).peak_stress);
  }
  state.SetLabel(config.analysis.dispersion_correction ? "CSV + dispersion correction"
                                                       : "CSV + time shift only");
}
BENCHMARK(BM_LoadAndReduce1e6)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A 1e7-row scope CSV as a long lab record is: the virtual cylinder at 10 MS/s (1.2 ms) and a
// second of quiet baseline after it, written once.
struct TenMillionRowRecord {
  std::filesystem::path dir;
  TenMillionRowRecord() {
    dir = std::filesystem::temp_directory_path() /
          fmt::format("rocklab-shpb-bench-1e7-{}", ::getpid());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto synth = Cylinder(10e6, 1.2e-3, 1);
    shpb::VirtualTest test = shpb::RunVirtualTest(synth);
    constexpr std::size_t kRows = 10'000'000;
    const double dt = test.time[1] - test.time[0];
    for (std::size_t k = test.time.size(); k < kRows; ++k) {
      test.time.push_back(test.time.front() + static_cast<double>(k) * dt);
      test.incident.push_back(test.incident[k % 1000]);  // the pre-trigger's noise again
      test.transmitted.push_back(test.transmitted[k % 1000]);
    }
    const std::vector<core::CsvOutColumn> cols = {
        {"time_s", test.time}, {"incident", test.incident}, {"transmitted", test.transmitted}};
    core::WriteCsv(dir / "signals.csv", cols);
    std::ofstream(dir / "shpb.toml") << shpb::ReduceConfigToml(synth, "signals.csv");
  }
  ~TenMillionRowRecord() { std::filesystem::remove_all(dir); }
};

// Issue 20's target: a 1e7-row CSV record read, reduced and written with its plots in under 10 s.
void BM_ReduceAndPlot1e7Csv(benchmark::State& state) {
  static const TenMillionRowRecord record;
  for (auto _ : state) {
    const auto config = core::LoadConfig<shpb::ShpbConfig>(record.dir / "shpb.toml");
    const shpb::BarRecord r = shpb::LoadRecord(config);
    const shpb::ReduceResult result = shpb::Reduce(config, r);
    auto out = core::OutputFolder::Begin(record.dir / "reduced", true);
    shpb::WriteReduction(out, config, r, result);
    out.Commit();
    benchmark::DoNotOptimize(result.peak_stress);
  }
  state.SetLabel("read + reduce + history, waves, 4 plots");
}
BENCHMARK(BM_ReduceAndPlot1e7Csv)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

// Error left on the dispersive virtual cylinder (10 MS/s, 1.2 ms), median over five seeds.
void BM_AccuracyOnDispersiveTest(benchmark::State& state) {
  const bool correct = state.range(0) != 0;
  std::vector<double> peak, strain, rate;
  for (auto _ : state) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto synth = Cylinder(10e6, 1.2e-3, seed);
      const auto test = shpb::RunVirtualTest(synth);
      const auto truth = shpb::TruthSummary(test, synth);
      shpb::ShpbConfig config;
      config.bars = synth.bars;
      config.gauges = synth.gauges;
      config.specimen = synth.specimen;
      config.analysis.dispersion_correction = correct;
      const shpb::BarRecord record =
          shpb::StrainRecord("virtual", test.time.front(), test.time[1] - test.time[0],
                             test.incident, test.transmitted);
      const auto r = shpb::Reduce(config, record);
      peak.push_back(100 * std::abs(r.peak_stress / truth["peak_stress_Pa"].get<double>() - 1));
      strain.push_back(100 *
                       std::abs(r.strain_at_peak / truth["strain_at_peak"].get<double>() - 1));
      rate.push_back(
          100 * std::abs(r.plateau.mean / truth["strain_rate_plateau_per_s"].get<double>() - 1));
    }
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["peak_err_pct"] = median(peak);
  state.counters["strain_at_peak_err_pct"] = median(strain);
  state.counters["plateau_rate_err_pct"] = median(rate);
  state.SetLabel(correct ? "dispersion correction" : "time shift only");
}
BENCHMARK(BM_AccuracyOnDispersiveTest)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
